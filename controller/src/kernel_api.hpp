// Matrix-vector kernels behind plain-C interfaces.
//
// The AVX2 and AVX-512 kernels live in their own translation units compiled with the matching -m flags; they
// include nothing but this header and <immintrin.h>, and share no inline function with the rest of the library,
// so no AVX2 or AVX-512 instruction can leak into code that runs on a processor without it.
//
// Packed layout (all precisions): the rows of W are grouped in panels of 16 (the last one zero-padded). A
// panel is `ksteps` vectors of 64 bytes; vector k holds, for each of the 16 rows, the weights of input
// columns [k*E, k*E + E) where E is 1 (fp32), 2 (bf16 pairs) or 4 (int8 quads). Activations are therefore
// `ksteps` 32-bit words per batch item (one fp32, a bf16 pair or an int8 quad), broadcast one word at a time,
// and every panel's 16 outputs accumulate in one vector register: no horizontal sums.
#pragma once

#include <cstddef>
#include <cstdint>

namespace i2a::controller::detail {

/// fp32/bf16: activation words summed into one partial accumulator before it is added to the row total
/// (blocked summation keeps the rounding error of long rows small).
constexpr int kAccumulateBlock = 64;
/// int8: activation words (4 columns each) sharing one activation scale. Per-block scales keep a small
/// segment of a concatenated input (the projected instruction next to h_t) from being crushed by the
/// largest value of the whole vector.
constexpr int kInt8Block = 32;

/// Activation scales per batch item: one per int8 block of `ksteps` words.
constexpr int int8_blocks(int ksteps) { return (ksteps + kInt8Block - 1) / kInt8Block; }

/// Int8 block j of an input of `cols` columns in `ksteps` words: columns [c0, c1) and bytes [c0, e1) of the words
/// (bytes [c1, e1) are padding and encode zero).
struct Int8Span {
    int c0, c1, e1;
};
constexpr Int8Span int8_span(int j, int cols, int ksteps) {
    const int c0 = j * kInt8Block * 4;
    const int e1 = c0 + kInt8Block * 4 < ksteps * 4 ? c0 + kInt8Block * 4 : ksteps * 4;
    return {c0, e1 < cols ? e1 : cols, e1};
}

/// The symmetric activation scale of a block whose largest magnitude is `amax` (1 for an all-zero block).
constexpr float int8_scale(float amax) { return amax > 0.0f ? amax / 127.0f : 1.0f; }

/// A packed matrix as the kernels see it.
struct MatView {
    const std::uint8_t* data;     ///< panels * ksteps * 64 bytes, 64-byte aligned
    const float* bias;            ///< panels * 16 floats (zero padded)
    const float* scale;           ///< int8: per-row dequantisation scale, panels * 16 (else null)
    const std::int32_t* row_sum;  ///< int8: 128 * sum of each block's int8 weights, [panel][block][16] (else null)
    int rows;
    int panels;
    int ksteps;
    /// Whether all the weights a step reads are few enough to stay in the last-level cache between steps (the
    /// avx2 fp32 kernel prefetches for one or two items only then).
    bool cached;
};

/// y[b * ys + r] = sum_k W[r, k] x[b, k] + bias[r] (+ add[b * as + r] when `add` is not null) for r < rows,
/// b < batch. `x` holds `xs` words per item, `xscale` int8_blocks(ksteps) dequantisation scales per item (int8
/// only). `add` may alias `y` (each output reads its own addend before it is written).
using MatmulSig = void(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                       float* y, std::size_t ys, const float* add, std::size_t as);
using MatmulFn = MatmulSig*;

/// Weight columns whose inputs are one-hot (z_t: one class per latent), stored column by column so that a
/// product reads only the columns whose input is 1. Column j holds `rows` weights, padded to `padded_rows` (a
/// multiple of 16), as fp32, bf16 or int8 (int8: times the row's scale).
struct ColumnsView {
    const std::uint8_t* data;  ///< columns * padded_rows elements, 64-byte aligned
    const float* scale;        ///< int8: per-row scale, padded_rows floats (else null)
    int rows;
    int padded_rows;
};

/// y[b * ys + r] = base[b * bs + r] + the sum over s < count of column idx[b * is + s] (a negative index adds
/// nothing) for r < rows, b < batch. `base` may alias `y`; bs = 0 gives every item the same base (a bias).
using GatherSig = void(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                       const float* base, std::size_t bs, float* y, std::size_t ys);
using GatherFn = GatherSig*;

/// Converts `batch` rows of `cols` floats (stride `in_stride`) into activation words (stride `xs` words,
/// ksteps = words per row, padding words neutral) and writes int8_blocks(ksteps) scales per row (int8 only).
using PrepareSig = void(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                        int ksteps, float* xscale);
using PrepareFn = PrepareSig*;

/// In place, for each of `rows` rows of n values (row r at y + r * ys): y = silu(rmsnorm(y) * scale) (RMSNorm
/// epsilon `eps`).
using NormSiluFn = void (*)(float* y, std::size_t ys, int rows, int n, const float* scale, float eps);
/// One GRU block of n units: gates = [reset | candidate | update] (3n), out = h + sigma(u - 1) * (tanh(sigma(r) * c) -
/// h).
using GruFn = void (*)(const float* gates, const float* h, float* out, int n);

/// In place, for each of `groups` groups of `classes` logits: p = (1 - unimix) softmax(x) + unimix / classes.
using SoftmaxMixFn = void (*)(float* x, int groups, int classes, float unimix);
/// out = symlog(in) = sign(in) ln(1 + |in|) over n finite values.
using SymlogFn = void (*)(const float* in, float* out, int n);

MatmulSig matmul_f32_portable;
MatmulSig matmul_bf16_portable;
MatmulSig matmul_int8_portable;
PrepareSig prepare_f32_portable;
PrepareSig prepare_bf16_portable;
PrepareSig prepare_int8_portable;
GatherSig gather_f32_portable;
GatherSig gather_bf16_portable;
GatherSig gather_int8_portable;

#if defined(I2A_HAVE_AVX2)
MatmulSig matmul_f32_avx2;
MatmulSig matmul_bf16_avx2;
MatmulSig matmul_int8_avx2;
PrepareSig prepare_bf16_avx2;
PrepareSig prepare_int8_avx2;
GatherSig gather_f32_avx2;
GatherSig gather_bf16_avx2;
GatherSig gather_int8_avx2;
void norm_silu_avx2(float* y, std::size_t ys, int rows, int n, const float* scale, float eps);
void gru_avx2(const float* gates, const float* h, float* out, int n);
void softmax_mix_avx2(float* x, int groups, int classes, float unimix);
void symlog_avx2(const float* in, float* out, int n);
#endif
#if defined(I2A_HAVE_AVX512_F32)
MatmulSig matmul_f32_avx512;
GatherSig gather_f32_avx512;
void norm_silu_avx512(float* y, std::size_t ys, int rows, int n, const float* scale, float eps);
void gru_avx512(const float* gates, const float* h, float* out, int n);
void softmax_mix_avx512(float* x, int groups, int classes, float unimix);
void symlog_avx512(const float* in, float* out, int n);
#endif
#if defined(I2A_HAVE_AVX512_BF16)
MatmulSig matmul_bf16_avx512;
PrepareSig prepare_bf16_avx512;
GatherSig gather_bf16_avx512;
#endif
#if defined(I2A_HAVE_AVX512_INT8)
MatmulSig matmul_int8_avx512;
PrepareSig prepare_int8_avx512;
GatherSig gather_int8_avx512;
#endif

}  // namespace i2a::controller::detail
