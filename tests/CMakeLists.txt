# Tests: GoogleTest binaries registered with ctest and labelled unit, conformance or integration.
find_package(GTest REQUIRED)
include(GoogleTest)

# Header-only helpers every test binary may include as "i2a_test/...".
add_library(i2a_test_common INTERFACE)
target_include_directories(i2a_test_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)

# i2a_add_test(<name> LABEL <unit|conformance|integration> SOURCES ... [LIBRARIES ...])
function(i2a_add_test name)
  cmake_parse_arguments(ARG "" "LABEL;TIMEOUT" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main GTest::gmock i2a_test_common ${ARG_LIBRARIES})
  i2a_target_warnings(${name})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS ${ARG_LABEL} TIMEOUT ${ARG_TIMEOUT} DISCOVERY_TIMEOUT 60)
endfunction()

file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
