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

namespace {

struct LoadInt8 {
    using Acc = __m512i;
    static constexpr int kBytes = 1;
    static __m512i zero() { return _mm512_setzero_si512(); }
    static __m512i row16(const std::uint8_t* col, int r) {
        return _mm512_cvtepi8_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(col + r)));
    }
    static __m512i add(__m512i a, __m512i b) { return _mm512_add_epi32(a, b); }
    // The exact integer sum times the row's scale.
    static __m512 finish(__m512i acc, const ColumnsView& c, int r) {
        return _mm512_mul_ps(_mm512_cvtepi32_ps(acc), _mm512_load_ps(c.scale + r));
    }
};

}  // namespace

void gather_int8_avx512(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                        const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadInt8>(c, idx, is, count, batch, base, bs, y, ys);
}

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
    const float scale = int8_scale(amax);
    const __m512 inv = _mm512_set1_ps(1.0f / scale);
    const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
    for (int i = 0; i < 8; ++i) {
        const __m128i q = _mm512_cvtsepi32_epi8(_mm512_cvtps_epi32(_mm512_mul_ps(v[i], inv)));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(dst + 16 * i), _mm_xor_si128(q, offset));
    }
    return scale;
}

}  // namespace

namespace {

inline __mmask16 first16(int n) {
    return n >= 16 ? static_cast<__mmask16>(0xffff) : (n > 0 ? static_cast<__mmask16>((1u << n) - 1u) : 0);
}

// Columns [0, cols) into bytes [0, bytes) (padding encodes zero) with the inverse scale `inv`.
inline void quantise_row(const float* src, int cols, int bytes, __m512 inv, std::uint8_t* dst) {
    const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
    for (int c = 0; c < bytes; c += 16) {
        const __m512i q = _mm512_cvtps_epi32(_mm512_mul_ps(_mm512_maskz_loadu_ps(first16(cols - c), src + c), inv));
        _mm_mask_storeu_epi8(dst + c, first16(bytes - c), _mm_xor_si128(_mm512_cvtsepi32_epi8(q), offset));
    }
}

// Rows of one block (at most 128 columns, the small layers): every item's largest |value| first (independent
// chains that overlap), then sixteen items' scales and inverses in one vector, then the conversion. One scalar
// reduction and two divisions in a row per item were most of a small layer's conversion.
void prepare_single_blocks(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x,
                           std::size_t xs, int ksteps, float* xscale) {
    for (int b0 = 0; b0 < batch; b0 += 16) {
        const int count = batch - b0 < 16 ? batch - b0 : 16;
        alignas(64) float amax[16] = {}, inv[16];
        for (int b = 0; b < count; ++b) {
            const float* src = in + (b0 + b) * in_stride;
            __m512 vmax = _mm512_setzero_ps();
            for (int c = 0; c < cols; c += 16) {
                vmax = _mm512_max_ps(vmax, _mm512_abs_ps(_mm512_maskz_loadu_ps(first16(cols - c), src + c)));
            }
            amax[b] = _mm512_reduce_max_ps(vmax);
        }
        const __m512 one = _mm512_set1_ps(1.0f), a = _mm512_load_ps(amax);
        const __m512 scale =
            _mm512_mask_div_ps(one, _mm512_cmp_ps_mask(a, _mm512_setzero_ps(), _CMP_GT_OQ), a, _mm512_set1_ps(127.0f));
        _mm512_store_ps(inv, _mm512_div_ps(one, scale));
        _mm512_mask_storeu_ps(xscale + b0, first16(count), scale);
        for (int b = 0; b < count; ++b) {
            quantise_row(in + (b0 + b) * in_stride, cols, ksteps * 4, _mm512_set1_ps(inv[b]),
                         reinterpret_cast<std::uint8_t*>(x + (b0 + b) * xs));
        }
    }
}

}  // namespace

void prepare_int8_avx512(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                         int ksteps, float* xscale) {
    const int nblocks = int8_blocks(ksteps);
    if (nblocks == 1 && batch > 1) {
        prepare_single_blocks(in, in_stride, cols, batch, x, xs, ksteps, xscale);
        return;
    }
    const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        auto* dst = reinterpret_cast<std::uint8_t*>(x + b * xs);
        for (int j = 0; j < nblocks; ++j) {
            const auto [c0, c1, e1] = int8_span(j, cols, ksteps);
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
            const float scale = int8_scale(amax);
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
