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
    static __m512i add(__m512i a, __m512i b) { return _mm512_add_epi32(a, b); }
    static __m512i zero() { return _mm512_setzero_si512(); }
    static __m512i dot(__m512i acc, __m512i w, __m512i x) { return _mm512_dpbusd_epi32(acc, x, w); }
    static __m512 finish(__m512i acc, const MatView& m, int row0, float xscale) {
        const __m512i exact = _mm512_sub_epi32(acc, _mm512_load_si512(reinterpret_cast<const void*>(m.row_sum + row0)));
        const __m512 v = _mm512_mul_ps(_mm512_cvtepi32_ps(exact), _mm512_load_ps(m.scale + row0));
        return _mm512_mul_ps(v, _mm512_set1_ps(xscale));
    }
};

}  // namespace

void matmul_int8_avx512(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                        float* y, std::size_t ys) {
    matmul_driver<OpInt8>(w, x, xs, xscale, batch, y, ys);
}

void prepare_int8_avx512(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x,
                         std::size_t xs, int ksteps, float* xscale) {
    const int bytes = ksteps * 4;
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        __m512 vmax = _mm512_setzero_ps();
        for (int c = 0; c < cols; c += 16) {
            const int left = cols - c;
            const __mmask16 m = left >= 16 ? 0xffff : static_cast<__mmask16>((1u << left) - 1u);
            vmax = _mm512_max_ps(vmax, _mm512_abs_ps(_mm512_maskz_loadu_ps(m, src + c)));
        }
        const float amax = _mm512_reduce_max_ps(vmax);
        const float scale = amax > 0.0f ? amax / 127.0f : 1.0f;
        const __m512 inv = _mm512_set1_ps(1.0f / scale);
        xscale[b] = scale;
        auto* dst = reinterpret_cast<std::uint8_t*>(x + b * xs);
        const __m128i offset = _mm_set1_epi8(static_cast<char>(0x80));
        for (int c = 0; c < bytes; c += 16) {
            const int left = cols - c;
            const __mmask16 m = left >= 16 ? 0xffff : (left > 0 ? static_cast<__mmask16>((1u << left) - 1u) : 0);
            const __m512i q = _mm512_cvtps_epi32(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, src + c), inv));
            const __m128i u = _mm_xor_si128(_mm512_cvtsepi32_epi8(q), offset);
            const int n = bytes - c >= 16 ? 16 : bytes - c;
            _mm_mask_storeu_epi8(dst + c, n >= 16 ? 0xffff : static_cast<__mmask16>((1u << n) - 1u), u);
        }
    }
}

}  // namespace i2a::controller::detail
