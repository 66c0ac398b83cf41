# Controller tests: pure compute, label unit.
i2a_add_test(controller_unit_tests LABEL unit
  SOURCES reference_test.cpp precision_test.cpp weights_test.cpp controller_test.cpp language_test.cpp config_test.cpp
    simd_path_test.cpp
  LIBRARIES i2a::controller nlohmann_json::nlohmann_json)
target_include_directories(controller_unit_tests PRIVATE ${I2A_CONTROLLER_DIR}/src)

# step() is allocation-free: the library built again with Eigen's run-time malloc guard live
# (EIGEN_RUNTIME_NO_MALLOC with assertions on), and a test with a counting global operator new.
add_library(i2a_controller_malloc_checked STATIC)
i2a_controller_add_sources(i2a_controller_malloc_checked)
target_compile_definitions(i2a_controller_malloc_checked PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(i2a_controller_malloc_checked PRIVATE -UNDEBUG)
i2a_add_test(controller_no_malloc_tests LABEL unit
  SOURCES no_malloc_test.cpp
  LIBRARIES i2a_controller_malloc_checked Eigen3::Eigen)
target_include_directories(controller_no_malloc_tests PRIVATE ${I2A_CONTROLLER_DIR}/src)
target_compile_definitions(controller_no_malloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(controller_no_malloc_tests PRIVATE -UNDEBUG)

# Every public header compiles on its own, warning-free, with only the library's public include paths (so no
# Eigen, yaml-cpp or nlohmann header can hide in one).
file(GLOB controller_public_headers ${I2A_CONTROLLER_DIR}/include/i2a/controller/*.hpp)
set(controller_header_tus "")
foreach(header ${controller_public_headers})
  get_filename_component(name ${header} NAME_WE)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/public_header_${name}.cpp)
  file(CONFIGURE OUTPUT ${tu} CONTENT "#include \"i2a/controller/${name}.hpp\"\n")
  list(APPEND controller_header_tus ${tu})
endforeach()
add_library(controller_public_headers OBJECT ${controller_header_tus})
target_link_libraries(controller_public_headers PRIVATE i2a::controller)
target_compile_options(controller_public_headers PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Werror)

i2a_add_test(controller_bench_tests LABEL unit
  SOURCES bench_test.cpp
  LIBRARIES i2a_bench_controller)
