# The actuation guard and prompt-injection containment: the pure logic (unit), then hostile
# planners, peers and DDS writers over real DDS of each vendor and real HTTP on loopback
# (reliability). DDS domains 229..232, each test in partitions of its own.
i2a_add_test(guard_logic_tests LABEL unit
  SOURCES guard_logic_test.cpp
  LIBRARIES i2a::agent)
target_include_directories(guard_logic_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner_gateway/src)

add_executable(guard_hostile_tests hostile_test.cpp)
target_link_libraries(guard_hostile_tests PRIVATE GTest::gtest GTest::gtest_main i2a_test_common i2a::agent
  i2a_pg_chat_server nlohmann_json::nlohmann_json)
i2a_target_warnings(guard_hostile_tests)
get_property(guard_backends GLOBAL PROPERTY I2A_BACKENDS)
foreach(vendor ${guard_backends})
  gtest_discover_tests(guard_hostile_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS reliability ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 180
    DISCOVERY_TIMEOUT 60)
endforeach()
