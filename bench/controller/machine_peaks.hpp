// Machine measurements for the roofline: STREAM-triad bandwidth and single-core arithmetic peaks.
#pragma once

#include <cstddef>

namespace i2a::bench::detail {

/// a[i] = b[i] + s * c[i] over three float arrays of n elements, `reps` times; returns seconds.
using TriadFn = double (*)(float* a, const float* b, const float* c, std::size_t n, int reps);
/// Runs `iters` iterations of independent dependency chains of the instruction; returns operations per second
/// (a multiply-add counts 2).
using PeakFn = double (*)(long iters);

double triad_portable(float* a, const float* b, const float* c, std::size_t n, int reps);
double fma_peak_portable(long iters);

#if defined(I2A_BENCH_AVX512)
double triad_avx512(float* a, const float* b, const float* c, std::size_t n, int reps);
double fma_peak_avx512(long iters);
double bf16_peak_avx512(long iters);
double vnni_peak_avx512(long iters);
#endif

}  // namespace i2a::bench::detail
