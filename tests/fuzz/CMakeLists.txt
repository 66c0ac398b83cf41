# The inputs the fuzzers (fuzz/) found, fed to the same entry points in the normal build.
i2a_add_test(fuzz_regression_test LABEL unit
  SOURCES yaml_values_test.cpp planner_reply_test.cpp replay_store_test.cpp
  LIBRARIES i2a::middleware i2a::planner_openai i2a::replay)
target_include_directories(fuzz_regression_test PRIVATE ${PROJECT_SOURCE_DIR}/planner_gateway/src)
