# The kitchen: rules, traces against the original's, observations, rendering, vocabulary and judge,
# scripted planner and controller, the in-process episode (unit), and `i2a env kitchen` (integration).
i2a_add_test(kitchen_unit_tests LABEL unit
  SOURCES
    rules_test.cpp
    trace_test.cpp
    reference_test.cpp
    observation_test.cpp
    render_test.cpp
    subtasks_test.cpp
    controller_test.cpp
    planner_test.cpp
    episode_test.cpp
  LIBRARIES i2a::kitchen nlohmann_json::nlohmann_json)
target_compile_definitions(kitchen_unit_tests PRIVATE I2A_KITCHEN_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")

i2a_add_test(kitchen_cli_test LABEL integration SOURCES cli_test.cpp
  LIBRARIES i2a::kitchen i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(kitchen_cli_test PRIVATE I2A_CLI="$<TARGET_FILE:i2a>"
  I2A_KITCHEN_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
add_dependencies(kitchen_cli_test i2a)


# The example scenarios (two chefs, hub chat, language-model planners against the loopback
# chat-completions server) through run_scenario over real DDS, once per compiled-in vendor.
i2a_add_vendor_test(kitchen_scenario_tests LABEL integration TIMEOUT 180
  SOURCES scenario_test.cpp
  LIBRARIES i2a::kitchen i2a_pg_chat_server)
target_include_directories(kitchen_scenario_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/agent
  ${PROJECT_SOURCE_DIR}/tests/planner_gateway)
target_compile_definitions(kitchen_scenario_tests PRIVATE I2A_KITCHEN_EXAMPLES="${PROJECT_SOURCE_DIR}/examples/kitchen")

# The trainer's judge of the kitchen (training.hpp) over real episodes.
i2a_add_test(kitchen_training_tests LABEL unit SOURCES training_test.cpp LIBRARIES i2a::kitchen i2a::replay)

# The trainer's task score on the kitchen with the shipped learned controller (in process, no DDS).
i2a_add_test(kitchen_score_tests LABEL integration SOURCES score_test.cpp LIBRARIES i2a::kitchen i2a::replay)
target_compile_definitions(kitchen_score_tests PRIVATE I2A_KITCHEN_EXAMPLES="${PROJECT_SOURCE_DIR}/examples/kitchen")

# `i2a eval --env kitchen`: the task score block (text and JSON) and its flags.
i2a_add_test(kitchen_score_cli_test LABEL integration SOURCES score_cli_test.cpp
  LIBRARIES i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(kitchen_score_cli_test PRIVATE I2A_CLI="$<TARGET_FILE:i2a>"
  I2A_KITCHEN_EXAMPLES="${PROJECT_SOURCE_DIR}/examples/kitchen")
add_dependencies(kitchen_score_cli_test i2a)
