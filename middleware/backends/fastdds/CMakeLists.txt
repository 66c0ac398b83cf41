# The Fast DDS 2.9 backend (see README.md in this folder for how every setting is mapped).

# ---- generated types: fastddsgen over idl/*.idl, at build time, into the binary dir ----
# One fastddsgen call for all files (it is a Java program: slow to start). No -typeros2 (it
# renames the types, and then nothing matches Cyclone) and no -typeobject (Cyclone 0.10 rejects
# the type information Fast DDS would then announce).
file(GLOB i2a_fastdds_idl CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/idl/*.idl)
# Both vendors' generators emit observation.h and friends: the folder name keeps them apart, and
# only this backend and the raw benchmark see it.
set(i2a_fastdds_gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(i2a_fastdds_gen_dir ${i2a_fastdds_gen_root}/i2a_fastdds_types)
set(i2a_fastdds_gen_sources "")
set(i2a_fastdds_gen_headers "")
foreach(idl ${i2a_fastdds_idl})
  get_filename_component(stem ${idl} NAME_WE)
  list(APPEND i2a_fastdds_gen_sources ${i2a_fastdds_gen_dir}/${stem}.cxx ${i2a_fastdds_gen_dir}/${stem}PubSubTypes.cxx)
  list(APPEND i2a_fastdds_gen_headers ${i2a_fastdds_gen_dir}/${stem}.h ${i2a_fastdds_gen_dir}/${stem}PubSubTypes.h)
endforeach()
add_custom_command(
  OUTPUT ${i2a_fastdds_gen_sources} ${i2a_fastdds_gen_headers}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${i2a_fastdds_gen_dir}
  COMMAND ${I2A_FASTDDSGEN} -replace -d ${i2a_fastdds_gen_dir} ${i2a_fastdds_idl}
  DEPENDS ${i2a_fastdds_idl}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "fastddsgen: Fast DDS types from idl/*.idl"
  VERBATIM)

# Internal, neither installed nor exported. The backend does not use these classes (its own type
# support serialises the neutral structs); the wire tests compare bytes with them, and the raw
# benchmark and the tests of an application's own entities use them as any Fast DDS program would.
add_library(i2a_idl_fastdds STATIC ${i2a_fastdds_gen_sources})
target_include_directories(i2a_idl_fastdds PUBLIC $<BUILD_INTERFACE:${i2a_fastdds_gen_root}>)
target_link_libraries(i2a_idl_fastdds PUBLIC fastrtps fastcdr)

# ---- the backend ----
i2a_add_backend(fastdds
  SOURCES participant.cpp qos.cpp reader.cpp type_support.cpp writer.cpp
  LIBRARIES fastrtps fastcdr tinyxml2::tinyxml2)
