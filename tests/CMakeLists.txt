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

# i2a_add_vendor_test(<name> LABEL <label> SOURCES ... [LIBRARIES ...] [TIMEOUT s] [RESOURCE_LOCK lock] [CLI])
# One binary over real DDS, registered once per compiled-in vendor as "<vendor>.<Suite>.<Test>" with
# I2A_TEST_VENDOR naming the vendor. CLI: the tests run the `i2a` command line (I2A_CLI is its path).
function(i2a_add_vendor_test name)
  cmake_parse_arguments(ARG "CLI" "LABEL;TIMEOUT;RESOURCE_LOCK" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main i2a_test_common ${ARG_LIBRARIES})
  i2a_target_warnings(${name})
  if(ARG_CLI)
    target_compile_definitions(${name} PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
    add_dependencies(${name} i2a)
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(lock)
  if(ARG_RESOURCE_LOCK)
    set(lock RESOURCE_LOCK ${ARG_RESOURCE_LOCK})
  endif()
  get_property(backends GLOBAL PROPERTY I2A_BACKENDS)
  foreach(vendor ${backends})
    gtest_discover_tests(${name}
      TEST_PREFIX "${vendor}."
      PROPERTIES LABELS ${ARG_LABEL} ENVIRONMENT "I2A_TEST_VENDOR=${vendor}" TIMEOUT ${ARG_TIMEOUT} ${lock}
      DISCOVERY_TIMEOUT 60)
  endforeach()
endfunction()

file(GLOB children LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(child ${children})
  if(IS_DIRECTORY ${child} AND EXISTS ${child}/CMakeLists.txt)
    add_subdirectory(${child})
  endif()
endforeach()
