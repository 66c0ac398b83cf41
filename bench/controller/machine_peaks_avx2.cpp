// AVX2 versions of the machine measurements (compiled with -mavx2 -mfma; called only when the processor has them):
// the peaks the controller's AVX2 kernels can reach. It includes no C++ standard header, so no inline function
// compiled for AVX2 is shared with other translation units; the caller does the timing.
#include <immintrin.h>

#include "machine_peaks.hpp"
#include "peak_chains.hpp"

namespace i2a::bench::detail {

void triad_avx2(float* a, const float* b, const float* c, std::size_t n, int reps) {
    const __m256 s = _mm256_set1_ps(3.0f);
    for (int r = 0; r < reps; ++r) {
        std::size_t i = 0;
        for (; i + 8 <= n; i += 8) {
            _mm256_store_ps(a + i, _mm256_fmadd_ps(s, _mm256_load_ps(c + i), _mm256_load_ps(b + i)));
        }
        for (; i < n; ++i) a[i] = b[i] + 3.0f * c[i];
        __asm__ volatile("" ::: "memory");
    }
}

double fma_peak_avx2(long iters) {
    return peak(
        iters, _mm256_set1_ps(0.999f), _mm256_set1_ps(1e-3f),
        [](__m256 v, __m256 a, __m256 b) { return _mm256_fmadd_ps(v, a, b); }, 16.0);
}

double int8_peak_avx2(long iters) {
    // The int8 kernel's step for one weight half and one item (32 multiply-adds): the weight's sign onto the
    // activation, VPMADDUBSW with the weight magnitudes, VPMADDWD by ones and the int32 addition. The activation
    // operand is the accumulator itself, so that no step can be hoisted out of the loop (the values do not matter
    // to integer SIMD timing); twelve chains keep more work in flight than the pipes take.
    const __m256i w = _mm256_set1_epi8(3);
    const __m256i magnitude = _mm256_abs_epi8(w);
    return peak(
        iters, _mm256_setzero_si256(), magnitude,
        [w](__m256i acc, __m256i, __m256i mag) {
            const __m256i pairs = _mm256_maddubs_epi16(mag, _mm256_sign_epi8(acc, w));
            return _mm256_add_epi32(acc, _mm256_madd_epi16(pairs, _mm256_set1_epi16(1)));
        },
        64.0);
}

}  // namespace i2a::bench::detail
