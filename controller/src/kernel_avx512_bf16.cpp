// bf16 weights x bf16 activations with fp32 accumulation through VDPBF16PS (compiled with -mavx512bf16 on
// top of the AVX-512 base; called only when the processor has it).
#include "kernel_avx512_micro.hpp"

namespace i2a::controller::detail {
namespace {

struct OpBf16 {
    using Acc = __m512;
    static __m512 fold(__m512 total, __m512 acc, const MatView&, int, int, int, const float*, int) {
        return _mm512_add_ps(total, acc);
    }
    static __m512 add(__m512 a, __m512 b) { return _mm512_add_ps(a, b); }
    static __m512 zero() { return _mm512_setzero_ps(); }
    static constexpr bool kExact = false;
    static constexpr int kBlock = kAccumulateBlock;
    static int scales_per_item(int) { return 0; }
    // Inline asm keeps the accumulator in place: GCC 12 copies it around the intrinsic's destructive form.
    static __m512 dot(__m512 acc, __m512i w, __m512i x) {
        __asm__("vdpbf16ps %[w], %[x], %[acc]" : [acc] "+v"(acc) : [x] "v"(x), [w] "v"(w));
        return acc;
    }
    static __m512 finish(__m512 total, const MatView&, int) { return total; }
};

}  // namespace

void matmul_bf16_avx512(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                        float* y, std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpBf16>(w, x, xs, xscale, batch, y, ys, add, as);
}

namespace {

struct LoadBf16 {
    using Acc = __m512;
    static constexpr int kBytes = 2;
    static __m512 zero() { return _mm512_setzero_ps(); }
    // bf16 is the top half of an fp32: widen the 16-bit words and shift them up.
    static __m512 row16(const std::uint8_t* col, int r) {
        const __m256i h = _mm256_load_si256(reinterpret_cast<const __m256i*>(col + 2 * r));
        return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_cvtepu16_epi32(h), 16));
    }
    static __m512 add(__m512 a, __m512 b) { return _mm512_add_ps(a, b); }
    static __m512 finish(__m512 acc, const ColumnsView&, int) { return acc; }
};

}  // namespace

void gather_bf16_avx512(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                        const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadBf16>(c, idx, is, count, batch, base, bs, y, ys);
}

void prepare_bf16_avx512(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                         int ksteps, float*) {
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        std::uint32_t* dst = x + b * xs;
        // 32 floats -> 16 words of bf16 pairs per iteration; masked loads zero the padding.
        for (int k = 0; k < ksteps; k += 16) {
            const int c = 2 * k;
            const int left = cols - c;
            const __mmask16 m_lo = left >= 16 ? 0xffff : (left > 0 ? static_cast<__mmask16>((1u << left) - 1u) : 0);
            const int left_hi = left - 16;
            const __mmask16 m_hi =
                left_hi >= 16 ? 0xffff : (left_hi > 0 ? static_cast<__mmask16>((1u << left_hi) - 1u) : 0);
            const __m512 lo = _mm512_maskz_loadu_ps(m_lo, src + c);
            const __m512 hi = _mm512_maskz_loadu_ps(m_hi, src + c + 16);
            const __m512bh packed = _mm512_cvtne2ps_pbh(hi, lo);
            const int words = ksteps - k >= 16 ? 16 : ksteps - k;
            const __mmask16 m_out = words >= 16 ? 0xffff : static_cast<__mmask16>((1u << words) - 1u);
            _mm512_mask_storeu_epi32(dst + k, m_out, reinterpret_cast<const __m512i&>(packed));
        }
    }
}

}  // namespace i2a::controller::detail
