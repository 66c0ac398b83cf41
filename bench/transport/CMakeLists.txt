# i2a_bench_transport — the transport benchmark: i2a ping/pong and, as the reference, the same
# ping-pong written against each vendor's raw API.
add_library(i2a_bench_transport STATIC child_process.cpp pingpong.cpp sched_stats.cpp security_bench.cpp
  transport_bench.cpp)
target_include_directories(i2a_bench_transport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(i2a_bench_transport PUBLIC i2a::middleware nlohmann_json::nlohmann_json)
if(I2A_HAVE_FASTDDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raw_fastdds.cpp)
  target_sources(i2a_bench_transport PRIVATE raw_fastdds.cpp)
  target_link_libraries(i2a_bench_transport PRIVATE i2a_idl_fastdds)
  target_compile_definitions(i2a_bench_transport PUBLIC I2A_BENCH_RAW_FASTDDS)
endif()
if(I2A_HAVE_CYCLONEDDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/raw_cyclonedds.cpp)
  target_sources(i2a_bench_transport PRIVATE raw_cyclonedds.cpp)
  target_link_libraries(i2a_bench_transport PRIVATE i2a_idl_cyclonedds)
  target_compile_definitions(i2a_bench_transport PUBLIC I2A_BENCH_RAW_CYCLONEDDS)
endif()
i2a_target_warnings(i2a_bench_transport)

# i2a_filter_probe — what a gateway of one agent pays when several agents publish observations,
# with and without ReaderOptions::keys (see the middleware README). Not part of `i2a bench`.
add_executable(i2a_filter_probe filter_probe.cpp)
target_link_libraries(i2a_filter_probe PRIVATE i2a_bench_transport CLI11::CLI11)
i2a_target_warnings(i2a_filter_probe)
