# Tests of the Cyclone DDS backend itself: what the vendor-neutral suites in tests/middleware
# cannot see (configuration rendering and layering, domains shared within a process, invalid
# samples, buffer reuse, a unicast-only loopback namespace). Their sample builders and waits are shared.
if(NOT I2A_HAVE_CYCLONEDDS)
  return()
endif()
find_package(CycloneDDS REQUIRED)  # imported targets are local to the directory that finds them

set(backend_dir ${PROJECT_SOURCE_DIR}/middleware/backends/cyclonedds)
set(support_dir ${PROJECT_SOURCE_DIR}/tests/middleware)

i2a_add_test(cyclonedds_network_xml_test LABEL unit SOURCES network_xml_test.cpp LIBRARIES i2a::middleware)
target_include_directories(cyclonedds_network_xml_test PRIVATE ${backend_dir})

i2a_add_test(cyclonedds_backend_test LABEL conformance SOURCES backend_test.cpp
  LIBRARIES i2a::middleware CycloneDDS::ddsc)
target_include_directories(cyclonedds_backend_test PRIVATE ${support_dir})

# The application's own entities, with idlc's types, next to i2a's.
i2a_add_test(cyclonedds_host_test LABEL conformance SOURCES host_test.cpp
  LIBRARIES i2a::middleware i2a_idl_cyclonedds CycloneDDS::ddsc)
target_include_directories(cyclonedds_host_test PRIVATE ${support_dir})

add_executable(cyclonedds_netns_peer netns_peer.cpp)
target_link_libraries(cyclonedds_netns_peer PRIVATE i2a::middleware)
i2a_target_warnings(cyclonedds_netns_peer)
i2a_add_test(cyclonedds_netns_test LABEL integration SOURCES netns_test.cpp LIBRARIES i2a::middleware TIMEOUT 180)
target_compile_definitions(cyclonedds_netns_test PRIVATE I2A_CYCLONEDDS_PEER="$<TARGET_FILE:cyclonedds_netns_peer>")
target_include_directories(cyclonedds_netns_test PRIVATE ${support_dir})
add_dependencies(cyclonedds_netns_test cyclonedds_netns_peer)
