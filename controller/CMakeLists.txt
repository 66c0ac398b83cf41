# i2a::controller — the instruction-conditioned RSSM controller: pure compute (Eigen), no DDS, no HTTP.
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag("-mavx2 -mfma" I2A_CXX_HAS_AVX2)
  check_cxx_compiler_flag("-mavx512f -mavx512bw -mavx512dq -mavx512vl -mfma" I2A_CXX_HAS_AVX512)
  check_cxx_compiler_flag("-mavx512bf16" I2A_CXX_HAS_AVX512BF16)
  check_cxx_compiler_flag("-mavx512vnni" I2A_CXX_HAS_AVX512VNNI)
endif()
set(I2A_CONTROLLER_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")

# Adds kernel_<name>.cpp files to `target`, compiled with the instruction-set flags that follow `define`, and
# defines I2A_HAVE_<define> for the whole target.
function(i2a_controller_kernel target define names)
  foreach(name ${names})
    set(file ${I2A_CONTROLLER_DIR}/src/kernel_${name}.cpp)
    target_sources(${target} PRIVATE ${file})
    set_source_files_properties(${file} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS "${ARGN}")
  endforeach()
  target_compile_definitions(${target} PRIVATE I2A_HAVE_${define})
endfunction()

# Adds the controller's sources to `target` (the library, or a test build of it with extra checks). The
# AVX2 and AVX-512 kernels are translation units compiled for the instructions they need; simd_path.cpp and
# kernels.cpp pick them at run time, so the library runs on any processor.
function(i2a_controller_add_sources target)
  set(dir ${I2A_CONTROLLER_DIR})
  target_sources(${target} PRIVATE
    ${dir}/src/config_yaml.cpp ${dir}/src/controller.cpp ${dir}/src/hparams.cpp ${dir}/src/kernels.cpp
    ${dir}/src/language_encoder.cpp ${dir}/src/model.cpp ${dir}/src/safetensors.cpp ${dir}/src/simd_path.cpp
    ${dir}/src/weights.cpp)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${dir}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # nlohmann_json is header-only and used only in .cpp files: nothing for an installed consumer to link.
  target_link_libraries(${target} PUBLIC i2a_core PRIVATE i2a_yaml Eigen3::Eigen $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  i2a_target_warnings(${target})
  if(I2A_CXX_HAS_AVX2)
    i2a_controller_kernel(${target} AVX2 "avx2_f32;avx2_bf16;avx2_int8;avx2_elementwise" -mavx2 -mfma)
  endif()
  set(base -mavx512f -mavx512bw -mavx512dq -mavx512vl -mfma)
  if(I2A_CXX_HAS_AVX512)
    i2a_controller_kernel(${target} AVX512_F32 avx512_f32 ${base})
    if(I2A_CXX_HAS_AVX512BF16)
      i2a_controller_kernel(${target} AVX512_BF16 avx512_bf16 ${base} -mavx512bf16)
    endif()
    if(I2A_CXX_HAS_AVX512VNNI)
      i2a_controller_kernel(${target} AVX512_INT8 avx512_int8 ${base} -mavx512vnni)
    endif()
  endif()
endfunction()

add_library(i2a_controller)
add_library(i2a::controller ALIAS i2a_controller)
i2a_controller_add_sources(i2a_controller)

set_target_properties(i2a_controller PROPERTIES EXPORT_NAME controller)
install(TARGETS i2a_controller EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
