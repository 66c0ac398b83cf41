// The AVX2 register-blocked kernel shared by the per-precision AVX2 translation units (compiled with -mavx2
// -mfma). The packed layout is the AVX-512 one (kernel_api.hpp): a 64-byte weight vector holds 16 rows, which an
// AVX2 register sees as two halves of 8 rows. The unit of blocking is therefore the half: half h is rows
// [8h, 8h + 8), bytes [(h & 1) * 32, +32) of each vector of panel h / 2.
//
// Each TU defines an Op: how a half's weights (Op::W) meet an activation (Op::X) into an accumulator, in how many
// substeps per word (Op::kSubsteps: bf16 takes a word's two columns one after the other), how a block's activations
// are staged (Op::stage), how the accumulator becomes 8 floats, its register blocking per batch size
// (halves_per_block, items_per_pass, the registers one W and one X take) and its software prefetch (how far ahead in
// each panel stream, from which batch size on for a given matrix). Everything here has internal linkage, and no C++
// standard header is included: no symbol is shared between TUs compiled with different instruction sets.
#pragma once

#include <immintrin.h>

#include "kernel_api.hpp"

namespace i2a::controller::detail {
namespace {

inline __m256i tail_mask8(int left) {
    const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
    return _mm256_cmpgt_epi32(_mm256_set1_epi32(left), lane);
}

// What one block of k (Op::kBlock words) of a register block needs.
template <class Op, int R, int B>
struct BlockState {
    const MatView& w;
    const std::uint8_t* half_base[R];  // half r's bytes of the first weight vector
    const std::uint8_t* panel0;        // the first panel the halves lie in
    int panels;                        // how many panels they lie in
    std::size_t pstride;
    typename Op::Stage stage[B];
    alignas(32) float total[R][B][8];
};

// Items [First, First + N) of a register block over words [k0, k1) of block j, folded into the totals. Two loop forms:
// - XLive: the N items' activations are loaded once per word and meet the R weight halves one by one;
// - WLive: the R weight halves of a substep are loaded once and meet the N items' activations one by one.
// Both add each accumulator's products in the same order (word by word, substep by substep), so results do not depend
// on the blocking, hence not on how many items share a pass.
template <class Op, int R, int B, int First, int N, bool WLive, bool Prefetch>
inline void item_pass(BlockState<Op, R, B>& s, const std::uint32_t* x, std::size_t xs, int k0, int k1, int j,
                      int nblocks, const float* xscale) {
    typename Op::Acc acc[R][N];
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r)
#pragma GCC unroll 8
        for (int b = 0; b < N; ++b) acc[r][b] = Op::zero();
    for (int k = k0; k < k1; ++k) {
        const int kk = k - k0;
        if constexpr (First == 0 && Prefetch) {
            // Op::kPrefetchBytes ahead in each panel's stream (once per block: later passes find the block in cache);
            // near a panel's end, that far into the same panel of the next register block.
            // The halves lie in R / 2 panels, or one more when the block starts at an odd half (R odd or a remainder
            // block): the first R / 2 prefetches need no test.
            const std::size_t ahead = static_cast<std::size_t>(k) * 64 + Op::kPrefetchBytes;
            const std::uint8_t* pf = s.panel0 + ahead + (ahead >= s.pstride ? (s.panels - 1) * s.pstride : 0);
#pragma GCC unroll 16
            for (int p = 0; p < R / 2; ++p)
                _mm_prefetch(reinterpret_cast<const char*>(pf + p * s.pstride), _MM_HINT_T0);
            if (s.panels > R / 2) _mm_prefetch(reinterpret_cast<const char*>(pf + (R / 2) * s.pstride), _MM_HINT_T0);
        }
        const std::size_t offset = static_cast<std::size_t>(k) * 64;
        // A word may hold several columns that the Op takes one after the other (bf16: the even, then the odd one);
        // either loop below adds them to each accumulator in that order.
        if constexpr (WLive) {
            // Column by column: each column's R weight halves stay live while every item meets them.
#pragma GCC unroll 2
            for (int sub = 0; sub < Op::kSubsteps; ++sub) {
                typename Op::W wv[R];
#pragma GCC unroll 16
                for (int r = 0; r < R; ++r) wv[r] = Op::load_w(s.half_base[r] + offset, sub);
#pragma GCC unroll 8
                for (int b = 0; b < N; ++b) {
                    const typename Op::X xv = Op::load_x(s.stage[First + b], x + (First + b) * xs, k, kk, sub);
#pragma GCC unroll 16
                    for (int r = 0; r < R; ++r) acc[r][b] = Op::dot(acc[r][b], wv[r], xv);
                }
            }
        } else {
            // Half by half: every item's columns stay live while each half's weights meet them.
            typename Op::X xv[N][Op::kSubsteps];
#pragma GCC unroll 8
            for (int b = 0; b < N; ++b)
#pragma GCC unroll 2
                for (int sub = 0; sub < Op::kSubsteps; ++sub) {
                    xv[b][sub] = Op::load_x(s.stage[First + b], x + (First + b) * xs, k, kk, sub);
                }
#pragma GCC unroll 16
            for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
                for (int sub = 0; sub < Op::kSubsteps; ++sub) {
                    const typename Op::W wv = Op::load_w(s.half_base[r] + offset, sub);
#pragma GCC unroll 8
                    for (int b = 0; b < N; ++b) acc[r][b] = Op::dot(acc[r][b], wv, xv[b][sub]);
                }
        }
    }
    // The totals are read only after the block's products (see the AVX-512 kernel: otherwise GCC keeps them in
    // registers around the hot loop and spills accumulators).
    __asm__ volatile("" : : "r"(&s.total[0][0][0]) : "memory");
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r)
#pragma GCC unroll 8
        for (int b = 0; b < N; ++b) {
            float* t = s.total[r][First + b];
            _mm256_store_ps(t, Op::fold(_mm256_load_ps(t), acc[r][b], s.w, 0, j, nblocks, xscale, First + b));
        }
    __asm__ volatile("" : : "r"(&s.total[0][0][0]) : "memory");
}

// Every pass of Op::kPass(B) items (the last one shorter) over one block.
template <class Op, int R, int B, int First, bool Prefetch>
inline void item_passes(BlockState<Op, R, B>& s, const std::uint32_t* x, std::size_t xs, int k0, int k1, int j,
                        int nblocks, const float* xscale) {
    constexpr int C = Op::items_per_pass(B);
    constexpr int N = B - First < C ? B - First : C;
    // Whichever of the weight halves and the activations take fewer registers stay live.
    constexpr bool WLive = R * Op::kWRegs <= N * Op::kXRegs;
    item_pass<Op, R, B, First, N, WLive, Prefetch>(s, x, xs, k0, k1, j, nblocks, xscale);
    if constexpr (First + N < B) item_passes<Op, R, B, First + N, Prefetch>(s, x, xs, k0, k1, j, nblocks, xscale);
}

// R halves x B items over all k: per block, the items' activations are staged (Op::stage), then each pass of items
// runs over the block (the block's weights, read from memory by the first pass, are in L1 for the others). The k range
// is cut into Op::kBlock blocks whose partial sums are folded into fp32 totals.
template <class Op, int R, int B>
inline void micro(const MatView& w, int half0, const std::uint32_t* x, std::size_t xs, const float* xscale, float* y,
                  std::size_t ys, const float* add, std::size_t as) {
    BlockState<Op, R, B> s{w, {}, nullptr, 0, static_cast<std::size_t>(w.ksteps) * 64, {}, {}};
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r)
#pragma GCC unroll 8
        for (int b = 0; b < B; ++b) _mm256_store_ps(s.total[r][b], _mm256_setzero_ps());
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r) {
        const int h = half0 + r;
        s.half_base[r] = w.data + static_cast<std::size_t>(h >> 1) * s.pstride + (h & 1) * 32;
    }
    s.panels = ((half0 + R - 1) >> 1) - (half0 >> 1) + 1;
    s.panel0 = w.data + static_cast<std::size_t>(half0 >> 1) * s.pstride;
    const int nblocks = (w.ksteps + Op::kBlock - 1) / Op::kBlock;
    for (int j = 0; j < nblocks; ++j) {
        const int k0 = j * Op::kBlock;
        const int k1 = k0 + Op::kBlock < w.ksteps ? k0 + Op::kBlock : w.ksteps;
#pragma GCC unroll 8
        for (int b = 0; b < B; ++b) Op::stage(s.stage[b], x + b * xs, k0, k1);
        // Software prefetch from Op's batch size on (Op::prefetch_from).
        if (B >= Op::prefetch_from(w)) {
            item_passes<Op, R, B, 0, true>(s, x, xs, k0, k1, j, nblocks, xscale);
        } else {
            item_passes<Op, R, B, 0, false>(s, x, xs, k0, k1, j, nblocks, xscale);
        }
    }
#pragma GCC unroll 16
    for (int r = 0; r < R; ++r) {
        const int row0 = (half0 + r) * 8;
        const int left = w.rows - row0;
        const __m256 bias = _mm256_load_ps(w.bias + row0);
#pragma GCC unroll 8
        for (int b = 0; b < B; ++b) {
            __m256 v = _mm256_add_ps(Op::finish(_mm256_load_ps(s.total[r][b]), w, row0), bias);
            if (left >= 8) {
                if (add != nullptr) v = _mm256_add_ps(v, _mm256_loadu_ps(add + b * as + row0));
                _mm256_storeu_ps(y + b * ys + row0, v);
            } else {
                const __m256i m = tail_mask8(left);
                if (add != nullptr) v = _mm256_add_ps(v, _mm256_maskload_ps(add + b * as + row0, m));
                _mm256_maskstore_ps(y + b * ys + row0, m, v);
            }
        }
    }
}

// Halves [h_begin, h_end) for B items: blocks of Op's R(B) halves first, then smaller ones for the remainder.
template <class Op, int B>
inline void halves_loop(const MatView& w, int h_begin, int h_end, const std::uint32_t* x, std::size_t xs,
                        const float* xscale, float* y, std::size_t ys, const float* add, std::size_t as) {
    constexpr int R = Op::halves_per_block(B);
    int h = h_begin;
    for (; h + R <= h_end; h += R) micro<Op, R, B>(w, h, x, xs, xscale, y, ys, add, as);
    if constexpr (R > 4) {
        for (; h + 4 <= h_end; h += 4) micro<Op, 4, B>(w, h, x, xs, xscale, y, ys, add, as);
    }
    if constexpr (R > 2) {
        for (; h + 2 <= h_end; h += 2) micro<Op, 2, B>(w, h, x, xs, xscale, y, ys, add, as);
    }
    if constexpr (R > 1) {
        for (; h < h_end; ++h) micro<Op, 1, B>(w, h, x, xs, xscale, y, ys, add, as);
    }
}

template <class Op>
inline void chunk(const MatView& w, int h_begin, int h_end, const std::uint32_t* x, std::size_t xs, const float* xscale,
                  int batch, float* y, std::size_t ys, const float* add, std::size_t as) {
    using Fn = void (*)(const MatView&, int, int, const std::uint32_t*, std::size_t, const float*, float*, std::size_t,
                        const float*, std::size_t);
    static constexpr Fn loops[8] = {&halves_loop<Op, 1>, &halves_loop<Op, 2>, &halves_loop<Op, 3>, &halves_loop<Op, 4>,
                                    &halves_loop<Op, 5>, &halves_loop<Op, 6>, &halves_loop<Op, 7>, &halves_loop<Op, 8>};
    const int b = batch < 1 ? 1 : (batch > 8 ? 8 : batch);
    loops[b - 1](w, h_begin, h_end, x, xs, xscale, y, ys, add, as);
}

// Up to 8 items: one pass over the weights. More: for each pair of panels (4 halves, 32 rows, small enough to stay
// in L1/L2) every chunk of 8 items, so the weights still come from memory once.
template <class Op>
inline void matmul_driver(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                          float* y, std::size_t ys, const float* add, std::size_t as) {
    // Halves that hold rows: the last panel's second half is skipped when the rows end in its first.
    const int halves = (w.rows + 7) / 8;
    if (batch <= 8) {
        chunk<Op>(w, 0, halves, x, xs, xscale, batch, y, ys, add, as);
        return;
    }
    for (int h = 0; h < halves; h += 4) {
        const int h_end = h + 4 < halves ? h + 4 : halves;
        for (int b = 0; b < batch; b += 8) {
            const int n = batch - b < 8 ? batch - b : 8;
            const float* sc = xscale ? xscale + static_cast<std::size_t>(b) * Op::scales_per_item(w.ksteps) : nullptr;
            chunk<Op>(w, h, h_end, x + b * xs, xs, sc, n, y + b * ys, ys, add ? add + b * as : nullptr, as);
        }
    }
}

// One-hot columns: Load::row8(column, r) widens 8 weights of a column to fp32 (fp32, bf16) or int32 (int8), Load
// accumulates them (exactly, for int8) and Load::finish turns 8 sums into floats. Up to 12 vectors of rows at a
// time, so that each chosen column is read as one contiguous run.
template <class Load>
inline void gather_driver(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                          const float* base, std::size_t bs, float* y, std::size_t ys) {
    constexpr int kVectors = 12;
    for (int b = 0; b < batch; ++b) {
        const std::int32_t* ib = idx + b * is;
        for (int r0 = 0; r0 < c.rows; r0 += 8 * kVectors) {
            const int vectors = (c.rows - r0 + 7) / 8 < kVectors ? (c.rows - r0 + 7) / 8 : kVectors;
            typename Load::Acc acc[kVectors];
#pragma GCC unroll 12
            for (int v = 0; v < kVectors; ++v) acc[v] = Load::zero();
            for (int s = 0; s < count; ++s) {
                if (ib[s] < 0) continue;
                const std::uint8_t* col = c.data + static_cast<std::size_t>(ib[s]) * c.padded_rows * Load::kBytes;
#pragma GCC unroll 12
                for (int v = 0; v < kVectors; ++v) {
                    if (v < vectors) acc[v] = Load::add(acc[v], Load::row8(col, r0 + 8 * v));
                }
            }
#pragma GCC unroll 12
            for (int v = 0; v < kVectors; ++v) {
                if (v >= vectors) break;
                const int r = r0 + 8 * v;
                const __m256 sum = Load::finish(acc[v], c, r);
                if (c.rows - r >= 8) {
                    _mm256_storeu_ps(y + b * ys + r, _mm256_add_ps(_mm256_loadu_ps(base + b * bs + r), sum));
                } else {
                    const __m256i m = tail_mask8(c.rows - r);
                    _mm256_maskstore_ps(y + b * ys + r, m,
                                        _mm256_add_ps(_mm256_maskload_ps(base + b * bs + r, m), sum));
                }
            }
        }
    }
}

}  // namespace
}  // namespace i2a::controller::detail
