# An existing DDS system that knows nothing of i2a, and the piece the i2a side drives it with.
#   fleet_sim               the simulator: Cyclone DDS C API + types idlc makes from idl/; no i2a header,
#                           no i2a library (tests/existing_dds_app checks both)
#   fleet_world             its warehouse logic (plain C++), shared with the tests' reference runs
#   i2a_dds_app_controller  the scripted controller for it (i2a::agent::ScriptedController)
find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "i2a: Cyclone DDS not found; examples/existing_dds_app is not built")
  return()
endif()

add_subdirectory(fleet_types)

add_library(fleet_world STATIC sim/fleet_world.cpp)
target_include_directories(fleet_world PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/sim)
target_compile_features(fleet_world PUBLIC cxx_std_17)
i2a_target_warnings(fleet_world)

add_executable(fleet_sim sim/fleet_sim.cpp sim/options.cpp sim/cyclone_link.cpp sim/lockstep.cpp)
target_link_libraries(fleet_sim PRIVATE fleet_world fleet_types)
i2a_target_warnings(fleet_sim)

add_library(i2a_dds_app_controller STATIC controller/fleet_controller.cpp)
add_library(i2a::dds_app_controller ALIAS i2a_dds_app_controller)
target_include_directories(i2a_dds_app_controller
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/controller/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sim)  # fleet_layout.hpp: the simulator's published feature layout
target_link_libraries(i2a_dds_app_controller PUBLIC i2a::agent)
i2a_target_warnings(i2a_dds_app_controller)
