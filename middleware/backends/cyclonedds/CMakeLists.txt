# The Cyclone DDS (C API) backend. Its generated types come from idl/ (see idl/CMakeLists.txt) and
# stay private to this folder and the raw-API transport benchmark.
add_subdirectory(idl ${CMAKE_CURRENT_BINARY_DIR}/generated/i2a_cyclonedds_idl)

i2a_add_backend(cyclonedds
  SOURCES
    convert.cpp
    domain.cpp
    error.cpp
    network_xml.cpp
    qos.cpp
    reader.cpp
    transport.cpp
    writer.cpp
  LIBRARIES
    CycloneDDS::ddsc
  TYPES
    i2a_idl_cyclonedds)
