# examples/existing_dds_app: the fleet simulator (a plain Cyclone DDS application) driven by i2a agents.
if(NOT I2A_BUILD_EXAMPLES)
  return()
endif()
if(NOT TARGET fleet_sim AND EXISTS ${PROJECT_SOURCE_DIR}/examples/existing_dds_app/CMakeLists.txt)
  # Built here when examples/CMakeLists.txt does not add the folder itself.
  add_subdirectory(${PROJECT_SOURCE_DIR}/examples/existing_dds_app ${PROJECT_BINARY_DIR}/examples/existing_dds_app)
endif()
if(NOT TARGET fleet_sim)
  return()  # no Cyclone DDS
endif()

i2a_add_test(existing_dds_app_logic_test LABEL unit
  SOURCES fleet_world_test.cpp fleet_controller_test.cpp
  LIBRARIES fleet_world i2a_dds_app_controller)
