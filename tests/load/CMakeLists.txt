# Load: chat, instructions and stop events of many agents over real DDS, once per vendor; asserts
# no loss and no duplicates (figures are printed, not asserted). DDS domains 231..232 (own partitions).
i2a_add_vendor_test(load_tests LABEL reliability SOURCES load_test.cpp LIBRARIES i2a_bench_load)
