# Benchmarks: libraries the `i2a bench ...` subcommands run.
add_subdirectory(transport)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/controller/CMakeLists.txt)
  add_subdirectory(controller)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/agent/CMakeLists.txt)
  add_subdirectory(agent)
endif()
