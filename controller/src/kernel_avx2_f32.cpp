// fp32 weights x fp32 activations, FMA accumulation (compiled with -mavx2 -mfma; called only when the processor
// has them).
#include "kernel_avx2_micro.hpp"

namespace i2a::controller::detail {
namespace {

struct OpF32 {
    using Acc = __m256;
    using W = __m256;
    using X = __m256;
    struct Stage {};  // the activation words are the floats themselves
    static constexpr int kBlock = kAccumulateBlock;
    // Accumulators: one FMA each per k (latency ~4 on two pipes), so 8 or more in flight; with the live activations
    // or weight halves (whichever are fewer) they fit in the 16 registers. From 4 items on, blocks of 2 halves and
    // passes of up to 5 items (batches of 6-8 in passes of 3-4: the block's weights come from L1 for the later passes).
    // Measured on Zen 5 (2048 x 768, thread CPU time): 8 items reach 44 GMAC/s of a 49 GMAC/s FMA peak; blocks of 3
    // halves with 12 accumulators were slower (GCC then spills accumulators).
    static constexpr int halves_per_block(int b) { return b == 1 ? 8 : b == 2 ? 6 : b == 3 ? 4 : 2; }
    static constexpr int items_per_pass(int b) { return b <= 5 ? b : b == 6 ? 3 : 4; }
    static constexpr int kWRegs = 1, kXRegs = 1;  // registers of one weight half, of one item's activation
    // Software prefetch 4 KiB ahead from 3 items on (as in the AVX-512 kernel), and for one or two when the step's
    // weights stay in the last-level cache (MatView::cached). Measured on Zen 5 over whole steps at one item
    // (thread CPU time, alternating runs): size12m (25 MB per step from L3, short panels the hardware prefetcher
    // does not follow) 0.61 -> 0.46 ms of products with it, size50m (100 MB from DRAM) 25 % slower with it.
    static constexpr int kPrefetchBytes = 4096;
    static int prefetch_from(const MatView& w) { return w.cached ? 1 : 3; }
    static int scales_per_item(int) { return 0; }
    static void stage(Stage&, const std::uint32_t*, int, int) {}
    static constexpr int kSubsteps = 1;
    static __m256 load_x(const Stage&, const std::uint32_t* x, int k, int, int) {
        return _mm256_broadcast_ss(reinterpret_cast<const float*>(x + k));
    }
    static __m256 load_w(const std::uint8_t* p, int) { return _mm256_load_ps(reinterpret_cast<const float*>(p)); }
    static __m256 zero() { return _mm256_setzero_ps(); }
    // acc + w x in place (inline asm: with the intrinsic, GCC 12 picks FMA forms that overwrite a weight or
    // broadcast register it still needs, then copies and spills).
    static __m256 dot(__m256 acc, __m256 w, __m256 x) {
        __asm__("vfmadd231ps %[w], %[x], %[acc]" : [acc] "+x"(acc) : [w] "x"(w), [x] "x"(x));
        return acc;
    }
    static __m256 fold(__m256 total, __m256 acc, const MatView&, int, int, int, const float*, int) {
        return _mm256_add_ps(total, acc);
    }
    static __m256 finish(__m256 total, const MatView&, int) { return total; }
};

struct LoadF32 {
    using Acc = __m256;
    static constexpr int kBytes = 4;
    static __m256 zero() { return _mm256_setzero_ps(); }
    static __m256 row8(const std::uint8_t* col, int r) {
        return _mm256_load_ps(reinterpret_cast<const float*>(col) + r);
    }
    static __m256 add(__m256 a, __m256 b) { return _mm256_add_ps(a, b); }
    static __m256 finish(__m256 acc, const ColumnsView&, int) { return acc; }
};

}  // namespace

void matmul_f32_avx2(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch, float* y,
                     std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpF32>(w, x, xs, xscale, batch, y, ys, add, as);
}

void gather_f32_avx2(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                     const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadF32>(c, idx, is, count, batch, base, bs, y, ys);
}

}  // namespace i2a::controller::detail
