# agent/ — i2a::agent, the runtime: an agent pairs a controller loop with its planner gateway on one
# participant; environments run as DDS nodes; scenarios describe a run. Beside it, in cli/, the
# `i2a` command line, which only parses flags and calls the libraries.
add_library(i2a_agent
  src/control_group.cpp
  src/crew.cpp
  src/environment_node.cpp
  src/guard.cpp
  src/point_world.cpp
  src/qos_defaults.cpp
  src/registry.cpp
  src/report_json.cpp
  src/run.cpp
  src/scenario_yaml.cpp
  src/security_init.cpp)
add_library(i2a::agent ALIAS i2a_agent)
target_include_directories(i2a_agent
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(i2a_agent
  PUBLIC i2a_msg i2a_core i2a_middleware i2a_controller i2a_planner i2a_planner_gateway Threads::Threads
  PRIVATE i2a_yaml nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a_agent)
set_target_properties(i2a_agent PROPERTIES EXPORT_NAME agent)
install(TARGETS i2a_agent EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_executable(i2a
  cli/bench_agent_commands.cpp
  cli/controller_commands.cpp
  cli/env_commands.cpp
  cli/environments.cpp
  cli/json_messages.cpp
  cli/main.cpp
  cli/planner_commands.cpp
  cli/plots.cpp
  cli/run_commands.cpp
  cli/security_commands.cpp
  cli/train_commands.cpp
  cli/training_envs.cpp
  cli/transport_commands.cpp)
target_include_directories(i2a PRIVATE cli)
target_include_directories(i2a SYSTEM PRIVATE ${I2A_OPENCV_INCLUDE_DIR})
target_link_libraries(i2a PRIVATE i2a::agent i2a::middleware i2a::planner_gateway i2a::kitchen i2a::coop_switches
  i2a_bench_transport i2a_bench_controller i2a_bench_agent i2a::replay CLI11::CLI11 nlohmann_json::nlohmann_json
  ${I2A_OPENCV_LIBRARIES})
# `i2a train` when the trainer is built (libtorch found); it says so when it is not.
target_link_libraries(i2a PRIVATE $<$<TARGET_EXISTS:i2a_trainer>:i2a_trainer>)
target_compile_definitions(i2a PRIVATE $<$<TARGET_EXISTS:i2a_trainer>:I2A_HAVE_TORCH=1>)
i2a_target_warnings(i2a)
install(TARGETS i2a)
