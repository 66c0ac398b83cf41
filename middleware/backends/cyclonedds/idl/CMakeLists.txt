# i2a_idl_cyclonedds — the C types idlc generates from the project IDL, for the Cyclone backend and
# the raw Cyclone ping-pong benchmark only. Not installed, not exported.
#
# The binary folder of this directory is <backend>/generated/i2a_cyclonedds_idl, and consumers get
# <backend>/generated on their include path, so they write "i2a_cyclonedds_idl/observation.h":
# the Fast DDS generator emits files of the same names, and a target that sees both generated
# folders must never pick the wrong one.
file(GLOB i2a_idl_files CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET i2a_idl_cyclonedds_gen FILES ${i2a_idl_files} WARNINGS no-implicit-extensibility)

get_target_property(generated i2a_idl_cyclonedds_gen INTERFACE_SOURCES)
list(FILTER generated INCLUDE REGEX "\\.c$")
add_library(i2a_idl_cyclonedds STATIC ${generated})
add_dependencies(i2a_idl_cyclonedds i2a_idl_cyclonedds_gen_generate)
get_filename_component(generated_root ${CMAKE_CURRENT_BINARY_DIR} DIRECTORY)
target_include_directories(i2a_idl_cyclonedds PUBLIC $<BUILD_INTERFACE:${generated_root}>)
target_link_libraries(i2a_idl_cyclonedds PUBLIC CycloneDDS::ddsc)
