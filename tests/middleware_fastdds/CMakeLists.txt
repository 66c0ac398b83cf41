# Fast DDS backend tests: the type support against fastddsgen's bytes (unit), the backend
# with real Fast DDS participants (conformance), and two processes on a loopback-only network
# namespace configured from the YAML network section alone (integration).
if(NOT I2A_HAVE_FASTDDS)
  return()
endif()

set(backend_dir ${PROJECT_SOURCE_DIR}/middleware/backends/fastdds)

i2a_add_test(fastdds_wire_test LABEL unit SOURCES wire_test.cpp LIBRARIES i2a::middleware i2a_idl_fastdds)
target_include_directories(fastdds_wire_test PRIVATE ${backend_dir} ${PROJECT_SOURCE_DIR}/middleware/src
  ${PROJECT_SOURCE_DIR}/tests/middleware)

i2a_add_test(fastdds_backend_test LABEL conformance SOURCES backend_test.cpp LIBRARIES i2a::middleware)
target_include_directories(fastdds_backend_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)

# The application's own entities, with fastddsgen's types, next to i2a's and on its participant.
i2a_add_test(fastdds_host_test LABEL conformance SOURCES host_test.cpp
  LIBRARIES i2a::middleware i2a_idl_fastdds fastrtps)
target_include_directories(fastdds_host_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)

add_executable(fastdds_netns_peer netns_peer.cpp)
target_link_libraries(fastdds_netns_peer PRIVATE i2a::middleware GTest::gtest)
target_include_directories(fastdds_netns_peer PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)
i2a_target_warnings(fastdds_netns_peer)
i2a_add_test(fastdds_netns_test LABEL integration SOURCES netns_test.cpp LIBRARIES i2a::middleware i2a_bench_transport
  TIMEOUT 120)
target_compile_definitions(fastdds_netns_test PRIVATE I2A_NETNS_PEER="$<TARGET_FILE:fastdds_netns_peer>")
target_include_directories(fastdds_netns_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/middleware)
add_dependencies(fastdds_netns_test fastdds_netns_peer)
