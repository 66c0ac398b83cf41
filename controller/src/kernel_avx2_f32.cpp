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
    // Accumulators R x B (one FMA each per k, latency ~4 on two pipes: 8 or more in flight) plus B broadcasts within
    // the 16 registers; from 6 items on, one half with the activations loaded where they are used.
    static constexpr int halves_per_block(int b) { return b == 1 ? 8 : b == 2 ? 4 : b == 3 ? 4 : b <= 5 ? 2 : 1; }
    static constexpr bool activations_in_registers(int b) { return b <= 5; }
    static int scales_per_item(int) { return 0; }
    static void stage(Stage&, const std::uint32_t*, int, int) {}
    static __m256 load_x(const Stage&, const std::uint32_t* x, int k, int) {
        return _mm256_broadcast_ss(reinterpret_cast<const float*>(x + k));
    }
    static __m256 load_w(const std::uint8_t* p) { return _mm256_load_ps(reinterpret_cast<const float*>(p)); }
    static __m256 zero() { return _mm256_setzero_ps(); }
    static __m256 dot(__m256 acc, __m256 w, __m256 x) { return _mm256_fmadd_ps(w, x, acc); }
    static __m256 fold(__m256 total, __m256 acc, const MatView&, int, int, int, const float*, int) {
        return _mm256_add_ps(total, acc);
    }
    static __m256 finish(__m256 total, const MatView&, int) { return total; }
};

struct LoadF32 {
    using Acc = __m256;
    static constexpr int kBytes = 4;
    static __m256 zero() { return _mm256_setzero_ps(); }
    static __m256 row8(const std::uint8_t* col, int r) { return _mm256_load_ps(reinterpret_cast<const float*>(col) + r); }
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
