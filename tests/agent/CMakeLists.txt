# The agent runtime: the mailbox and scenarios (unit), and agents, environments and planners over
# real DDS, once per vendor (integration).
i2a_add_test(agent_unit_tests LABEL unit SOURCES scenario_test.cpp LIBRARIES i2a::agent)

add_executable(agent_runtime_tests runtime_test.cpp)
target_link_libraries(agent_runtime_tests PRIVATE GTest::gtest GTest::gtest_main i2a_test_common i2a::agent)
i2a_target_warnings(agent_runtime_tests)
get_property(agent_backends GLOBAL PROPERTY I2A_BACKENDS)
foreach(vendor ${agent_backends})
  gtest_discover_tests(agent_runtime_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS integration ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 180
    DISCOVERY_TIMEOUT 60)
endforeach()

# The `i2a` command line as separate processes (run, env, agent, planner), once per vendor.
add_executable(agent_process_tests process_test.cpp)
target_link_libraries(agent_process_tests PRIVATE GTest::gtest GTest::gtest_main i2a_test_common i2a::agent
  i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(agent_process_tests PRIVATE I2A_CLI="$<TARGET_FILE:i2a>"
  I2A_COOP_FOUR_AGENTS="${PROJECT_SOURCE_DIR}/examples/coop_switches/four_agents.yaml")
add_dependencies(agent_process_tests i2a)
i2a_target_warnings(agent_process_tests)
foreach(vendor ${agent_backends})
  gtest_discover_tests(agent_process_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS integration ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 240
    DISCOVERY_TIMEOUT 60)
endforeach()

# The environment and the agents in two network namespaces joined by a veth pair, once per vendor.
add_executable(agent_netns_tests netns_test.cpp)
target_link_libraries(agent_netns_tests PRIVATE GTest::gtest GTest::gtest_main i2a_test_common i2a::agent
  i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(agent_netns_tests PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(agent_netns_tests i2a)
i2a_target_warnings(agent_netns_tests)
foreach(vendor ${agent_backends})
  gtest_discover_tests(agent_netns_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS integration ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 240
    DISCOVERY_TIMEOUT 60)
endforeach()
