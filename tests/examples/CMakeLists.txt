# The examples run as a user runs them: examples/demo.sh and instructed_agent (integration).
if(NOT TARGET instructed_agent)
  return()  # examples are off (-DI2A_BUILD_EXAMPLES=OFF)
endif()
i2a_add_test(examples_test LABEL integration SOURCES examples_test.cpp LIBRARIES i2a::middleware i2a_bench_transport TIMEOUT 180)
target_compile_definitions(examples_test PRIVATE
  I2A_DEMO_SH="${PROJECT_SOURCE_DIR}/examples/demo.sh"
  I2A_BUILD_DIR="${PROJECT_BINARY_DIR}"
  I2A_INSTRUCTED_AGENT="$<TARGET_FILE:instructed_agent>"
  I2A_DEMO_SCENARIO="${PROJECT_SOURCE_DIR}/examples/demo_scenario.yaml")
add_dependencies(examples_test i2a instructed_agent)
