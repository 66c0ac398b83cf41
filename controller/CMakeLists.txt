# i2a::controller — the instruction-conditioned RSSM controller: pure compute (Eigen), no DDS, no HTTP.
include(CheckCXXCompilerFlag)
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64|amd64")
  check_cxx_compiler_flag("-mavx512f -mavx512bw -mavx512dq -mavx512vl -mfma" I2A_CXX_HAS_AVX512)
  check_cxx_compiler_flag("-mavx512bf16" I2A_CXX_HAS_AVX512BF16)
  check_cxx_compiler_flag("-mavx512vnni" I2A_CXX_HAS_AVX512VNNI)
endif()
set(I2A_CONTROLLER_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")

function(i2a_controller_kernel target name define)
  set(file ${I2A_CONTROLLER_DIR}/src/kernel_avx512_${name}.cpp)
  target_sources(${target} PRIVATE ${file})
  set_source_files_properties(${file} TARGET_DIRECTORY ${target} PROPERTIES COMPILE_OPTIONS "${ARGN}")
  target_compile_definitions(${target} PRIVATE I2A_HAVE_AVX512_${define})
endfunction()

# Adds the controller's sources to `target` (the library, or a test build of it with extra checks). The
# AVX-512 kernels are one translation unit per precision compiled for the instructions it needs; kernels.cpp
# picks them at run time, so the library runs on any processor.
function(i2a_controller_add_sources target)
  set(dir ${I2A_CONTROLLER_DIR})
  target_sources(${target} PRIVATE
    ${dir}/src/config_yaml.cpp ${dir}/src/controller.cpp ${dir}/src/hparams.cpp ${dir}/src/kernels.cpp
    ${dir}/src/language_encoder.cpp ${dir}/src/model.cpp ${dir}/src/safetensors.cpp ${dir}/src/weights.cpp)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${dir}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # nlohmann_json is header-only and used only in .cpp files: nothing for an installed consumer to link.
  target_link_libraries(${target} PUBLIC i2a_core PRIVATE i2a_yaml Eigen3::Eigen $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  i2a_target_warnings(${target})
  set(base -mavx512f -mavx512bw -mavx512dq -mavx512vl -mfma)
  if(I2A_CXX_HAS_AVX512)
    i2a_controller_kernel(${target} f32 F32 ${base})
    if(I2A_CXX_HAS_AVX512BF16)
      i2a_controller_kernel(${target} bf16 BF16 ${base} -mavx512bf16)
    endif()
    if(I2A_CXX_HAS_AVX512VNNI)
      i2a_controller_kernel(${target} int8 INT8 ${base} -mavx512vnni)
    endif()
  endif()
endfunction()

add_library(i2a_controller)
add_library(i2a::controller ALIAS i2a_controller)
i2a_controller_add_sources(i2a_controller)

set_target_properties(i2a_controller PROPERTIES EXPORT_NAME controller)
install(TARGETS i2a_controller EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
