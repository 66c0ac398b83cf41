# i2a::core — errors and version (header-only), plus the private YAML helper used by every
# component's one YAML parser.
add_library(i2a_core INTERFACE)
add_library(i2a::core ALIAS i2a_core)
target_include_directories(i2a_core INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(i2a_core INTERFACE cxx_std_17)
set_target_properties(i2a_core PROPERTIES EXPORT_NAME core)
install(TARGETS i2a_core EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

# Not installed: yaml-cpp stays out of every public header.
add_library(i2a_yaml STATIC src/yaml_node.cpp)
target_include_directories(i2a_yaml PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src>)
target_link_libraries(i2a_yaml PUBLIC i2a_core yaml-cpp)
i2a_target_warnings(i2a_yaml)
set_target_properties(i2a_yaml PROPERTIES EXPORT_NAME yaml_private)
install(TARGETS i2a_yaml EXPORT i2aTargets)
