// int8 weights x int8 activations with exact int32 accumulation through VPMADDUBSW and VPMADDWD (compiled with
// -mavx2 -mfma; called only when the processor has them).
//
// VPMADDUBSW multiplies unsigned by signed bytes and adds pairs into saturating int16. The activations arrive as
// q + 128 (the VNNI encoding, kernel_avx512_int8.cpp); here they are turned back into q in [-127, 127], the unsigned
// operand is |q| and the activation's sign moves onto the weight (VPSIGNB), so a pair is at most 2 x 127 x 127 =
// 32258 and never saturates. VPMADDWD by ones then sums pairs of int16 into int32 lanes, one row each. The sum is
// exact (no offset to remove), so it equals the VNNI and portable kernels' sums.
#include "kernel_avx2_micro.hpp"

namespace i2a::controller::detail {
namespace {

// Functions, not namespace-scope constants: a dynamic initialiser would run AVX2 code at start-up on any processor.
inline __m256i ones16() { return _mm256_set1_epi16(1); }
inline __m256i offset8() { return _mm256_set1_epi8(static_cast<char>(0x80)); }

struct OpInt8 {
    using Acc = __m256i;
    using W = __m256i;  // a half's weights of one activation word: 8 rows x 4 columns
    // An item's activation word, broadcast: its magnitudes |q| (the unsigned operand) and q (whose signs VPSIGNB moves
    // onto the weights).
    struct X {
        __m256i magnitude, value;
    };
    // The block's activations as signed bytes q and as |q|, so that the hot loop only broadcasts them.
    struct Stage {
        alignas(32) std::uint32_t q[kInt8Block];
        alignas(32) std::uint32_t magnitude[kInt8Block];
    };
    static constexpr int kBlock = kInt8Block;
    // Sums are exact, so the order is free; the accumulator chain is one addition per k. Registers hold the
    // accumulators, the live activations (two vectors each) or weight halves, the products in flight and the ones.
    // From 3 items on, blocks of 2 halves and passes of up to 4 items (measured on Zen 5: 8 items at 72 GMAC/s of the
    // sequence's 80 GMAC/s peak, against 56 with one half and 8 items per pass).
    static constexpr int halves_per_block(int b) { return b == 1 ? 8 : b == 2 ? 3 : 2; }
    static constexpr int items_per_pass(int b) { return b <= 4 ? b : b <= 6 ? 3 : 4; }
    static constexpr int kWRegs = 1, kXRegs = 2;  // registers of one weight half, of one item's activation
    // Software prefetch 2 KiB ahead at every batch size: these kernels do more work per byte than fp32 and leave the
    // hardware prefetcher behind (measured on Zen 5, one item, 50 MB from DRAM: bf16 46 -> 51 GB/s, int8 45 -> 53).
    static constexpr int kPrefetchBytes = 2048;
    static int prefetch_from(const MatView&) { return 1; }
    static int scales_per_item(int ksteps) { return int8_blocks(ksteps); }
    static void stage(Stage& s, const std::uint32_t* x, int k0, int k1) {
        int k = k0;
        for (; k + 8 <= k1; k += 8) {
            const __m256i q = _mm256_xor_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + k)), offset8());
            _mm256_store_si256(reinterpret_cast<__m256i*>(s.q + (k - k0)), q);
            _mm256_store_si256(reinterpret_cast<__m256i*>(s.magnitude + (k - k0)), _mm256_abs_epi8(q));
        }
        for (; k < k1; ++k) {
            const __m256i q = _mm256_set1_epi32(static_cast<int>(x[k] ^ 0x80808080u));
            s.q[k - k0] = static_cast<std::uint32_t>(_mm256_cvtsi256_si32(q));
            s.magnitude[k - k0] = static_cast<std::uint32_t>(_mm256_cvtsi256_si32(_mm256_abs_epi8(q)));
        }
    }
    static constexpr int kSubsteps = 1;
    static X load_x(const Stage& s, const std::uint32_t*, int, int kk, int) {
        return {_mm256_set1_epi32(static_cast<int>(s.magnitude[kk])), _mm256_set1_epi32(static_cast<int>(s.q[kk]))};
    }
    static W load_w(const std::uint8_t* p, int) { return _mm256_load_si256(reinterpret_cast<const __m256i*>(p)); }
    static __m256i zero() { return _mm256_setzero_si256(); }
    // |q| x (w with q's sign) = q x w, pairs summed into int16 (at most 2 x 127 x 127), then pairs of those into int32.
    // The addition is inline asm so that it updates the accumulator in place: with the intrinsic GCC 12 adds into a
    // temporary, copies it back and runs out of registers (spilling accumulators) at 8 items.
    static __m256i dot(__m256i acc, __m256i w, const X& x) {
        const __m256i pairs =
            _mm256_madd_epi16(_mm256_maddubs_epi16(x.magnitude, _mm256_sign_epi8(w, x.value)), ones16());
        __asm__("vpaddd %[p], %[acc], %[acc]" : [acc] "+x"(acc) : [p] "x"(pairs));
        return acc;
    }
    // The exact block sum times the block's activation scale, into the fp32 total.
    static __m256 fold(__m256 total, __m256i acc, const MatView&, int, int block, int nblocks, const float* xscale,
                       int b) {
        return _mm256_fmadd_ps(_mm256_cvtepi32_ps(acc), _mm256_set1_ps(xscale[b * nblocks + block]), total);
    }
    static __m256 finish(__m256 total, const MatView& m, int row0) {
        return _mm256_mul_ps(total, _mm256_load_ps(m.scale + row0));
    }
};

struct LoadInt8 {
    using Acc = __m256i;
    static constexpr int kBytes = 1;
    static __m256i zero() { return _mm256_setzero_si256(); }
    static __m256i row8(const std::uint8_t* col, int r) {
        return _mm256_cvtepi8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(col + r)));
    }
    static __m256i add(__m256i a, __m256i b) { return _mm256_add_epi32(a, b); }
    // The exact integer sum times the row's scale.
    static __m256 finish(__m256i acc, const ColumnsView& c, int r) {
        return _mm256_mul_ps(_mm256_cvtepi32_ps(acc), _mm256_load_ps(c.scale + r));
    }
};

inline float reduce_max(__m256 v) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    m = _mm_max_ss(m, _mm_movehdup_ps(m));
    return _mm_cvtss_f32(m);
}

inline __m256 abs_ps(__m256 v) { return _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v); }

// Columns [c, c + 32) of `src` (masked loads beyond `cols` read zeros) times `inv`, rounded to nearest even
// (VCVTPS2DQ under the default rounding mode, as std::nearbyint), saturated to int8 and offset by 128: 32 bytes.
inline __m256i quantise32(const float* src, int c, int cols, __m256 inv) {
    __m256i q[4];
    const bool whole = c + 32 <= cols;  // the common case: plain loads, no masks to build
    for (int i = 0; i < 4; ++i) {
        const __m256 v = whole ? _mm256_loadu_ps(src + c + 8 * i)
                               : _mm256_maskload_ps(src + c + 8 * i, tail_mask8(cols - c - 8 * i));
        q[i] = _mm256_cvtps_epi32(_mm256_mul_ps(v, inv));
    }
    // packs works within 128-bit lanes: the permute restores the column order.
    const __m256i w16 = _mm256_packs_epi32(q[0], q[1]), x16 = _mm256_packs_epi32(q[2], q[3]);
    const __m256i b8 = _mm256_packs_epi16(w16, x16);
    return _mm256_xor_si256(_mm256_permutevar8x32_epi32(b8, _mm256_setr_epi32(0, 4, 1, 5, 2, 6, 3, 7)), offset8());
}

}  // namespace

void matmul_int8_avx2(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                      float* y, std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpInt8>(w, x, xs, xscale, batch, y, ys, add, as);
}

void gather_int8_avx2(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                      const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadInt8>(c, idx, is, count, batch, base, bs, y, ys);
}

void prepare_int8_avx2(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                       int ksteps, float* xscale) {
    const int nblocks = int8_blocks(ksteps);
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        auto* dst = reinterpret_cast<std::uint8_t*>(x + b * xs);
        for (int j = 0; j < nblocks; ++j) {
            const auto [c0, c1, e1] = int8_span(j, cols, ksteps);
            __m256 vmax = _mm256_setzero_ps();
            int c = c0;
            for (; c + 8 <= c1; c += 8) vmax = _mm256_max_ps(vmax, abs_ps(_mm256_loadu_ps(src + c)));
            if (c < c1) vmax = _mm256_max_ps(vmax, abs_ps(_mm256_maskload_ps(src + c, tail_mask8(c1 - c))));
            const float amax = reduce_max(vmax);
            const float scale = int8_scale(amax);
            const __m256 inv = _mm256_set1_ps(1.0f / scale);
            xscale[b * nblocks + j] = scale;
            for (c = c0; c < e1; c += 32) {
                const __m256i u = quantise32(src, c, c1, inv);
                if (e1 - c >= 32) {
                    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + c), u);
                } else {
                    // e1 - c is a multiple of 4 (whole words): store those words.
                    _mm256_maskstore_epi32(reinterpret_cast<int*>(dst + c), tail_mask8((e1 - c) / 4), u);
                }
            }
        }
    }
}

}  // namespace i2a::controller::detail
