# i2a_bench_load — chat, instructions and stop events of many agents over real DDS for a bounded
# time, counting loss, duplicates and latency, and sampling RSS; `bench_load` prints the figures.
add_library(i2a_bench_load STATIC load_bench.cpp)
target_include_directories(i2a_bench_load PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(i2a_bench_load PUBLIC i2a::middleware PRIVATE nlohmann_json::nlohmann_json Threads::Threads)
i2a_target_warnings(i2a_bench_load)

add_executable(bench_load bench_load.cpp)
target_link_libraries(bench_load PRIVATE i2a_bench_load)
i2a_target_warnings(bench_load)
