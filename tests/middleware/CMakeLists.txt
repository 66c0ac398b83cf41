# Middleware tests: YAML configuration (unit), the conformance suite run once per vendor, and the
# cross-vendor interop and network tests (integration).
i2a_add_test(middleware_config_test LABEL unit SOURCES config_test.cpp LIBRARIES i2a::middleware)

i2a_add_vendor_test(middleware_conformance LABEL conformance
  SOURCES conformance_test.cpp reader_options_test.cpp waitset_test.cpp
  LIBRARIES i2a::middleware)

add_executable(interop_peer interop_peer.cpp)
target_link_libraries(interop_peer PRIVATE i2a::middleware CLI11::CLI11)
i2a_target_warnings(interop_peer)
i2a_add_test(middleware_interop_test LABEL integration SOURCES interop_test.cpp
  LIBRARIES i2a::middleware i2a_bench_transport TIMEOUT 180)
target_compile_definitions(middleware_interop_test PRIVATE I2A_INTEROP_PEER="$<TARGET_FILE:interop_peer>")
add_dependencies(middleware_interop_test interop_peer)

i2a_add_test(middleware_netns_test LABEL integration SOURCES netns_test.cpp
  LIBRARIES i2a::middleware nlohmann_json::nlohmann_json TIMEOUT 180)
target_compile_definitions(middleware_netns_test PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(middleware_netns_test i2a)

add_executable(scale_peer scale_peer.cpp)
target_link_libraries(scale_peer PRIVATE i2a::middleware CLI11::CLI11)
i2a_target_warnings(scale_peer)
i2a_add_test(middleware_scale_test LABEL integration SOURCES scale_test.cpp
  LIBRARIES i2a::middleware nlohmann_json::nlohmann_json TIMEOUT 240)
target_compile_definitions(middleware_scale_test PRIVATE
  I2A_SCALE_PEER="$<TARGET_FILE:scale_peer>" I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(middleware_scale_test scale_peer i2a)
