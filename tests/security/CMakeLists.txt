# DDS Security over real participants and real files, once per vendor (reliability).
add_executable(security_tests security_test.cpp)
target_link_libraries(security_tests PRIVATE GTest::gtest GTest::gtest_main i2a_test_common i2a::agent
  i2a_bench_transport nlohmann_json::nlohmann_json)
target_include_directories(security_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)
target_compile_definitions(security_tests PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(security_tests i2a)
i2a_target_warnings(security_tests)
get_property(security_backends GLOBAL PROPERTY I2A_BACKENDS)
foreach(vendor ${security_backends})
  gtest_discover_tests(security_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS reliability ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 240
    DISCOVERY_TIMEOUT 60)
endforeach()

add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE i2a::middleware)
i2a_target_warnings(security_probe)
target_compile_definitions(security_tests PRIVATE I2A_SECURITY_PROBE="$<TARGET_FILE:security_probe>")
add_dependencies(security_tests security_probe)
