# fleet_types — the C types idlc generates from the project's idl/ for the simulator, exactly as any
# Cyclone DDS application would make them. This folder's binary dir is <build>/.../fleet_types, and
# its parent is on the include path, so sources write "fleet_types/observation.h".
idlc_generate(TARGET fleet_types_gen
  FILES
    ${PROJECT_SOURCE_DIR}/idl/observation.idl
    ${PROJECT_SOURCE_DIR}/idl/action.idl
    ${PROJECT_SOURCE_DIR}/idl/instruction.idl
    ${PROJECT_SOURCE_DIR}/idl/stop_event.idl
  WARNINGS no-implicit-extensibility)

get_target_property(generated fleet_types_gen INTERFACE_SOURCES)
list(FILTER generated INCLUDE REGEX "\\.c$")
add_library(fleet_types STATIC ${generated})
add_dependencies(fleet_types fleet_types_gen_generate)
get_filename_component(generated_root ${CMAKE_CURRENT_BINARY_DIR} DIRECTORY)
target_include_directories(fleet_types PUBLIC ${generated_root})
target_link_libraries(fleet_types PUBLIC CycloneDDS::ddsc)
