# Middleware tests: YAML configuration (unit), the conformance suite run once per vendor, and the
# cross-vendor interop and network tests (integration).
i2a_add_test(middleware_config_test LABEL unit SOURCES config_test.cpp LIBRARIES i2a::middleware)

add_executable(middleware_conformance conformance_test.cpp)
target_link_libraries(middleware_conformance PRIVATE GTest::gtest GTest::gtest_main i2a::middleware)
i2a_target_warnings(middleware_conformance)
get_property(backends GLOBAL PROPERTY I2A_BACKENDS)
foreach(vendor ${backends})
  gtest_discover_tests(middleware_conformance
    TEST_PREFIX "${vendor}."
    PROPERTIES LABELS conformance ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT 120
    DISCOVERY_TIMEOUT 60)
endforeach()
