# i2a_bench_controller — the controller benchmark (`i2a bench controller`), and i2a-bench-controller, a
# small executable around it.
add_library(i2a_bench_controller STATIC controller_bench.cpp machine_peaks.cpp)
target_include_directories(i2a_bench_controller PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(i2a_bench_controller PUBLIC i2a::controller nlohmann_json::nlohmann_json PRIVATE Eigen3::Eigen)
i2a_target_warnings(i2a_bench_controller)
if(I2A_CXX_HAS_AVX2)
  target_sources(i2a_bench_controller PRIVATE machine_peaks_avx2.cpp)
  set_source_files_properties(machine_peaks_avx2.cpp PROPERTIES COMPILE_OPTIONS "-mavx2;-mfma")
  target_compile_definitions(i2a_bench_controller PRIVATE I2A_BENCH_AVX2)
endif()
if(I2A_CXX_HAS_AVX512 AND I2A_CXX_HAS_AVX512BF16 AND I2A_CXX_HAS_AVX512VNNI)
  target_sources(i2a_bench_controller PRIVATE machine_peaks_avx512.cpp)
  set_source_files_properties(machine_peaks_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-mavx512f;-mavx512bw;-mavx512dq;-mavx512vl;-mfma;-mavx512bf16;-mavx512vnni")
  target_compile_definitions(i2a_bench_controller PRIVATE I2A_BENCH_AVX512)
endif()

add_executable(i2a-bench-controller main.cpp)
target_link_libraries(i2a-bench-controller PRIVATE i2a_bench_controller CLI11::CLI11)
i2a_target_warnings(i2a-bench-controller)
