# The inputs the fuzzers (fuzz/) found, fed to the same entry points in the normal build.
i2a_add_test(fuzz_regression_test LABEL unit SOURCES yaml_values_test.cpp LIBRARIES i2a::middleware)
