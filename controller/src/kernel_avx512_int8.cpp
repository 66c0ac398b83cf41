// int8 weights x uint8-offset activations through VPDPBUSD with exact int32 accumulation (compiled with
// -mavx512vnni on top of the AVX-512 base; called only when the processor has it).
//
// Activations are quantised symmetrically to q in [-127, 127] and stored as q + 128 (VPDPBUSD multiplies
// unsigned by signed bytes); the packed matrix keeps 128 * row_sum(W) to subtract the offset exactly.
#include "kernel_avx512_micro.hpp"

namespace i2a::controller::detail {
namespace {

struct OpInt8 {
    using Acc = __m512i;
    // Exact int32 block sum, offset-corrected, times the block's activation scale, into the fp32 total.
    static __m512 fold(__m512 total, __m512i acc, const MatView& m, int panel, int block, int nblocks,
                       const float* xscale, int b) {
        const auto* rs = m.row_sum + (static_cast<std::size_t>(panel) * nblocks + block) * 16;
        const __m512i exact = _mm512_sub_epi32(acc, _mm512_load_si512(reinterpret_cast<const void*>(rs)));
        return _mm512_fmadd_ps(_mm512_cvtepi32_ps(exact), _mm512_set1_ps(xscale[b * nblocks + block]), total);
    }
    static __m512i add(__m512i a, __m512i b) { return _mm512_add_epi32(a, b); }
    static __m512i zero() { return _mm512_setzero_si512(); }
    static constexpr bool kExact = true;  // integer sums: any order gives the same result
    static constexpr int kBlock = kInt8Block;
    static int scales_per_item(int ksteps) { return int8_blocks(ksteps); }
    // Inline asm keeps the accumulator in place: GCC 12 copies it around the intrinsic's destructive form.
    static __m512i dot(__m512i acc, __m512i w, __m512i x) {
        __asm__("vpdpbusd %[w], %[x], %[acc]" : [acc] "+v"(acc) : [x] "v"(x), [w] "v"(w));
        return acc;
    }
    static __m512 finish(__m512 total, const MatView& m, int row0) {
        return _mm512_mul_ps(total, _mm512_load_ps(m.scale + row0));
    }
};

}  // namespace

void matmul_int8_avx512(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                        float* y, std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpInt8>(w, x, xs, xscale, batch, y, ys, add, as);
}

namespace {

// Quantises one block of 128 whole columns: no masks, all eight vectors kept in registers between the two passes.
inline float quantise_full_block(const float* src, std::uint8_t* dst) {
    __m512 v[8];
    __m512 vmax = _mm512_setzero_ps();
    for (int i = 0; i < 8; ++i) {
        v[i] = _mm512_loadu_ps(src + 16 * i);
        vmax = _mm512_max_ps(vmax, _mm512_abs_ps(v[i]));
    }
    const float amax = _mm512_reduce_max_ps(vmax);
    const float scale = amax > 0.0f ? amax / 127.0f : 1.0f;
    const __m512 inv = _mm512_set1_ps(1.0f / scale);
    const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
    for (int i = 0; i < 8; ++i) {
        const __m128i q = _mm512_cvtsepi32_epi8(_mm512_cvtps_epi32(_mm512_mul_ps(v[i], inv)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 16 * i), _mm_xor_si128(q, offset));
    }
    return scale;
}

}  // namespace

void prepare_int8_avx512(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                         int ksteps, float* xscale) {
    const int nblocks = int8_blocks(ksteps);
    const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        auto* dst = reinterpret_cast<std::uint8_t*>(x + b * xs);
        for (int j = 0; j < nblocks; ++j) {
            // Block j covers columns [c0, c1) and bytes [c0, e1) of the words (padding bytes encode zero).
            const int c0 = j * kInt8Block * 4;
            const int e1 = c0 + kInt8Block * 4 < ksteps * 4 ? c0 + kInt8Block * 4 : ksteps * 4;
            const int c1 = e1 < cols ? e1 : cols;
            if (c1 - c0 == 128 && e1 == c1) {
                xscale[b * nblocks + j] = quantise_full_block(src + c0, dst + c0);
                continue;
            }
            __m512 vmax = _mm512_setzero_ps();
            for (int c = c0; c < c1; c += 16) {
                const int left = c1 - c;
                const __mmask16 m = left >= 16 ? 0xffff : static_cast<__mmask16>((1u << left) - 1u);
                vmax = _mm512_max_ps(vmax, _mm512_abs_ps(_mm512_maskz_loadu_ps(m, src + c)));
            }
            const float amax = _mm512_reduce_max_ps(vmax);
            const float scale = amax > 0.0f ? amax / 127.0f : 1.0f;
            const __m512 inv = _mm512_set1_ps(1.0f / scale);
            xscale[b * nblocks + j] = scale;
            for (int c = c0; c < e1; c += 16) {
                const int left = c1 - c;
                const __mmask16 m = left >= 16 ? 0xffff : (left > 0 ? static_cast<__mmask16>((1u << left) - 1u) : 0);
                const __m512i q = _mm512_cvtps_epi32(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, src + c), inv));
                const __m128i u = _mm_xor_si128(_mm512_cvtsepi32_epi8(q), offset);
                const int n = e1 - c >= 16 ? 16 : e1 - c;
                _mm_mask_storeu_epi8(dst + c, n >= 16 ? 0xffff : static_cast<__mmask16>((1u << n) - 1u), u);
            }
        }
    }
}

}  // namespace i2a::controller::detail
