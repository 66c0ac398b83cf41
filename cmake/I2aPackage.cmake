# Install rules and the exported package, so that find_package(i2a) works from an installed tree.
include(CMakePackageConfigHelpers)

set(I2A_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/i2a)
install(EXPORT i2aTargets NAMESPACE i2a:: DESTINATION ${I2A_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/i2aConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/i2aConfig.cmake INSTALL_DESTINATION ${I2A_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/i2aConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/i2aConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/i2aConfigVersion.cmake
  DESTINATION ${I2A_INSTALL_CMAKEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/i2a/idl FILES_MATCHING PATTERN "*.idl")
