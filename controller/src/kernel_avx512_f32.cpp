// fp32 weights x fp32 activations, FMA accumulation (compiled with -mavx512f -mavx512bw -mavx512dq
// -mavx512vl -mfma; called only when the processor has them).
#include "kernel_avx512_micro.hpp"

namespace i2a::controller::detail {
namespace {

struct OpF32 {
    using Acc = __m512;
    static __m512 fold(__m512 total, __m512 acc, const MatView&, int, int, int, const float*, int) {
        return _mm512_add_ps(total, acc);
    }
    static __m512 zero() { return _mm512_setzero_ps(); }
    static constexpr int kBlock = kAccumulateBlock;
    static int scales_per_item(int) { return 0; }
    static __m512 dot(__m512 acc, __m512i w, __m512i x) {
        return _mm512_fmadd_ps(_mm512_castsi512_ps(w), _mm512_castsi512_ps(x), acc);
    }
    static __m512 finish(__m512 total, const MatView&, int) { return total; }
};

}  // namespace

void matmul_f32_avx512(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                       float* y, std::size_t ys) {
    matmul_driver<OpF32>(w, x, xs, xscale, batch, y, ys);
}

}  // namespace i2a::controller::detail
