# i2a::middleware — vendor-neutral typed publish/subscribe over DDS.
add_library(i2a_middleware
  src/backend_registry.cpp
  src/config_yaml.cpp
  src/endpoint_state.cpp
  src/host_interfaces.cpp
  src/messages.cpp
  src/participant.cpp
  src/qos.cpp
  src/security.cpp
  src/status.cpp
  src/waitset.cpp)
add_library(i2a::middleware ALIAS i2a_middleware)
target_include_directories(i2a_middleware PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(i2a_middleware PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(i2a_middleware PUBLIC i2a_core i2a_msg Threads::Threads PRIVATE i2a_yaml tinyxml2::tinyxml2)
i2a_target_warnings(i2a_middleware)
set_target_properties(i2a_middleware PROPERTIES EXPORT_NAME middleware)
install(TARGETS i2a_middleware EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

set(I2A_MIDDLEWARE_SRC ${CMAKE_CURRENT_SOURCE_DIR}/src)

# Adds a DDS backend: its sources are compiled as an object library (with the vendor's include
# paths) and linked into i2a_middleware, and I2A_BACKEND_<NAME> tells backend_registry.cpp to
# register it. TYPES names the backend's generated-types library: it is not exported, so its
# objects enter i2a_middleware directly rather than as a link dependency the export would have
# to name. Called from middleware/backends/<name>/CMakeLists.txt.
function(i2a_add_backend name)
  cmake_parse_arguments(ARG "" "TYPES" "SOURCES;LIBRARIES" ${ARGN})
  string(TOUPPER ${name} upper)
  add_library(i2a_backend_${name} OBJECT ${ARG_SOURCES})
  # The backend's own folder, and middleware/src for what the backends share (key_filter.hpp, ...).
  target_include_directories(i2a_backend_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${I2A_MIDDLEWARE_SRC})
  target_link_libraries(i2a_backend_${name} PRIVATE i2a_core ${ARG_LIBRARIES})
  target_include_directories(i2a_backend_${name} PRIVATE $<TARGET_PROPERTY:i2a_middleware,INTERFACE_INCLUDE_DIRECTORIES>)
  i2a_target_warnings(i2a_backend_${name})
  target_sources(i2a_middleware PRIVATE $<TARGET_OBJECTS:i2a_backend_${name}>)
  target_link_libraries(i2a_middleware PRIVATE ${ARG_LIBRARIES})
  target_compile_definitions(i2a_middleware PRIVATE I2A_BACKEND_${upper})
  if(ARG_TYPES)
    target_link_libraries(i2a_backend_${name} PRIVATE ${ARG_TYPES})
    target_sources(i2a_middleware PRIVATE $<TARGET_OBJECTS:${ARG_TYPES}>)
    add_dependencies(i2a_middleware ${ARG_TYPES})
  endif()
  set_property(GLOBAL APPEND PROPERTY I2A_BACKENDS ${name})
endfunction()

set(I2A_HAVE_CYCLONEDDS OFF CACHE INTERNAL "")
set(I2A_HAVE_FASTDDS OFF CACHE INTERNAL "")
if(I2A_WITH_CYCLONEDDS)
  find_package(CycloneDDS QUIET)
  if(CycloneDDS_FOUND AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/backends/cyclonedds/CMakeLists.txt)
    add_subdirectory(backends/cyclonedds)
    set(I2A_HAVE_CYCLONEDDS ON CACHE INTERNAL "")
  else()
    message(STATUS "i2a: Cyclone DDS not found; the cyclonedds backend is not built")
  endif()
endif()
if(I2A_WITH_FASTDDS)
  find_package(fastcdr QUIET)
  find_package(fastrtps QUIET)
  find_program(I2A_FASTDDSGEN fastddsgen)
  if(fastrtps_FOUND AND fastcdr_FOUND AND I2A_FASTDDSGEN AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/backends/fastdds/CMakeLists.txt)
    add_subdirectory(backends/fastdds)
    set(I2A_HAVE_FASTDDS ON CACHE INTERNAL "")
  else()
    message(STATUS "i2a: Fast DDS (or fastddsgen) not found; the fastdds backend is not built")
  endif()
endif()
get_property(backends GLOBAL PROPERTY I2A_BACKENDS)
message(STATUS "i2a: DDS backends: ${backends}")
