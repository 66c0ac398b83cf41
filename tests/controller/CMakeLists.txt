# Controller tests: pure compute, label unit.
i2a_add_test(controller_unit_tests LABEL unit
  SOURCES reference_test.cpp precision_test.cpp
  LIBRARIES i2a::controller)
target_include_directories(controller_unit_tests PRIVATE ${I2A_CONTROLLER_DIR}/src)
