// Packed weight matrices and the choice of kernel for each precision.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "i2a/controller/controller.hpp"
#include "kernel_api.hpp"

namespace i2a::controller::detail {

/// 64-byte aligned storage for packed weights and activation buffers.
template <class T>
struct AlignedAllocator {
    using value_type = T;
    AlignedAllocator() noexcept = default;
    template <class U>
    AlignedAllocator(const AlignedAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) {
        const std::size_t bytes = (n * sizeof(T) + 63) / 64 * 64;
        void* p = std::aligned_alloc(64, bytes == 0 ? 64 : bytes);
        if (p == nullptr) throw std::bad_alloc();
        return static_cast<T*>(p);
    }
    void deallocate(T* p, std::size_t) noexcept { std::free(p); }
    template <class U>
    bool operator==(const AlignedAllocator<U>&) const noexcept {
        return true;
    }
    template <class U>
    bool operator!=(const AlignedAllocator<U>&) const noexcept {
        return false;
    }
};

template <class T>
using AlignedVector = std::vector<T, AlignedAllocator<T>>;

/// The instruction-set extensions of the processor that the kernel paths need or report (Linux's names).
struct CpuFeatures {
    bool sse4_2 = false, avx = false, avx2 = false, fma = false, f16c = false;
    bool avx512f = false, avx512bw = false, avx512dq = false, avx512vl = false, avx512_bf16 = false,
         avx512_vnni = false, avx_vnni = false;
    /// Every field with its name, in declaration order.
    std::vector<std::pair<const char*, bool>> named() const;
};
/// This processor's, detected once per process.
const CpuFeatures& cpu_features() noexcept;

/// Whether this build has the kernels of `path` for `precision` (portable and automatic: always).
bool compiled_in(SimdPath path, Precision precision) noexcept;
/// The extensions `path` needs for `precision` that `cpu` lacks, comma-separated ("" when none).
std::string missing_instructions(SimdPath path, Precision precision, const CpuFeatures& cpu);
/// Why `path` cannot run `precision` on `cpu` with this build ("" when it can).
std::string unavailable_reason(SimdPath path, Precision precision, const CpuFeatures& cpu);
/// parse_simd_path() with the key to name in the error.
SimdPath parse_simd_path(std::string_view text, const std::string& key);
/// resolve_simd_path() with the environment's I2A_SIMD value (null when unset) and the processor given.
SimdPath resolve_simd_path(SimdPath requested, Precision precision, const char* environment, const CpuFeatures& cpu);

/// Words of activation per input column group: ksteps for `cols` inputs at `precision`.
int ksteps_for(Precision precision, int cols) noexcept;

/// A weight matrix packed in 16-row panels (see kernel_api.hpp) with its bias and quantisation data.
class PackedMatrix {
  public:
    PackedMatrix() = default;
    /// Packs rows x cols weights `w` (row r at w + r * row_stride) and `bias` (rows floats, or null) for the kernels
    /// of `path` (automatic: resolve_simd_path()). Throws i2a::ConfigError when `path` cannot run here.
    PackedMatrix(const float* w, int rows, int cols, std::size_t row_stride, const float* bias, Precision precision,
                 SimdPath path);

    MatView view() const noexcept;
    int rows() const noexcept { return rows_; }
    int cols() const noexcept { return cols_; }
    int ksteps() const noexcept { return ksteps_; }
    Precision precision() const noexcept { return precision_; }
    SimdPath path() const noexcept { return path_; }
    /// Activation scales per batch item that prepare() writes (int8: one per block; otherwise 1, unused).
    int scale_stride() const noexcept { return precision_ == Precision::int8 ? int8_blocks(ksteps_) : 1; }
    /// Bytes a product reads: packed weights, bias and int8 scales.
    std::size_t bytes() const noexcept;
    std::uint64_t macs() const noexcept {
        return static_cast<std::uint64_t>(rows_) * static_cast<std::uint64_t>(cols_);
    }
    /// Marks the weights as staying in the last-level cache between steps (see MatView::cached).
    void set_cached(bool cached) noexcept { cached_ = cached; }

    /// Converts `batch` input rows into activation words (`xs` words per row) and scales (scale_stride() per row).
    void prepare(const float* in, std::size_t in_stride, int batch, std::uint32_t* x, std::size_t xs,
                 float* xscale) const noexcept {
        prepare_(in, in_stride, cols_, batch, x, xs, ksteps_, xscale);
    }
    /// y = W x + b (+ add, `as` floats per row, when not null; it may alias y) for `batch` prepared rows.
    void multiply(const std::uint32_t* x, std::size_t xs, const float* xscale, int batch, float* y, std::size_t ys,
                  const float* add = nullptr, std::size_t as = 0) const noexcept {
        matmul_(view(), x, xs, xscale, batch, y, ys, add, as);
    }

  private:
    Precision precision_ = Precision::fp32;
    SimdPath path_ = SimdPath::portable;
    int rows_ = 0;
    int cols_ = 0;
    int panels_ = 0;
    int ksteps_ = 0;
    bool cached_ = false;
    AlignedVector<std::uint8_t> data_;
    AlignedVector<float> bias_;
    AlignedVector<float> scale_;
    AlignedVector<std::int32_t> row_sum_;
    MatmulFn matmul_ = nullptr;
    PrepareFn prepare_ = nullptr;
};

/// Weight columns fed by one-hot inputs, stored column by column (see ColumnsView in kernel_api.hpp).
class OneHotColumns {
  public:
    OneHotColumns() = default;
    /// Stores rows x cols weights `w` (row r at w + r * row_stride) for the kernels of `path` (as PackedMatrix).
    OneHotColumns(const float* w, int rows, int cols, std::size_t row_stride, Precision precision, SimdPath path);

    int rows() const noexcept { return rows_; }
    int cols() const noexcept { return cols_; }
    bool empty() const noexcept { return cols_ == 0; }
    /// Bytes of one column (padding included); int8 also reads the rows' scales once per product.
    std::size_t bytes_per_column() const noexcept;
    std::size_t scale_bytes() const noexcept { return scale_.size() * sizeof(float); }

    /// y = base + the columns listed in idx (see GatherSig).
    void gather(const std::int32_t* idx, std::size_t is, int count, int batch, const float* base, std::size_t bs,
                float* y, std::size_t ys) const noexcept {
        gather_(ColumnsView{data_.data(), scale_.empty() ? nullptr : scale_.data(), rows_, padded_rows_}, idx, is,
                count, batch, base, bs, y, ys);
    }

  private:
    int rows_ = 0;
    int cols_ = 0;
    int padded_rows_ = 0;
    AlignedVector<std::uint8_t> data_;
    AlignedVector<float> scale_;
    GatherFn gather_ = nullptr;
};

/// Round-to-nearest-even fp32 -> bf16 bits (the same rounding as VCVTNE2PS2BF16).
std::uint16_t to_bf16(float f) noexcept;
float from_bf16(std::uint16_t v) noexcept;

}  // namespace i2a::controller::detail
