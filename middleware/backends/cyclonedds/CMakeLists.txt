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
    CycloneDDS::ddsc)
target_link_libraries(i2a_backend_cyclonedds PRIVATE i2a_idl_cyclonedds)
# i2a_middleware is exported; i2a_idl_cyclonedds is not, so the generated type descriptors enter
# i2a_middleware as object files rather than as a link dependency the export would have to name.
target_sources(i2a_middleware PRIVATE $<TARGET_OBJECTS:i2a_idl_cyclonedds>)
