# The `i2a` command line, run as a user would (integration).
i2a_add_test(cli_test LABEL integration SOURCES cli_test.cpp
  LIBRARIES i2a::middleware i2a_bench_transport i2a_pg_chat_server nlohmann_json::nlohmann_json TIMEOUT 180)
target_include_directories(cli_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/planner_gateway)
target_compile_definitions(cli_test PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(cli_test i2a)
