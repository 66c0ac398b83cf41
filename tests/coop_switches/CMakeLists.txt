# coop_switches: rules, observations, vocabulary, controller and planner (unit), and the whole
# puzzle through real planner engines in one process (unit: threads, no DDS).
if(NOT TARGET i2a_coop_switches)
  return()
endif()
i2a_add_test(coop_switches_test LABEL unit
  SOURCES rules_test.cpp observation_test.cpp vocabulary_test.cpp controller_test.cpp planner_test.cpp
  LIBRARIES i2a::coop_switches)
i2a_add_test(coop_switches_lockstep_test LABEL unit TIMEOUT 300
  SOURCES lockstep_test.cpp
  LIBRARIES i2a::coop_switches)
# Links the DDS gateway only to compare its partition routes with the in-process router's.
i2a_add_test(coop_switches_routes_test LABEL unit
  SOURCES routes_test.cpp
  LIBRARIES i2a::coop_switches i2a::planner_gateway)

# The library's public headers, like every component's (tests/headers covers only top-level
# components): each compiles alone with -Werror and pulls in no vendor or heavy header.
file(GLOB coop_headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/coop_switches/include/i2a/coop_switches/*.hpp)
set(coop_include_dirs ${PROJECT_SOURCE_DIR}/examples/coop_switches/include)
foreach(component core msg agent planner_gateway)
  list(APPEND coop_include_dirs ${PROJECT_SOURCE_DIR}/${component}/include)
endforeach()
set(coop_alone "")
foreach(header ${coop_headers})
  get_filename_component(name ${header} NAME_WE)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/alone/coop_switches_${name}.cpp)
  file(CONFIGURE OUTPUT ${src} CONTENT "#include \"${header}\"\n")
  list(APPEND coop_alone ${src})
endforeach()
add_library(coop_switches_headers_alone OBJECT ${coop_alone})
target_include_directories(coop_switches_headers_alone PRIVATE ${coop_include_dirs})
target_compile_options(coop_switches_headers_alone PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)
add_test(NAME coop_switches_headers_include_no_vendor_headers
  COMMAND ${CMAKE_COMMAND}
    -DCOMPILER=${CMAKE_CXX_COMPILER}
    "-DINCLUDES=${coop_include_dirs}"
    "-DHEADERS=${coop_headers}"
    -P ${PROJECT_SOURCE_DIR}/tests/headers/check_includes.cmake)
set_tests_properties(coop_switches_headers_include_no_vendor_headers PROPERTIES LABELS unit)
