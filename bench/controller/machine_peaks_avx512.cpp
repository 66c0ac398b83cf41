// AVX-512 versions of the machine measurements (compiled with -mavx512f -mavx512bf16 -mavx512vnni -mfma;
// called only when the processor has them). It includes no C++ standard header, so no inline function
// compiled for AVX-512 is shared with other translation units; the caller does the timing.
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>

#include "machine_peaks.hpp"
#include "peak_chains.hpp"

namespace i2a::bench::detail {

void triad_avx512(float* a, const float* b, const float* c, std::size_t n, int reps) {
    const __m512 s = _mm512_set1_ps(3.0f);
    for (int r = 0; r < reps; ++r) {
        std::size_t i = 0;
        for (; i + 16 <= n; i += 16) {
            _mm512_store_ps(a + i, _mm512_fmadd_ps(s, _mm512_load_ps(c + i), _mm512_load_ps(b + i)));
        }
        for (; i < n; ++i) a[i] = b[i] + 3.0f * c[i];
        __asm__ volatile("" ::: "memory");
    }
}

double fma_peak_avx512(long iters) {
    return peak(
        iters, _mm512_set1_ps(0.999f), _mm512_set1_ps(1e-3f),
        [](__m512 v, __m512 a, __m512 b) { return _mm512_fmadd_ps(v, a, b); }, 32.0);
}

double bf16_peak_avx512(long iters) {
    const __m512bh a = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1e-3f), _mm512_set1_ps(1e-3f));
    return peak(
        iters, reinterpret_cast<const __m512&>(a), reinterpret_cast<const __m512&>(a),
        [](__m512 v, __m512 x, __m512 y) {
            // Inline asm as in the kernels: the accumulator stays in place.
            __asm__("vdpbf16ps %[y], %[x], %[v]" : [v] "+v"(v) : [x] "v"(x), [y] "v"(y));
            return v;
        },
        64.0);
}

double vnni_peak_avx512(long iters) {
    return peak(
        iters, _mm512_set1_epi8(1), _mm512_set1_epi8(1),
        [](__m512i v, __m512i x, __m512i y) {
            __asm__("vpdpbusd %[y], %[x], %[v]" : [v] "+v"(v) : [x] "v"(x), [y] "v"(y));
            return v;
        },
        128.0);
}

}  // namespace i2a::bench::detail
