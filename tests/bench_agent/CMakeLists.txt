# `i2a bench async|lockstep|scaling` run as a user would, with tiny durations: the JSON has its keys
# and positive figures (integration; no timed assertion).
i2a_add_test(bench_agent_test LABEL integration SOURCES bench_agent_test.cpp
  LIBRARIES i2a::middleware i2a_bench_transport nlohmann_json::nlohmann_json TIMEOUT 300)
target_compile_definitions(bench_agent_test PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(bench_agent_test i2a)
