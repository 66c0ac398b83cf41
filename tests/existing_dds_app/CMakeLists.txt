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

# fleet_sim run as its own process, driven by i2a agents of each vendor; and the proof that it holds
# no i2a code.
i2a_add_test(existing_dds_app_test LABEL integration TIMEOUT 300
  SOURCES fleet_sim_test.cpp fleet_isolation_test.cpp fleet_runtime_test.cpp
  LIBRARIES i2a::middleware i2a::agent i2a_dds_app_controller fleet_world i2a_bench_transport nlohmann_json::nlohmann_json)
get_target_property(fleet_types_dir fleet_types BINARY_DIR)
target_compile_definitions(existing_dds_app_test PRIVATE
  FLEET_SIM="$<TARGET_FILE:fleet_sim>"
  FLEET_SIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}/examples/existing_dds_app/sim"
  FLEET_TYPES_DIR="${fleet_types_dir}"
  PROJECT_DIR="${PROJECT_SOURCE_DIR}"
  BUILD_DIR="${PROJECT_BINARY_DIR}"
  CMAKE_GENERATOR="${CMAKE_GENERATOR}"
  NINJA="${CMAKE_MAKE_PROGRAM}")
add_dependencies(existing_dds_app_test fleet_sim)
