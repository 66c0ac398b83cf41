# DDS Security over real participants and real files, once per vendor (reliability).
i2a_add_vendor_test(security_tests LABEL reliability TIMEOUT 240 CLI
  SOURCES security_test.cpp
  LIBRARIES i2a::agent i2a_bench_transport nlohmann_json::nlohmann_json)
target_include_directories(security_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)

add_executable(security_probe security_probe.cpp)
target_link_libraries(security_probe PRIVATE i2a::middleware)
i2a_target_warnings(security_probe)
target_compile_definitions(security_tests PRIVATE I2A_SECURITY_PROBE="$<TARGET_FILE:security_probe>")
add_dependencies(security_tests security_probe)
