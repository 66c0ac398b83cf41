// The element-wise passes of a step with AVX2 + FMA (compiled with -mavx2 -mfma; called only when the processor has
// them): RMSNorm + SiLU, the GRU gates, the latents' softmax with unimix and symlog. The same arithmetic as the
// AVX-512 ones (kernel_avx512_f32.cpp) on 8 lanes, with the exponent and mantissa taken apart by integer operations
// where AVX-512 has instructions for them.
#include "kernel_avx2_micro.hpp"

namespace i2a::controller::detail {
namespace {

// exp(x) = 2^k * p(r), x = k ln2 + r, |r| <= ln2 / 2, p a degree-6 Taylor polynomial (relative error < 2e-7); 2^k is
// built in the exponent field (x is clamped so that k + 127 stays in [1, 254]).
__m256 exp_ps(__m256 x) {
    x = _mm256_max_ps(_mm256_min_ps(x, _mm256_set1_ps(88.0f)), _mm256_set1_ps(-87.0f));
    const __m256 k = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                     _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
    __m256 r = _mm256_fnmadd_ps(k, _mm256_set1_ps(0.693359375f), x);
    r = _mm256_fnmadd_ps(k, _mm256_set1_ps(-2.12194440e-4f), r);
    __m256 p = _mm256_set1_ps(1.0f / 720.0f);
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 120.0f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 24.0f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f / 6.0f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(0.5f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
    p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.0f));
    const __m256i e = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(k), _mm256_set1_epi32(127)), 23);
    return _mm256_mul_ps(p, _mm256_castsi256_ps(e));
}

// 1 / d through the 12-bit reciprocal and one Newton step (a division costs several times more).
__m256 reciprocal_ps(__m256 d) {
    const __m256 r = _mm256_rcp_ps(d);
    return _mm256_mul_ps(r, _mm256_fnmadd_ps(d, r, _mm256_set1_ps(2.0f)));
}

__m256 sigmoid_ps(__m256 x) {
    return reciprocal_ps(_mm256_add_ps(_mm256_set1_ps(1.0f), exp_ps(_mm256_sub_ps(_mm256_setzero_ps(), x))));
}

// ln(y) for finite y >= 1: y = 2^e m with m in [sqrt(1/2), sqrt(2)), ln(m) by Cephes' logf polynomial (about 1 ulp).
__m256 log_ps(__m256 y) {
    const __m256i bits = _mm256_castps_si256(y);
    __m256 e = _mm256_cvtepi32_ps(_mm256_sub_epi32(_mm256_srli_epi32(bits, 23), _mm256_set1_epi32(127)));
    __m256 m = _mm256_castsi256_ps(
        _mm256_or_si256(_mm256_and_si256(bits, _mm256_set1_epi32(0x007fffff)), _mm256_set1_epi32(0x3f800000)));
    const __m256 big = _mm256_cmp_ps(m, _mm256_set1_ps(1.41421356f), _CMP_GT_OQ);
    m = _mm256_blendv_ps(m, _mm256_mul_ps(m, _mm256_set1_ps(0.5f)), big);
    e = _mm256_add_ps(e, _mm256_and_ps(big, _mm256_set1_ps(1.0f)));
    const __m256 f = _mm256_sub_ps(m, _mm256_set1_ps(1.0f));
    static constexpr float c[] = {7.0376836292e-2f,  -1.1514610310e-1f, 1.1676998740e-1f,
                                  -1.2420140846e-1f, 1.4249322787e-1f,  -1.6668057665e-1f,
                                  2.0000714765e-1f,  -2.4999993993e-1f, 3.3333331174e-1f};
    __m256 p = _mm256_set1_ps(c[0]);
    for (int i = 1; i < 9; ++i) p = _mm256_fmadd_ps(p, f, _mm256_set1_ps(c[i]));
    const __m256 f2 = _mm256_mul_ps(f, f);
    __m256 r = _mm256_mul_ps(_mm256_mul_ps(p, f), f2);
    r = _mm256_fmadd_ps(e, _mm256_set1_ps(-2.12194440e-4f), r);
    r = _mm256_fnmadd_ps(f2, _mm256_set1_ps(0.5f), r);
    r = _mm256_add_ps(f, r);
    return _mm256_fmadd_ps(e, _mm256_set1_ps(0.693359375f), r);
}

float reduce_add(__m256 v) {
    __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    s = _mm_add_ps(s, _mm_movehl_ps(s, s));
    s = _mm_add_ss(s, _mm_movehdup_ps(s));
    return _mm_cvtss_f32(s);
}

float reduce_max(__m256 v) {
    __m128 m = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
    m = _mm_max_ps(m, _mm_movehl_ps(m, m));
    m = _mm_max_ss(m, _mm_movehdup_ps(m));
    return _mm_cvtss_f32(m);
}

}  // namespace

void norm_silu_avx2(float* y, std::size_t ys, int rows, int n, const float* scale, float eps) {
    // Eight rows at a time: their sums of squares first (independent chains that overlap), then all their
    // 1 / sqrt(mean + eps) in one vector (reciprocal square root and a Newton step), then the rows themselves.
    for (int r0 = 0; r0 < rows; r0 += 8) {
        const int count = rows - r0 < 8 ? rows - r0 : 8;
        alignas(32) float mean[8] = {};
        for (int r = 0; r < count; ++r) {
            const float* row = y + (r0 + r) * ys;
            __m256 sq = _mm256_setzero_ps();
            int i = 0;
            for (; i + 8 <= n; i += 8) {
                const __m256 v = _mm256_loadu_ps(row + i);
                sq = _mm256_fmadd_ps(v, v, sq);
            }
            if (i < n) {
                const __m256 v = _mm256_maskload_ps(row + i, tail_mask8(n - i));
                sq = _mm256_fmadd_ps(v, v, sq);
            }
            mean[r] = reduce_add(sq);
        }
        const __m256 x =
            _mm256_fmadd_ps(_mm256_load_ps(mean), _mm256_set1_ps(1.0f / static_cast<float>(n)), _mm256_set1_ps(eps));
        __m256 inv = _mm256_rsqrt_ps(x);
        inv = _mm256_mul_ps(_mm256_mul_ps(_mm256_set1_ps(0.5f), inv),
                            _mm256_fnmadd_ps(_mm256_mul_ps(x, inv), inv, _mm256_set1_ps(3.0f)));
        alignas(32) float inv_row[8];
        _mm256_store_ps(inv_row, inv);
        for (int r = 0; r < count; ++r) {
            float* row = y + (r0 + r) * ys;
            const __m256 k = _mm256_set1_ps(inv_row[r]);
            // Four vectors at a time, each step for all four (independent exponential chains side by side).
            constexpr int kWays = 4;
            int i = 0;
            for (; i + 8 * kWays <= n; i += 8 * kWays) {
                __m256 v[kWays], g[kWays];
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) {
                    v[u] = _mm256_mul_ps(_mm256_mul_ps(_mm256_loadu_ps(row + i + 8 * u), k),
                                         _mm256_loadu_ps(scale + i + 8 * u));
                }
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) g[u] = sigmoid_ps(v[u]);
#pragma GCC unroll 4
                for (int u = 0; u < kWays; ++u) _mm256_storeu_ps(row + i + 8 * u, _mm256_mul_ps(v[u], g[u]));
            }
            for (; i < n; i += 8) {
                const __m256i m = tail_mask8(n - i);
                const __m256 v =
                    _mm256_mul_ps(_mm256_mul_ps(_mm256_maskload_ps(row + i, m), k), _mm256_maskload_ps(scale + i, m));
                _mm256_maskstore_ps(row + i, m, _mm256_mul_ps(v, sigmoid_ps(v)));
            }
        }
    }
}

void gru_avx2(const float* gates, const float* h, float* out, int n) {
    const __m256 one = _mm256_set1_ps(1.0f), two = _mm256_set1_ps(2.0f);
    // Four vectors at a time, each stage for all four before the next: one vector's gates are a chain of three
    // dependent exponentials and reciprocals, and interleaving independent chains keeps the pipes busy (measured on
    // Zen 5: 12 -> 9 ns per vector of 8).
    constexpr int kWays = 4;
    int i = 0;
    for (; i + 8 * kWays <= n; i += 8 * kWays) {
        __m256 reset[kWays], update[kWays], cand[kWays];
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) reset[v] = sigmoid_ps(_mm256_loadu_ps(gates + i + 8 * v));
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            update[v] = sigmoid_ps(_mm256_sub_ps(_mm256_loadu_ps(gates + 2 * n + i + 8 * v), one));
        }
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            const __m256 pre = _mm256_mul_ps(reset[v], _mm256_loadu_ps(gates + n + i + 8 * v));
            cand[v] = _mm256_fmsub_ps(two, sigmoid_ps(_mm256_mul_ps(two, pre)), one);  // tanh
        }
#pragma GCC unroll 4
        for (int v = 0; v < kWays; ++v) {
            const __m256 hv = _mm256_loadu_ps(h + i + 8 * v);
            _mm256_storeu_ps(out + i + 8 * v, _mm256_fmadd_ps(update[v], _mm256_sub_ps(cand[v], hv), hv));
        }
    }
    for (; i < n; i += 8) {
        const __m256i m = tail_mask8(n - i);
        const __m256 reset = sigmoid_ps(_mm256_maskload_ps(gates + i, m));
        const __m256 pre = _mm256_mul_ps(reset, _mm256_maskload_ps(gates + n + i, m));
        const __m256 cand = _mm256_fmsub_ps(two, sigmoid_ps(_mm256_mul_ps(two, pre)), one);  // tanh
        const __m256 update = sigmoid_ps(_mm256_sub_ps(_mm256_maskload_ps(gates + 2 * n + i, m), one));
        const __m256 hv = _mm256_maskload_ps(h + i, m);
        _mm256_maskstore_ps(out + i, m, _mm256_fmadd_ps(update, _mm256_sub_ps(cand, hv), hv));
    }
}

void symlog_avx2(const float* in, float* out, int n) {
    const __m256 one = _mm256_set1_ps(1.0f);
    for (int i = 0; i < n; i += 8) {
        const __m256i mask = tail_mask8(n - i);
        const __m256 v = _mm256_maskload_ps(in + i, mask);
        const __m256 a = _mm256_andnot_ps(_mm256_set1_ps(-0.0f), v);
        // log1p(a) = ln(1 + a) * a / ((1 + a) - 1): the ratio undoes the rounding of 1 + a (a itself when it vanishes).
        const __m256 y = _mm256_add_ps(one, a);
        const __m256 u = _mm256_sub_ps(y, one);
        const __m256 exact = _mm256_cmp_ps(u, _mm256_setzero_ps(), _CMP_EQ_OQ);
        const __m256 l = _mm256_blendv_ps(_mm256_mul_ps(log_ps(y), _mm256_div_ps(a, u)), a, exact);
        // sign(v) * l: copy v's sign bit onto l (l >= 0).
        _mm256_maskstore_ps(out + i, mask, _mm256_or_ps(l, _mm256_and_ps(v, _mm256_set1_ps(-0.0f))));
    }
}

void softmax_mix_avx2(float* x, int groups, int classes, float unimix) {
    const __m256 mix = _mm256_set1_ps(unimix / static_cast<float>(classes));
    if (classes <= 8 && 8 % classes == 0) {
        // Several whole groups per vector: max and sum within each group of lanes by a butterfly (lane j meets
        // lane j ^ s), which leaves every lane of a group with the same result.
        const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
        const int total = groups * classes;
        for (int i = 0; i < total; i += 8) {
            const __m256i m = tail_mask8(total - i);  // whole groups only: total and 8 are multiples of classes
            const __m256 v = _mm256_maskload_ps(x + i, m);
            __m256 vmax = v;
            for (int s = 1; s < classes; s <<= 1) {
                const __m256i other = _mm256_xor_si256(lane, _mm256_set1_epi32(s));
                vmax = _mm256_max_ps(vmax, _mm256_permutevar8x32_ps(vmax, other));
            }
            const __m256 e = exp_ps(_mm256_sub_ps(v, vmax));
            __m256 sum = e;
            for (int s = 1; s < classes; s <<= 1) {
                const __m256i other = _mm256_xor_si256(lane, _mm256_set1_epi32(s));
                sum = _mm256_add_ps(sum, _mm256_permutevar8x32_ps(sum, other));
            }
            const __m256 scale = _mm256_div_ps(_mm256_set1_ps(1.0f - unimix), sum);
            _mm256_maskstore_ps(x + i, m, _mm256_fmadd_ps(e, scale, mix));
        }
        return;
    }
    const __m256 lowest = _mm256_set1_ps(-3.0e38f);
    for (int g = 0; g < groups; ++g) {
        float* v = x + static_cast<std::size_t>(g) * classes;
        __m256 vmax = lowest;
        for (int i = 0; i < classes; i += 8) {
            const __m256i m = tail_mask8(classes - i);
            vmax = _mm256_max_ps(vmax, _mm256_blendv_ps(lowest, _mm256_maskload_ps(v + i, m), _mm256_castsi256_ps(m)));
        }
        const __m256 top = _mm256_set1_ps(reduce_max(vmax));
        __m256 sum = _mm256_setzero_ps();
        for (int i = 0; i < classes; i += 8) {
            const __m256i m = tail_mask8(classes - i);
            const __m256 e =
                _mm256_and_ps(exp_ps(_mm256_sub_ps(_mm256_maskload_ps(v + i, m), top)), _mm256_castsi256_ps(m));
            sum = _mm256_add_ps(sum, e);
            _mm256_maskstore_ps(v + i, m, e);
        }
        const __m256 scale = _mm256_set1_ps((1.0f - unimix) / reduce_add(sum));
        for (int i = 0; i < classes; i += 8) {
            const __m256i m = tail_mask8(classes - i);
            _mm256_maskstore_ps(v + i, m, _mm256_fmadd_ps(_mm256_maskload_ps(v + i, m), scale, mix));
        }
    }
}

}  // namespace i2a::controller::detail
