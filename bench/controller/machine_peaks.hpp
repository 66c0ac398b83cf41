// Machine measurements for the roofline: STREAM-triad bandwidth and single-core arithmetic peaks.
#pragma once

#include <cstddef>

namespace i2a::bench::detail {

/// a[i] = b[i] + s * c[i] over three float arrays of n elements, `reps` times (the caller times it).
using TriadFn = void (*)(float* a, const float* b, const float* c, std::size_t n, int reps);
/// Runs `iters` iterations of independent dependency chains of the instruction (the caller times it); returns
/// the operations done (a multiply-add counts 2).
using PeakFn = double (*)(long iters);

void triad_portable(float* a, const float* b, const float* c, std::size_t n, int reps);
double fma_peak_portable(long iters);

#if defined(I2A_BENCH_AVX2)
void triad_avx2(float* a, const float* b, const float* c, std::size_t n, int reps);
double fma_peak_avx2(long iters);
/// VPSIGNB + VPMADDUBSW + VPMADDWD + VPADDD chains, the int8 kernel's inner step (32 multiply-adds each).
double int8_peak_avx2(long iters);
#endif

#if defined(I2A_BENCH_AVX512)
void triad_avx512(float* a, const float* b, const float* c, std::size_t n, int reps);
double fma_peak_avx512(long iters);
double bf16_peak_avx512(long iters);
double vnni_peak_avx512(long iters);
#endif

}  // namespace i2a::bench::detail
