// Portable versions of the machine measurements, for processors without AVX-512.
#include "machine_peaks.hpp"

namespace i2a::bench::detail {

void triad_portable(float* a, const float* b, const float* c, std::size_t n, int reps) {
    for (int r = 0; r < reps; ++r) {
        for (std::size_t i = 0; i < n; ++i) a[i] = b[i] + 3.0f * c[i];
        __asm__ volatile("" ::: "memory");
    }
}

double fma_peak_portable(long iters) {
    // Eight independent chains of multiply-adds in scalar registers (what a processor without AVX-512 offers
    // the portable kernels, which the compiler vectorises to SSE at best).
    float r0 = 0, r1 = 0, r2 = 0, r3 = 0, r4 = 0, r5 = 0, r6 = 0, r7 = 0;
    for (long i = 0; i < iters; ++i) {
        r0 = r0 * 0.999f + 1e-3f, r1 = r1 * 0.999f + 1e-3f, r2 = r2 * 0.999f + 1e-3f, r3 = r3 * 0.999f + 1e-3f;
        r4 = r4 * 0.999f + 1e-3f, r5 = r5 * 0.999f + 1e-3f, r6 = r6 * 0.999f + 1e-3f, r7 = r7 * 0.999f + 1e-3f;
        __asm__ volatile("" : "+x"(r0), "+x"(r1), "+x"(r2), "+x"(r3), "+x"(r4), "+x"(r5), "+x"(r6), "+x"(r7));
    }
    return 8.0 * 2.0 * static_cast<double>(iters);
}

}  // namespace i2a::bench::detail
