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
    static __m512 add(__m512 a, __m512 b) { return _mm512_add_ps(a, b); }
    static __m512 zero() { return _mm512_setzero_ps(); }
    static constexpr bool kExact = false;
    static constexpr int kBlock = kAccumulateBlock;
    static int scales_per_item(int) { return 0; }
    static __m512 dot(__m512 acc, __m512i w, __m512i x) {
        return _mm512_fmadd_ps(_mm512_castsi512_ps(w), _mm512_castsi512_ps(x), acc);
    }
    static __m512 finish(__m512 total, const MatView&, int) { return total; }
};

// exp(x) = 2^k * p(r), x = k ln2 + r, |r| <= ln2 / 2, p a degree-6 Taylor polynomial (relative error < 2e-7).
__m512 exp_ps(__m512 x) {
    x = _mm512_max_ps(_mm512_min_ps(x, _mm512_set1_ps(88.0f)), _mm512_set1_ps(-88.0f));
    const __m512 k = _mm512_roundscale_ps(_mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                          _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m512 r = _mm512_fnmadd_ps(k, _mm512_set1_ps(0.693359375f), x);
    r = _mm512_fnmadd_ps(k, _mm512_set1_ps(-2.12194440e-4f), r);
    __m512 p = _mm512_set1_ps(1.0f / 720.0f);
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 120.0f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 24.0f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f / 6.0f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(0.5f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
    p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.0f));
    return _mm512_scalef_ps(p, k);
}

// 1 / d through the 14-bit reciprocal and one Newton step (about 1 ulp; a division costs several times more).
__m512 reciprocal_ps(__m512 d) {
    const __m512 r = _mm512_rcp14_ps(d);
    return _mm512_mul_ps(r, _mm512_fnmadd_ps(d, r, _mm512_set1_ps(2.0f)));
}

__m512 sigmoid_ps(__m512 x) {
    const __m512 one = _mm512_set1_ps(1.0f);
    return reciprocal_ps(_mm512_add_ps(one, exp_ps(_mm512_sub_ps(_mm512_setzero_ps(), x))));
}

// ln(y) for finite y >= 1: y = 2^e m with m in [sqrt(1/2), sqrt(2)), ln(m) by Cephes' logf polynomial (about 1 ulp).
__m512 log_ps(__m512 y) {
    __m512 e = _mm512_getexp_ps(y);
    __m512 m = _mm512_getmant_ps(y, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_zero);
    const __mmask16 big = _mm512_cmp_ps_mask(m, _mm512_set1_ps(1.41421356f), _CMP_GT_OQ);
    m = _mm512_mask_mul_ps(m, big, m, _mm512_set1_ps(0.5f));
    e = _mm512_mask_add_ps(e, big, e, _mm512_set1_ps(1.0f));
    const __m512 f = _mm512_sub_ps(m, _mm512_set1_ps(1.0f));
    static constexpr float c[] = {7.0376836292e-2f,  -1.1514610310e-1f, 1.1676998740e-1f,
                                  -1.2420140846e-1f, 1.4249322787e-1f,  -1.6668057665e-1f,
                                  2.0000714765e-1f,  -2.4999993993e-1f, 3.3333331174e-1f};
    __m512 p = _mm512_set1_ps(c[0]);
    for (int i = 1; i < 9; ++i) p = _mm512_fmadd_ps(p, f, _mm512_set1_ps(c[i]));
    const __m512 f2 = _mm512_mul_ps(f, f);
    __m512 r = _mm512_mul_ps(_mm512_mul_ps(p, f), f2);
    r = _mm512_fmadd_ps(e, _mm512_set1_ps(-2.12194440e-4f), r);
    r = _mm512_fnmadd_ps(f2, _mm512_set1_ps(0.5f), r);
    r = _mm512_add_ps(f, r);
    return _mm512_fmadd_ps(e, _mm512_set1_ps(0.693359375f), r);
}

__mmask16 tail_mask(int left) {
    return left >= 16 ? static_cast<__mmask16>(0xffff) : static_cast<__mmask16>((1u << left) - 1u);
}

}  // namespace

void norm_silu_avx512(float* y, std::size_t ys, int rows, int n, const float* scale, float eps) {
    // Sixteen rows at a time: their sums of squares first (independent chains that overlap), then all their
    // 1 / sqrt(mean + eps) in one vector (reciprocal square root and a Newton step, no scalar square root or
    // division on each row's critical path), then the rows themselves.
    for (int r0 = 0; r0 < rows; r0 += 16) {
        const int count = rows - r0 < 16 ? rows - r0 : 16;
        alignas(64) float mean[16] = {};
        for (int r = 0; r < count; ++r) {
            const float* row = y + (r0 + r) * ys;
            __m512 sq = _mm512_setzero_ps();
            for (int i = 0; i < n; i += 16) {
                const __m512 v = _mm512_maskz_loadu_ps(tail_mask(n - i), row + i);
                sq = _mm512_fmadd_ps(v, v, sq);
            }
            mean[r] = _mm512_reduce_add_ps(sq);
        }
        const __m512 x =
            _mm512_fmadd_ps(_mm512_load_ps(mean), _mm512_set1_ps(1.0f / static_cast<float>(n)), _mm512_set1_ps(eps));
        __m512 inv = _mm512_rsqrt14_ps(x);
        inv = _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(0.5f), inv),
                            _mm512_fnmadd_ps(_mm512_mul_ps(x, inv), inv, _mm512_set1_ps(3.0f)));
        alignas(64) float inv_row[16];
        _mm512_store_ps(inv_row, inv);
        for (int r = 0; r < count; ++r) {
            float* row = y + (r0 + r) * ys;
            const __m512 k = _mm512_set1_ps(inv_row[r]);
            // Four vectors at a time, each step for all four (independent exponential chains side by side).
            constexpr int kWays = 4;
            int i = 0;
            for (; i + 16 * kWays <= n; i += 16 * kWays) {
                __m512 v[kWays], g[kWays];
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) {
                    v[u] = _mm512_mul_ps(_mm512_mul_ps(_mm512_loadu_ps(row + i + 16 * u), k),
                                         _mm512_loadu_ps(scale + i + 16 * u));
                }
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) g[u] = sigmoid_ps(v[u]);
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) _mm512_storeu_ps(row + i + 16 * u, _mm512_mul_ps(v[u], g[u]));
            }
            for (; i < n; i += 16) {
                const __mmask16 m = tail_mask(n - i);
                const __m512 v = _mm512_mul_ps(_mm512_mul_ps(_mm512_maskz_loadu_ps(m, row + i), k),
                                               _mm512_maskz_loadu_ps(m, scale + i));
                _mm512_mask_storeu_ps(row + i, m, _mm512_mul_ps(v, sigmoid_ps(v)));
            }
        }
    }
}

void gru_avx512(const float* gates, const float* h, float* out, int n) {
    const __m512 one = _mm512_set1_ps(1.0f), two = _mm512_set1_ps(2.0f);
    // Four vectors at a time, each stage for all four before the next: one vector's gates are a chain of three
    // dependent exponentials and reciprocals, and interleaving independent chains in the instruction stream
    // keeps the pipes busy (measured 52 -> 35 cycles per vector). The same operations per value.
    constexpr int kWays = 4;
    int i = 0;
    for (; i + 16 * kWays <= n; i += 16 * kWays) {
        __m512 reset[kWays], update[kWays], cand[kWays];
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) reset[v] = sigmoid_ps(_mm512_loadu_ps(gates + i + 16 * v));
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            update[v] = sigmoid_ps(_mm512_sub_ps(_mm512_loadu_ps(gates + 2 * n + i + 16 * v), one));
        }
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            const __m512 pre = _mm512_mul_ps(reset[v], _mm512_loadu_ps(gates + n + i + 16 * v));
            cand[v] = _mm512_fmsub_ps(two, sigmoid_ps(_mm512_mul_ps(two, pre)), one);  // tanh
        }
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            const __m512 hv = _mm512_loadu_ps(h + i + 16 * v);
            _mm512_storeu_ps(out + i + 16 * v, _mm512_fmadd_ps(update[v], _mm512_sub_ps(cand[v], hv), hv));
        }
    }
    for (; i < n; i += 16) {
        const __mmask16 m = tail_mask(n - i);
        const __m512 reset = sigmoid_ps(_mm512_maskz_loadu_ps(m, gates + i));
        const __m512 pre = _mm512_mul_ps(reset, _mm512_maskz_loadu_ps(m, gates + n + i));
        const __m512 cand = _mm512_fmsub_ps(two, sigmoid_ps(_mm512_mul_ps(two, pre)), one);  // tanh
        const __m512 update = sigmoid_ps(_mm512_sub_ps(_mm512_maskz_loadu_ps(m, gates + 2 * n + i), one));
        const __m512 hv = _mm512_maskz_loadu_ps(m, h + i);
        _mm512_mask_storeu_ps(out + i, m, _mm512_fmadd_ps(update, _mm512_sub_ps(cand, hv), hv));
    }
}

void symlog_avx512(const float* in, float* out, int n) {
    const __m512 one = _mm512_set1_ps(1.0f);
    for (int i = 0; i < n; i += 16) {
        const __mmask16 m = tail_mask(n - i);
        const __m512 v = _mm512_maskz_loadu_ps(m, in + i);
        const __m512 a = _mm512_abs_ps(v);
        // log1p(a) = ln(1 + a) * a / ((1 + a) - 1): the ratio undoes the rounding of 1 + a (a itself when it vanishes).
        const __m512 y = _mm512_add_ps(one, a);
        const __m512 u = _mm512_sub_ps(y, one);
        const __mmask16 exact = _mm512_cmp_ps_mask(u, _mm512_setzero_ps(), _CMP_EQ_OQ);
        const __m512 l = _mm512_mask_blend_ps(exact, _mm512_mul_ps(log_ps(y), _mm512_div_ps(a, u)), a);
        // sign(v) * l: copy v's sign bit onto l (l >= 0).
        const __m512 sign = _mm512_and_ps(v, _mm512_castsi512_ps(_mm512_set1_epi32(static_cast<int>(0x80000000u))));
        _mm512_mask_storeu_ps(out + i, m, _mm512_or_ps(l, sign));
    }
}

void softmax_mix_avx512(float* x, int groups, int classes, float unimix) {
    const __m512 mix = _mm512_set1_ps(unimix / static_cast<float>(classes));
    if (classes <= 16 && 16 % classes == 0) {
        // Several whole groups per vector: max and sum within each group of lanes by a butterfly (lane j meets
        // lane j ^ s), which leaves every lane of a group with the same result.
        const __m512i lane = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
        const int total = groups * classes;
        for (int i = 0; i < total; i += 16) {
            const __mmask16 k = tail_mask(total - i);  // whole groups only: total and 16 are multiples of classes
            const __m512 v = _mm512_maskz_loadu_ps(k, x + i);
            __m512 vmax = v;
            for (int s = 1; s < classes; s <<= 1) {
                vmax = _mm512_max_ps(vmax, _mm512_permutexvar_ps(_mm512_xor_si512(lane, _mm512_set1_epi32(s)), vmax));
            }
            const __m512 e = exp_ps(_mm512_sub_ps(v, vmax));
            __m512 sum = e;
            for (int s = 1; s < classes; s <<= 1) {
                sum = _mm512_add_ps(sum, _mm512_permutexvar_ps(_mm512_xor_si512(lane, _mm512_set1_epi32(s)), sum));
            }
            const __m512 scale = _mm512_div_ps(_mm512_set1_ps(1.0f - unimix), sum);
            _mm512_mask_storeu_ps(x + i, k, _mm512_fmadd_ps(e, scale, mix));
        }
        return;
    }
    for (int g = 0; g < groups; ++g) {
        float* v = x + static_cast<std::size_t>(g) * classes;
        __m512 vmax = _mm512_set1_ps(-3.0e38f);
        for (int i = 0; i < classes; i += 16) {
            // A masked load: the unmasked one read up to 60 bytes past the last group (ASan).
            const __mmask16 k = tail_mask(classes - i);
            vmax = _mm512_mask_max_ps(vmax, k, vmax, _mm512_maskz_loadu_ps(k, v + i));
        }
        const __m512 m = _mm512_set1_ps(_mm512_reduce_max_ps(vmax));
        __m512 sum = _mm512_setzero_ps();
        for (int i = 0; i < classes; i += 16) {
            const __mmask16 k = tail_mask(classes - i);
            const __m512 e = exp_ps(_mm512_sub_ps(_mm512_maskz_loadu_ps(k, v + i), m));
            sum = _mm512_add_ps(sum, _mm512_maskz_mov_ps(k, e));
            _mm512_mask_storeu_ps(v + i, k, e);
        }
        const __m512 scale = _mm512_set1_ps((1.0f - unimix) / _mm512_reduce_add_ps(sum));
        for (int i = 0; i < classes; i += 16) {
            const __mmask16 k = tail_mask(classes - i);
            _mm512_mask_storeu_ps(v + i, k, _mm512_fmadd_ps(_mm512_maskz_loadu_ps(k, v + i), scale, mix));
        }
    }
}

namespace {

struct LoadF32 {
    using Acc = __m512;
    static constexpr int kBytes = 4;
    static __m512 zero() { return _mm512_setzero_ps(); }
    static __m512 row16(const std::uint8_t* col, int r) {
        return _mm512_load_ps(reinterpret_cast<const float*>(col) + r);
    }
    static __m512 add(__m512 a, __m512 b) { return _mm512_add_ps(a, b); }
    static __m512 finish(__m512 acc, const ColumnsView&, int) { return acc; }
};

}  // namespace

void gather_f32_avx512(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                       const float* base, std::size_t bs, float* y, std::size_t ys) {
    gather_driver<LoadF32>(c, idx, is, count, batch, base, bs, y, ys);
}

void matmul_f32_avx512(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                       float* y, std::size_t ys, const float* add, std::size_t as) {
    matmul_driver<OpF32>(w, x, xs, xscale, batch, y, ys, add, as);
}

}  // namespace i2a::controller::detail
