// Weight packing, the portable kernels and the run-time choice between them and the AVX2 and AVX-512 ones.
#include "kernels.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace i2a::controller::detail {

std::uint16_t to_bf16(float f) noexcept {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    if ((bits & 0x7fffffffu) > 0x7f800000u) return static_cast<std::uint16_t>((bits >> 16) | 0x40);
    bits += 0x7fffu + ((bits >> 16) & 1u);
    return static_cast<std::uint16_t>(bits >> 16);
}

float from_bf16(std::uint16_t v) noexcept {
    const std::uint32_t bits = static_cast<std::uint32_t>(v) << 16;
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
}

int ksteps_for(Precision precision, int cols) noexcept {
    switch (precision) {
        case Precision::fp32:
            return cols;
        case Precision::bf16:
            return (cols + 1) / 2;
        case Precision::int8:
            return (cols + 3) / 4;
    }
    return cols;
}

namespace {

// The same blocked structure as the AVX-512 kernel: per block, a partial sum per row, folded into an fp32 total.
template <class Acc, class Dot, class Fold, class Finish>
void portable_matmul(const MatView& w, const std::uint32_t* x, std::size_t xs, int block, int batch, float* y,
                     std::size_t ys, const float* add, std::size_t as, Dot dot, Fold fold, Finish finish) {
    const int nblocks = (w.ksteps + block - 1) / block;
    for (int p = 0; p < w.panels; ++p) {
        const std::uint8_t* panel = w.data + static_cast<std::size_t>(p) * w.ksteps * 64;
        const int row0 = p * 16;
        const int n = std::min(16, w.rows - row0);
        for (int b = 0; b < batch; ++b) {
            float total[16] = {};
            for (int j = 0; j < nblocks; ++j) {
                Acc part[16] = {};
                for (int k = j * block; k < std::min(w.ksteps, (j + 1) * block); ++k)
                    dot(part, panel + k * 64, x[b * xs + k]);
                for (int i = 0; i < 16; ++i) total[i] = fold(total[i], part[i], p, j, nblocks, b, i);
            }
            for (int i = 0; i < n; ++i) {
                const float v = finish(total[i], row0 + i) + w.bias[row0 + i];
                y[b * ys + row0 + i] = add != nullptr ? v + add[b * as + row0 + i] : v;
            }
        }
    }
}

float add_fold(float total, float part, int, int, int, int, int) { return total + part; }
float identity_finish(float total, int) { return total; }

}  // namespace

void matmul_f32_portable(const MatView& w, const std::uint32_t* x, std::size_t xs, const float*, int batch, float* y,
                         std::size_t ys, const float* add, std::size_t as) {
    portable_matmul<float>(
        w, x, xs, kAccumulateBlock, batch, y, ys, add, as,
        [](float* acc, const std::uint8_t* wk, std::uint32_t word) {
            float xv;
            std::memcpy(&xv, &word, 4);
            float wv[16];
            std::memcpy(wv, wk, 64);
            for (int i = 0; i < 16; ++i) acc[i] += wv[i] * xv;
        },
        add_fold, identity_finish);
}

void matmul_bf16_portable(const MatView& w, const std::uint32_t* x, std::size_t xs, const float*, int batch, float* y,
                          std::size_t ys, const float* add, std::size_t as) {
    portable_matmul<float>(
        w, x, xs, kAccumulateBlock, batch, y, ys, add, as,
        [](float* acc, const std::uint8_t* wk, std::uint32_t word) {
            const float x0 = from_bf16(static_cast<std::uint16_t>(word & 0xffff));
            const float x1 = from_bf16(static_cast<std::uint16_t>(word >> 16));
            std::uint16_t wv[32];
            std::memcpy(wv, wk, 64);
            for (int i = 0; i < 16; ++i) acc[i] += from_bf16(wv[2 * i]) * x0 + from_bf16(wv[2 * i + 1]) * x1;
        },
        add_fold, identity_finish);
}

void matmul_int8_portable(const MatView& w, const std::uint32_t* x, std::size_t xs, const float* xscale, int batch,
                          float* y, std::size_t ys, const float* add, std::size_t as) {
    portable_matmul<std::int32_t>(
        w, x, xs, kInt8Block, batch, y, ys, add, as,
        [](std::int32_t* acc, const std::uint8_t* wk, std::uint32_t word) {
            std::int32_t xq[4];
            for (int j = 0; j < 4; ++j) xq[j] = static_cast<std::int32_t>((word >> (8 * j)) & 0xff);
            for (int i = 0; i < 16; ++i) {
                for (int j = 0; j < 4; ++j) acc[i] += xq[j] * static_cast<std::int8_t>(wk[4 * i + j]);
            }
        },
        [&w, xscale](float total, std::int32_t part, int panel, int block, int nblocks, int b, int i) {
            const std::int32_t rs = w.row_sum[(static_cast<std::size_t>(panel) * nblocks + block) * 16 + i];
            return total + static_cast<float>(part - rs) * xscale[b * nblocks + block];
        },
        [&w](float total, int row) { return total * w.scale[row]; });
}

void prepare_f32_portable(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x, std::size_t xs,
                          int, float*) {
    for (int b = 0; b < batch; ++b) std::memcpy(x + b * xs, in + b * in_stride, static_cast<std::size_t>(cols) * 4);
}

void prepare_bf16_portable(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x,
                           std::size_t xs, int ksteps, float*) {
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        for (int k = 0; k < ksteps; ++k) {
            const std::uint32_t lo = to_bf16(src[2 * k]);
            const std::uint32_t hi = 2 * k + 1 < cols ? to_bf16(src[2 * k + 1]) : 0u;
            x[b * xs + k] = lo | (hi << 16);
        }
    }
}

void prepare_int8_portable(const float* in, std::size_t in_stride, int cols, int batch, std::uint32_t* x,
                           std::size_t xs, int ksteps, float* xscale) {
    const int nblocks = int8_blocks(ksteps);
    for (int b = 0; b < batch; ++b) {
        const float* src = in + b * in_stride;
        auto* dst = reinterpret_cast<std::uint8_t*>(x + b * xs);
        for (int j = 0; j < nblocks; ++j) {
            const auto [c0, c1, e1] = int8_span(j, cols, ksteps);
            float amax = 0.0f;
            for (int c = c0; c < c1; ++c) amax = std::max(amax, std::fabs(src[c]));
            const float scale = int8_scale(amax);
            const float inv = 1.0f / scale;
            xscale[b * nblocks + j] = scale;
            for (int c = c0; c < e1; ++c) {
                const float q = c < cols ? std::nearbyint(src[c] * inv) : 0.0f;
                dst[c] = static_cast<std::uint8_t>(static_cast<int>(std::clamp(q, -128.0f, 127.0f)) + 128);
            }
        }
    }
}

namespace {

struct KernelSet {
    MatmulFn matmul;
    PrepareFn prepare;
    GatherFn gather;
};

// The kernels of a precision on a path the processor runs (resolve_simd_path() made sure of that).
KernelSet kernels_for(Precision precision, SimdPath path) {
    switch (path) {
        case SimdPath::avx512:
            switch (precision) {
#if defined(I2A_HAVE_AVX512_F32)
                case Precision::fp32:
                    return {matmul_f32_avx512, prepare_f32_portable, gather_f32_avx512};
#endif
#if defined(I2A_HAVE_AVX512_BF16)
                case Precision::bf16:
                    return {matmul_bf16_avx512, prepare_bf16_avx512, gather_bf16_avx512};
#endif
#if defined(I2A_HAVE_AVX512_INT8)
                case Precision::int8:
                    return {matmul_int8_avx512, prepare_int8_avx512, gather_int8_avx512};
#endif
                default:
                    break;
            }
            break;
        case SimdPath::avx2:
#if defined(I2A_HAVE_AVX2)
            switch (precision) {
                case Precision::fp32:
                    return {matmul_f32_avx2, prepare_f32_portable, gather_f32_avx2};
                case Precision::bf16:
                    return {matmul_bf16_avx2, prepare_bf16_avx2, gather_bf16_avx2};
                case Precision::int8:
                    return {matmul_int8_avx2, prepare_int8_avx2, gather_int8_avx2};
            }
#endif
            break;
        case SimdPath::portable:
        case SimdPath::automatic:
            break;
    }
    switch (precision) {
        case Precision::bf16:
            return {matmul_bf16_portable, prepare_bf16_portable, gather_bf16_portable};
        case Precision::int8:
            return {matmul_int8_portable, prepare_int8_portable, gather_int8_portable};
        case Precision::fp32:
            break;
    }
    return {matmul_f32_portable, prepare_f32_portable, gather_f32_portable};
}

// Column sums in the same order as the AVX-512 gathers (latent by latent, fp32 or exact int32 per row).
template <class Weight, class Finish>
void portable_gather(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                     const float* base, std::size_t bs, float* y, std::size_t ys, Weight weight, Finish finish) {
    for (int b = 0; b < batch; ++b) {
        for (int r = 0; r < c.rows; ++r) {
            decltype(weight(0, 0)) acc = 0;
            for (int s = 0; s < count; ++s) {
                const std::int32_t j = idx[b * is + s];
                if (j >= 0) acc += weight(static_cast<std::size_t>(j) * c.padded_rows + r, r);
            }
            y[b * ys + r] = base[b * bs + r] + finish(acc, r);
        }
    }
}

}  // namespace

void gather_f32_portable(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                         const float* base, std::size_t bs, float* y, std::size_t ys) {
    const auto* w = reinterpret_cast<const float*>(c.data);
    portable_gather(
        c, idx, is, count, batch, base, bs, y, ys, [w](std::size_t i, int) { return w[i]; },
        [](float acc, int) { return acc; });
}

void gather_bf16_portable(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                          const float* base, std::size_t bs, float* y, std::size_t ys) {
    const auto* w = reinterpret_cast<const std::uint16_t*>(c.data);
    portable_gather(
        c, idx, is, count, batch, base, bs, y, ys, [w](std::size_t i, int) { return from_bf16(w[i]); },
        [](float acc, int) { return acc; });
}

void gather_int8_portable(const ColumnsView& c, const std::int32_t* idx, std::size_t is, int count, int batch,
                          const float* base, std::size_t bs, float* y, std::size_t ys) {
    const auto* w = reinterpret_cast<const std::int8_t*>(c.data);
    portable_gather(
        c, idx, is, count, batch, base, bs, y, ys, [w](std::size_t i, int) { return static_cast<std::int32_t>(w[i]); },
        [&c](std::int32_t acc, int r) { return static_cast<float>(acc) * c.scale[r]; });
}

OneHotColumns::OneHotColumns(const float* w, int rows, int cols, std::size_t row_stride, Precision precision,
                             SimdPath path)
    : rows_(rows), cols_(cols), padded_rows_((rows + 15) / 16 * 16) {
    const std::size_t elt = precision == Precision::fp32 ? 4 : precision == Precision::bf16 ? 2 : 1;
    data_.assign(static_cast<std::size_t>(cols) * padded_rows_ * elt, 0);
    auto weight = [&](int r, int c) { return w[r * row_stride + c]; };
    const std::size_t pr = static_cast<std::size_t>(padded_rows_);
    switch (precision) {
        case Precision::fp32:
            for (int c = 0; c < cols; ++c)
                for (int r = 0; r < rows; ++r) reinterpret_cast<float*>(data_.data())[c * pr + r] = weight(r, c);
            break;
        case Precision::bf16:
            for (int c = 0; c < cols; ++c)
                for (int r = 0; r < rows; ++r)
                    reinterpret_cast<std::uint16_t*>(data_.data())[c * pr + r] = to_bf16(weight(r, c));
            break;
        case Precision::int8:
            // Per row over these columns only, as for a packed matrix (symmetric, max|w| / 127).
            scale_.assign(pr, 0.0f);
            for (int r = 0; r < rows; ++r) {
                float amax = 0.0f;
                for (int c = 0; c < cols; ++c) amax = std::max(amax, std::fabs(weight(r, c)));
                scale_[r] = int8_scale(amax);
                for (int c = 0; c < cols; ++c) {
                    reinterpret_cast<std::int8_t*>(data_.data())[c * pr + r] =
                        static_cast<std::int8_t>(std::clamp(std::nearbyint(weight(r, c) / scale_[r]), -127.0f, 127.0f));
                }
            }
            break;
    }
    gather_ = kernels_for(precision, i2a::controller::resolve_simd_path(path, precision)).gather;
}

std::size_t OneHotColumns::bytes_per_column() const noexcept {
    return cols_ == 0 ? 0 : data_.size() / static_cast<std::size_t>(cols_);
}

PackedMatrix::PackedMatrix(const float* w, int rows, int cols, std::size_t row_stride, const float* bias,
                           Precision precision, SimdPath path)
    : precision_(precision),
      path_(i2a::controller::resolve_simd_path(path, precision)),
      rows_(rows),
      cols_(cols),
      panels_((rows + 15) / 16),
      ksteps_(ksteps_for(precision, cols)) {
    const std::size_t pstride = static_cast<std::size_t>(ksteps_) * 64;
    data_.assign(static_cast<std::size_t>(panels_) * pstride, 0);
    bias_.assign(static_cast<std::size_t>(panels_) * 16, 0.0f);
    if (bias) std::copy(bias, bias + rows, bias_.begin());
    auto weight = [&](int r, int c) { return w[r * row_stride + c]; };
    switch (precision) {
        case Precision::fp32:
            for (int r = 0; r < rows; ++r) {
                float* panel = reinterpret_cast<float*>(data_.data() + (r / 16) * pstride);
                for (int c = 0; c < cols; ++c) panel[c * 16 + r % 16] = weight(r, c);
            }
            break;
        case Precision::bf16:
            for (int r = 0; r < rows; ++r) {
                auto* panel = reinterpret_cast<std::uint16_t*>(data_.data() + (r / 16) * pstride);
                for (int c = 0; c < cols; ++c) panel[(c / 2) * 32 + (r % 16) * 2 + c % 2] = to_bf16(weight(r, c));
            }
            break;
        case Precision::int8: {
            const int nblocks = int8_blocks(ksteps_);
            scale_.assign(static_cast<std::size_t>(panels_) * 16, 0.0f);
            row_sum_.assign(static_cast<std::size_t>(panels_) * nblocks * 16, 0);
            for (int r = 0; r < rows; ++r) {
                float amax = 0.0f;
                for (int c = 0; c < cols; ++c) amax = std::max(amax, std::fabs(weight(r, c)));
                const float scale = int8_scale(amax);
                scale_[r] = scale;
                auto* panel = reinterpret_cast<std::int8_t*>(data_.data() + (r / 16) * pstride);
                for (int c = 0; c < cols; ++c) {
                    const auto q =
                        static_cast<std::int8_t>(std::clamp(std::nearbyint(weight(r, c) / scale), -127.0f, 127.0f));
                    panel[(c / 4) * 64 + (r % 16) * 4 + c % 4] = q;
                    // VPDPBUSD sees activations as q + 128: each block's sum removes 128 * sum(weights) exactly.
                    row_sum_[((r / 16) * static_cast<std::size_t>(nblocks) + c / (4 * kInt8Block)) * 16 + r % 16] +=
                        128 * q;
                }
            }
            break;
        }
    }
    const KernelSet k = kernels_for(precision, path_);
    matmul_ = k.matmul;
    prepare_ = k.prepare;
}

MatView PackedMatrix::view() const noexcept {
    return MatView{data_.data(),
                   bias_.data(),
                   scale_.empty() ? nullptr : scale_.data(),
                   row_sum_.empty() ? nullptr : row_sum_.data(),
                   rows_,
                   panels_,
                   ksteps_,
                   cached_};
}

std::size_t PackedMatrix::bytes() const noexcept {
    return data_.size() + (bias_.size() + scale_.size()) * sizeof(float) + row_sum_.size() * sizeof(std::int32_t);
}

}  // namespace i2a::controller::detail
