// The AVX-512 register-blocked kernel shared by the per-precision translation units. Each TU defines an Op
// (how one 64-byte weight vector meets one broadcast activation word, and how the accumulator becomes 16
// floats) and instantiates matmul_driver<Op>. Everything here has internal linkage: no symbol is shared
// between TUs compiled with different instruction sets.
#pragma once

// GCC 12's AVX-512 intrinsics pass an intentionally undefined vector as the unused merge source and then warn
// about it wherever they are inlined; the value is never read. Only these kernel TUs include this header.
#pragma GCC diagnostic ignored "-Wuninitialized"
#if !defined(__clang__)  // a GCC-only warning group; clang warns about the pragma itself
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <immintrin.h>

#include <array>
#include <utility>

#include "kernel_api.hpp"

namespace i2a::controller::detail {
namespace {

// How far ahead each panel stream is prefetched, and from which batch on: the hardware prefetcher alone leaves the
// batched (compute-heavy) loops waiting on DRAM when the weights do not fit in the last-level cache, but for one
// or two items (eight panel streams, little work per byte) the software prefetches only compete with it. Measured
// on a 25 MB int8 matrix: batch 1 streams 62-67 GB/s without them and 47-48 GB/s with them, batch 8 reaches 400
// GOP/s without and 520-570 GOP/s with.
constexpr int kPrefetchBytes = 4096;
constexpr int kPrefetchMinBatch = 3;

// P panels (16 rows each) x B batch items of accumulators. Each weight vector is loaded once and used B times;
// each broadcast activation is used P times. The k range is cut into Op::kBlock blocks whose partial sums
// are folded into fp32 totals (blocked summation for fp32/bf16, per-block activation scales for int8).
template <class Op, int P, int B>
inline void micro(const MatView& w, int panel0, const std::uint32_t* x, std::size_t xs, const float* xscale, float* y,
                  std::size_t ys, const float* add, std::size_t as) {
    // Small register blocks (few panels, one item) also split k over U interleaved accumulator sets, so that
    // at least 8 independent chains cover the dot-product latency. Only where the sum is exact (int8):
    // floating-point results must not depend on how many agents share the pass.
    constexpr int U = !Op::kExact || P * B >= 8 ? 1 : 8 / (P * B);
    // Block totals live in memory (touched once per block) so that all 32 vector registers can hold the
    // P x B x U accumulators, the broadcasts and the weight vectors of the hot loop.
    alignas(64) float total[P][B][16];
#pragma GCC unroll 8
    for (int p = 0; p < P; ++p)
#pragma GCC unroll 8
        for (int b = 0; b < B; ++b) _mm512_store_ps(total[p][b], _mm512_setzero_ps());
    typename Op::Acc acc[P][B][U];
    const std::size_t pstride = static_cast<std::size_t>(w.ksteps) * 64;
    const std::uint8_t* base = w.data + static_cast<std::size_t>(panel0) * pstride;
    const int nblocks = (w.ksteps + Op::kBlock - 1) / Op::kBlock;
    for (int j = 0; j < nblocks; ++j) {
        const int k0 = j * Op::kBlock;
        const int k1 = k0 + Op::kBlock < w.ksteps ? k0 + Op::kBlock : w.ksteps;
#pragma GCC unroll 8
        for (int p = 0; p < P; ++p)
#pragma GCC unroll 8
            for (int b = 0; b < B; ++b)
#pragma GCC unroll 8
                for (int u = 0; u < U; ++u) acc[p][b][u] = Op::zero();
        auto step = [&](int k, int u) {
            __m512i xv[B];
#pragma GCC unroll 8
            for (int b = 0; b < B; ++b) xv[b] = _mm512_set1_epi32(static_cast<int>(x[b * xs + k]));
            // kPrefetchBytes ahead in each panel's stream; near a panel's end, that far into the same panel of
            // the next register block (the panels of this block are read side by side, then the next P).
            const std::size_t ahead = static_cast<std::size_t>(k) * 64 + kPrefetchBytes;
            const std::uint8_t* pf = base + ahead + (ahead >= pstride ? (P - 1) * pstride : 0);
#pragma GCC unroll 8
            for (int p = 0; p < P; ++p) {
                const __m512i wv = _mm512_load_si512(reinterpret_cast<const void*>(base + p * pstride + k * 64));
                if constexpr (B >= kPrefetchMinBatch) {
                    _mm_prefetch(reinterpret_cast<const char*>(pf + p * pstride), _MM_HINT_T0);
                }
#pragma GCC unroll 8
                for (int b = 0; b < B; ++b) acc[p][b][u] = Op::dot(acc[p][b][u], wv, xv[b]);
            }
        };
        int k = k0;
        for (; k + U <= k1; k += U) {
#pragma GCC unroll 8
            for (int u = 0; u < U; ++u) step(k + u, u);
        }
        for (; k < k1; ++k) step(k, 0);
        // The totals are read only after the block's products: without this, GCC loads them before the hot loop
        // and spills them around it (measured: the batched int8 kernel ~5% faster in L2, fp32 single item too;
        // int8 single item ~5% slower with it).
        if constexpr (B > 1 || !Op::kExact) __asm__ volatile("" : : "r"(&total[0][0][0]) : "memory");
#pragma GCC unroll 8
        for (int p = 0; p < P; ++p)
#pragma GCC unroll 8
            for (int b = 0; b < B; ++b) {
#pragma GCC unroll 8
                for (int u = 1; u < U; ++u) acc[p][b][0] = Op::add(acc[p][b][0], acc[p][b][u]);
                _mm512_store_ps(total[p][b], Op::fold(_mm512_load_ps(total[p][b]), acc[p][b][0], w, panel0 + p, j,
                                                      nblocks, xscale, b));
            }
        __asm__ volatile("" : : "r"(&total[0][0][0]) : "memory");
    }
#pragma GCC unroll 8
    for (int p = 0; p < P; ++p) {
        const int row0 = (panel0 + p) * 16;
        const int left = w.rows - row0;
        const __mmask16 mask = left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1u);
        const __m512 bias = _mm512_load_ps(w.bias + row0);
#pragma GCC unroll 8
        for (int b = 0; b < B; ++b) {
            __m512 v = _mm512_add_ps(Op::finish(_mm512_load_ps(total[p][b]), w, row0), bias);
            if (add != nullptr) v = _mm512_add_ps(v, _mm512_maskz_loadu_ps(mask, add + b * as + row0));
            _mm512_mask_storeu_ps(y + b * ys + row0, mask, v);
        }
    }
}

// Panels [p_begin, p_end) for B items: big register blocks first, then smaller ones for the remainder. Up to
// 16 accumulators (two dot-product pipes of latency ~4 need 8 or more in flight) plus B broadcasts and P
// weight vectors stay within the 32 registers.
template <class Op, int B>
inline void panels_loop(const MatView& w, int p_begin, int p_end, const std::uint32_t* x, std::size_t xs,
                        const float* xscale, float* y, std::size_t ys, const float* add, std::size_t as) {
    constexpr int P = B <= 2 ? 8 : (B <= 4 ? 4 : 2);
    int p = p_begin;
    for (; p + P <= p_end; p += P) micro<Op, P, B>(w, p, x, xs, xscale, y, ys, add, as);
    if constexpr (P > 4) {
        for (; p + 4 <= p_end; p += 4) micro<Op, 4, B>(w, p, x, xs, xscale, y, ys, add, as);
    }
    if constexpr (P > 2) {
        for (; p + 2 <= p_end; p += 2) micro<Op, 2, B>(w, p, x, xs, xscale, y, ys, add, as);
    }
    for (; p < p_end; ++p) micro<Op, 1, B>(w, p, x, xs, xscale, y, ys, add, as);
}

// panels_loop<Op, B> for B = 1..8, indexed by B - 1: the batch picks its register blocking once per chunk.
template <class Op, int... I>
constexpr auto panels_loops(std::integer_sequence<int, I...>) noexcept {
    using Fn = void (*)(const MatView&, int, int, const std::uint32_t*, std::size_t, const float*, float*, std::size_t,
                        const float*, std::size_t);
    return std::array<Fn, sizeof...(I)>{&panels_loop<Op, I + 1>...};
}

template <class Op>
inline void chunk(const MatView& w, int p_begin, int p_end, const std::uint32_t* x, std::size_t xs, const float* xscale,
                  int batch, float* y, std::size_t ys, const float* add, std::size_t as) {
    static constexpr auto loops = panels_loops<Op>(std::make_integer_sequence<int, 8>{});
    const int b = batch < 1 ? 1 : (batch > 8 ? 8 : batch);
    loops[static_cast<std::size_t>(b - 1)](w, p_begin, p_end, x, xs, xscale, y, ys, add, as);
}

// Up to 8 items: one pass over the weights. More: for each pair of panels (32 rows, small enough to stay in
// L1/L2) every chunk of 8 items, so the weights still come from memory once.
template <class Op>
inline void matmul_driver(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                          float* y, std::size_t ys, const float* add, std::size_t as) {
    if (batch <= 8) {
        chunk<Op>(w, 0, w.panels, x, xs, xscale, batch, y, ys, add, as);
        return;
    }
    for (int p = 0; p < w.panels; p += 2) {
        const int p_end = p + 2 < w.panels ? p + 2 : w.panels;
        for (int b = 0; b < batch; b += 8) {
            const int n = batch - b < 8 ? batch - b : 8;
            const float* sc = xscale ? xscale + static_cast<std::size_t>(b) * Op::scales_per_item(w.ksteps) : nullptr;
            chunk<Op>(w, p, p_end, x + b * xs, xs, sc, n, y + b * ys, ys, add ? add + b * as : nullptr, as);
        }
    }
}

// One-hot columns: Load::row16(column, r) widens 16 weights of a column to fp32 (fp32, bf16) or int32 (int8), Load
// accumulates them (exactly, for int8) and Load::finish turns 16 sums into floats. Up to 8 vectors of rows at a
// time, so that each chosen column is read as one contiguous run.
template <class Load>
inline void gather_driver(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                          const float* base, std::size_t bs, float* y, std::size_t ys) {
    for (int b = 0; b < batch; ++b) {
        const std::int32_t* ib = idx + b * is;
        for (int r0 = 0; r0 < c.rows; r0 += 128) {
            const int vectors = (c.rows - r0 + 15) / 16 < 8 ? (c.rows - r0 + 15) / 16 : 8;
            typename Load::Acc acc[8];
#pragma GCC unroll 8
            for (int v = 0; v < 8; ++v) acc[v] = Load::zero();
            for (int s = 0; s < count; ++s) {
                if (ib[s] < 0) continue;
                const std::uint8_t* col = c.data + static_cast<std::size_t>(ib[s]) * c.padded_rows * Load::kBytes;
#pragma GCC unroll 8
                for (int v = 0; v < 8; ++v) {
                    if (v < vectors) acc[v] = Load::add(acc[v], Load::row16(col, r0 + 16 * v));
                }
            }
#pragma GCC unroll 8
            for (int v = 0; v < 8; ++v) {
                if (v >= vectors) break;
                const int r = r0 + 16 * v;
                const __mmask16 mask = c.rows - r >= 16 ? static_cast<__mmask16>(0xffff)
                                                        : static_cast<__mmask16>((1u << (c.rows - r)) - 1u);
                const __m512 sum = Load::finish(acc[v], c, r);
                _mm512_mask_storeu_ps(y + b * ys + r, mask,
                                      _mm512_add_ps(_mm512_maskz_loadu_ps(mask, base + b * bs + r), sum));
            }
        }
    }
}

}  // namespace
}  // namespace i2a::controller::detail
