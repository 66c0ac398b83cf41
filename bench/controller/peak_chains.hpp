// The loop both SIMD peak measurements time: independent accumulator chains of one instruction (sequence).
// Included only by the machine_peaks_<isa>.cpp translation units, each compiled for its instruction set; everything
// here has internal linkage.
#pragma once

namespace i2a::bench::detail {
namespace {

// Twelve independent accumulators, held in named variables so that they stay in registers, cover the latency x
// throughput of two FMA (or dot-product) pipes. The empty asm keeps the chains from being folded.
template <class Acc, class Step>
double peak(long iters, Acc a, Acc b, Step step, double ops_per_step) {
    Acc r0 = a, r1 = a, r2 = a, r3 = a, r4 = a, r5 = a, r6 = a, r7 = a, r8 = a, r9 = a, r10 = a, r11 = a;
    for (long i = 0; i < iters; ++i) {
        r0 = step(r0, a, b), r1 = step(r1, a, b), r2 = step(r2, a, b), r3 = step(r3, a, b);
        r4 = step(r4, a, b), r5 = step(r5, a, b), r6 = step(r6, a, b), r7 = step(r7, a, b);
        r8 = step(r8, a, b), r9 = step(r9, a, b), r10 = step(r10, a, b), r11 = step(r11, a, b);
        __asm__ volatile("" : "+v"(r0), "+v"(r1), "+v"(r2), "+v"(r3), "+v"(r4), "+v"(r5));
        __asm__ volatile("" : "+v"(r6), "+v"(r7), "+v"(r8), "+v"(r9), "+v"(r10), "+v"(r11));
    }
    return 12.0 * ops_per_step * static_cast<double>(iters);
}

}  // namespace
}  // namespace i2a::bench::detail
