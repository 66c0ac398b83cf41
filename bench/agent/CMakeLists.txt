# i2a_bench_agent — the agent-runtime benchmarks (`i2a bench async`, `lockstep`, `scaling`): whole
# agents over real DDS; the lock-step one reuses bench/transport's raw ping-pong as its bound.
add_library(i2a_bench_agent STATIC async_bench.cpp bench_support.cpp lockstep_bench.cpp scaling_bench.cpp)
target_include_directories(i2a_bench_agent PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(i2a_bench_agent PUBLIC i2a::agent nlohmann_json::nlohmann_json PRIVATE i2a_bench_transport)
i2a_target_warnings(i2a_bench_agent)
