// i2a::controller — the controller's parameters as named fp32 tensors, and their safetensors files.
//
// Tensor names and shapes are the contract with the trainer; controller/README.md lists them with the
// equations each one enters. Linear weights are [out, in] (PyTorch's convention), biases [out].
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "i2a/controller/hparams.hpp"

namespace i2a::controller {

/// A dense fp32 tensor in row-major order.
struct Tensor {
    std::vector<std::int64_t> shape;
    std::vector<float> data;

    /// Product of the shape (1 for a scalar).
    std::size_t numel() const noexcept;
};

/// Name and shape of one tensor the model needs.
struct TensorSpec {
    std::string name;
    std::vector<std::int64_t> shape;
};

/// Every tensor a model of these sizes reads, in a stable order. Throws ConfigError when `hp` is invalid.
std::vector<TensorSpec> tensor_specs(const HyperParams& hp);

/// Storage dtypes of a safetensors file this reader accepts.
enum class FileDtype { f32, bf16 };

/// The parameters of one model. Not thread-safe for writing; concurrent reads are fine.
class Weights {
  public:
    Weights() = default;

    /// Seeded initialisation: weights ~ truncated N(0, 1/fan_in), biases 0, norm scales 1, null embedding
    /// ~ N(0, 1/embed_dim). The same (hp, seed) gives bit-identical tensors on every platform.
    static Weights random(const HyperParams& hp, std::uint64_t seed);

    /// Reads a safetensors file and checks it against `hp`: every expected tensor present with its shape,
    /// dtype F32 or BF16, no unknown tensor, every value finite, and the i2a size metadata (when present)
    /// equal to `hp`. Throws i2a::Error naming the file and the tensor (or header field) at fault.
    static Weights load(const std::string& path, const HyperParams& hp);

    /// Writes all tensors as F32 with the sizes in `__metadata__`. Throws i2a::Error when the file cannot be
    /// written. Saving twice gives the same bytes.
    void save(const std::string& path, FileDtype dtype = FileDtype::f32) const;

    /// Throws i2a::Error naming the tensor when one is missing, mis-shaped or holds NaN/infinity, or when an
    /// unknown tensor is present.
    void validate(const HyperParams& hp, const std::string& origin = "weights") const;

    /// The tensor called `name`; throws i2a::Error naming it when absent.
    const Tensor& at(const std::string& name) const;
    Tensor& at(const std::string& name);

    std::map<std::string, Tensor>& tensors() noexcept { return tensors_; }
    const std::map<std::string, Tensor>& tensors() const noexcept { return tensors_; }
    /// Free-form string metadata stored in the file's `__metadata__` (the sizes are added on save).
    std::map<std::string, std::string>& metadata() noexcept { return metadata_; }
    const std::map<std::string, std::string>& metadata() const noexcept { return metadata_; }
    /// Sizes these weights were made or loaded for.
    const HyperParams& hparams() const noexcept { return hp_; }

  private:
    std::map<std::string, Tensor> tensors_;
    std::map<std::string, std::string> metadata_;
    HyperParams hp_{};
};

/// The sizes as `__metadata__` strings ("i2a.deter" -> "512", ...).
std::map<std::string, std::string> hparams_metadata(const HyperParams& hp);

}  // namespace i2a::controller
