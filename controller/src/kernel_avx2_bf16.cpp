// bf16 weights x bf16 activations, widened to fp32 in registers and accumulated with FMA (compiled with -mavx2
// -mfma; called only when the processor has them). A bf16 value is the top half of an fp32 one, so widening is a
// shift (the low element of a pair) or a mask (the high one): exact, and cheap next to the two FMAs it feeds.
#include "kernel_avx2_micro.hpp"

namespace i2a::controller::detail {
namespace {

// A function, not a namespace-scope constant: a dynamic initialiser would run AVX2 code at start-up on any processor.
inline __m256i high_halves() { return _mm256_set1_epi32(static_cast<int>(0xffff0000u)); }

struct OpBf16 {
    using Acc = __m256;
    using W = __m256;  // one column of a half's pairs, widened
    using X = __m256;  // one column of an item's pair, widened and broadcast
    // The block's activations widened once into floats, so that the hot loop only broadcasts them.
    struct Stage {
        alignas(32) float even[kAccumulateBlock];
        alignas(32) float odd[kAccumulateBlock];
    };
    static constexpr int kBlock = kAccumulateBlock;
    // Each word is two substeps (its even column, then its odd one), each one FMA per accumulator. Blocks: one item
    // with 8 halves (each half loaded and widened once per word); more items with few halves (each column's widened
    // halves live while every item of the pass meets them).
    static constexpr int kSubsteps = 2;
    static constexpr int halves_per_block(int b) { return b == 1 ? 8 : b == 2 ? 4 : b == 3 ? 3 : 2; }
    static constexpr int items_per_pass(int b) { return b <= 5 ? b : b == 6 ? 3 : 4; }
    static constexpr int kWRegs = 1, kXRegs = 1;  // registers of one weight half, of one item's activation
    // Software prefetch 2 KiB ahead at every batch size: these kernels do more work per byte than fp32 and leave the
    // hardware prefetcher behind (measured on Zen 5, one item, 50 MB from DRAM: bf16 46 -> 51 GB/s, int8 45 -> 53).
    static constexpr int kPrefetchBytes = 2048;
    static int prefetch_from(const MatView&) { return 1; }
    static int scales_per_item(int) { return 0; }
    static void stage(Stage& s, const std::uint32_t* x, int k0, int k1) {
        int k = k0;
        for (; k + 8 <= k1; k += 8) {
            const __m256i v = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(x + k));
            _mm256_store_ps(s.even + (k - k0), _mm256_castsi256_ps(_mm256_slli_epi32(v, 16)));
            _mm256_store_ps(s.odd + (k - k0), _mm256_castsi256_ps(_mm256_and_si256(v, high_halves())));
        }
        for (; k < k1; ++k) {
            const __m256i v = _mm256_set1_epi32(static_cast<int>(x[k]));
            s.even[k - k0] = _mm256_cvtss_f32(_mm256_castsi256_ps(_mm256_slli_epi32(v, 16)));
            s.odd[k - k0] = _mm256_cvtss_f32(_mm256_castsi256_ps(_mm256_and_si256(v, high_halves())));
        }
    }
    static __m256 load_x(const Stage& s, const std::uint32_t*, int, int kk, int sub) {
        return _mm256_broadcast_ss(sub == 0 ? s.even + kk : s.odd + kk);
    }
    static __m256 load_w(const std::uint8_t* p, int sub) {
        const __m256i v = _mm256_load_si256(reinterpret_cast<const __m256i*>(p));
        return _mm256_castsi256_ps(sub == 0 ? _mm256_slli_epi32(v, 16) : _mm256_and_si256(v, high_halves()));
    }
    static __m256 zero() { return _mm256_setzero_ps(); }
    // acc + w x in place (inline asm: with the intrinsic, GCC 12 picks FMA forms that overwrite a weight or
    // broadcast register it still needs, then copies and spills). The even column, then the odd one: the same order
    // for every register block.
    static __m256 dot(__m256 acc, __m256 w, __m256 x) {
        __asm__("vfmadd231ps %[w], %[x], %[acc]" : [acc] "+x"(acc) : [w] "x"(w), [x] "x"(x));
        return acc;
    }
    static __m256 fold(__m256 total, __m256 acc, const MatView&, int, int, int, const float*, int) {
        return _mm256_add_ps(total, acc);
    }
    static __m256 finish(__m256 total, const MatView&, int) { return total; }
};

struct LoadBf16 {
    using Acc = __m256;
    static constexpr int kBytes = 2;
    static __m256 zero() { return _mm256_setzero_ps(); }
    static __m256 row8(const std::uint8_t* col, int r) {
        const __m128i h = _mm_load_si128(reinterpret_cast<const __m128i*>(col + 2 * r));
        return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_cvtepu16_epi32(h), 16));
    }
    static __m256 add(__m256 a, __m256 b) { return _mm256_add_ps(a, b); }
    static __m256 finish(__m256 acc, const ColumnsView&, int) { return acc; }
};

// Round to nearest even, the bits of 8 floats with their bf16 value in the upper 16 bits (as to_bf16 in
// kernels.cpp: a NaN stays a quiet NaN).
inline __m256i round_to_bf16(__m256 f) {
    const __m256i bits = _mm256_castps_si256(f);
    const __m256i lsb = _mm256_and_si256(_mm256_srli_epi32(bits, 16), _mm256_set1_epi32(1));
    const __m256i rounded = _mm256_add_epi32(bits, _mm256_add_epi32(_mm256_set1_epi32(0x7fff), lsb));
    const __m256i magnitude = _mm256_and_si256(bits, _mm256_set1_epi32(0x7fffffff));
    const __m256i nan = _mm256_cmpgt_epi32(magnitude, _mm256_set1_epi32(0x7f800000));
    return _mm256_blendv_epi8(rounded, _mm256_or_si256(bits, _mm256_set1_epi32(0x400000)), nan);
}

}  // namespace

void matmul_bf16_avx2(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                      float* y, std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpBf16>(w, x, xs, xscale, batch, y, ys, add, as);
}

void gather_bf16_avx2(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                      const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadBf16>(c, idx, is, count, batch, base, bs, y, ys);
}

void prepare_bf16_avx2(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                       int ksteps, float*) {
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        std::uint32_t* dst = x + b * xs;
        // 16 floats -> 8 words of bf16 pairs per iteration: the upper halves of consecutive floats, packed (packus
        // works within 128-bit lanes; the permute puts the lanes back in order). Masked loads zero the padding.
        for (int k = 0; k < ksteps; k += 8) {
            const int c = 2 * k;
            const __m256 lo = _mm256_maskload_ps(src + c, tail_mask8(cols - c));
            const __m256 hi = _mm256_maskload_ps(src + c + 8, tail_mask8(cols - c - 8));
            const __m256i packed =
                _mm256_packus_epi32(_mm256_srli_epi32(round_to_bf16(lo), 16), _mm256_srli_epi32(round_to_bf16(hi), 16));
            const __m256i words = _mm256_permute4x64_epi64(packed, 0xd8);
            if (ksteps - k >= 8) {
                _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst + k), words);
            } else {
                _mm256_maskstore_epi32(reinterpret_cast<int*>(dst + k), tail_mask8(ksteps - k), words);
            }
        }
    }
}

}  // namespace i2a::controller::detail
