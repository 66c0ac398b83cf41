# Load: chat, instructions and stop events of many agents over real DDS, once per vendor; asserts
# no loss and no duplicates (figures are printed, not asserted). DDS domains 231..232 (own partitions).
add_executable(load_tests load_test.cpp)
target_link_libraries(load_tests PRIVATE GTest::gtest GTest::gtest_main i2a_bench_load)
i2a_target_warnings(load_tests)
get_property(load_backends GLOBAL PROPERTY I2A_BACKENDS)
foreach(vendor ${load_backends})
  gtest_discover_tests(load_tests
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS reliability ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 120
    DISCOVERY_TIMEOUT 60)
endforeach()
