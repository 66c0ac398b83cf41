# find_package(i2a) from an installed tree (integration: installs, builds a consumer, runs it).
add_test(NAME installed_package_is_usable
  COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/scratch
    -DCXX=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
set_tests_properties(installed_package_is_usable PROPERTIES LABELS integration TIMEOUT 300)
