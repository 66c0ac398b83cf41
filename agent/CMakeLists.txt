# agent/ — the `i2a` command line (and, later, the agent runtime that pairs a controller with a
# planner gateway).
add_executable(i2a
  src/cli/controller_commands.cpp
  src/cli/json_messages.cpp
  src/cli/main.cpp
  src/cli/planner_commands.cpp
  src/cli/transport_commands.cpp)
target_include_directories(i2a PRIVATE src/cli)
target_link_libraries(i2a PRIVATE i2a::middleware i2a::planner_gateway i2a_bench_transport i2a_bench_controller
  CLI11::CLI11 nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a)
install(TARGETS i2a)
