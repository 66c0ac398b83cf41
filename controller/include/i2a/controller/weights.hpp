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
#include "i2a/controller/language_encoder.hpp"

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

/// How Weights::load treats what inference does not need.
struct LoadOptions {
    /// Keep the trainer-only tensors (`rssm.prior.*`, `dec.*`, `rew.*`, `con.*`, `instr.*`) instead of dropping
    /// them: a trainer resuming from its own export needs them, inference does not.
    bool keep_trainer_tensors = false;
};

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
    /// The forward-pass settings in `__metadata__` (see model_metadata) must equal the ones this library implements,
    /// and the encoder identity (`i2a.encoder.*`, see encoder_identity) must be complete and well-formed.
    static Weights load(const std::string& path, const HyperParams& hp, const LoadOptions& options = {});

    /// Writes all tensors as F32 with the sizes and the forward-pass settings (model_metadata) in `__metadata__`. Throws i2a::Error when the file cannot be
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

/// `base` with the model's own sizes (deter, hidden, units, stoch, classes, blocks, the layer counts, value_bins,
/// cnn_depth) taken from the `__metadata__` of the weights file at `path`, so that a file can be run without
/// naming the preset it was trained with. The sizes the environment and the encoder fix (observation, image,
/// actions, embed_dim) stay base's, and Weights::load then checks them against the file. A size the file does not
/// record stays base's. Throws i2a::Error naming the file (and the key) for an unreadable file or a value that is
/// not a positive integer.
HyperParams model_sizes_in(const std::string& path, HyperParams base);

/// Every setting the forward pass depends on beyond the sizes, as `__metadata__` strings: the latents' unimix
/// (`i2a.unimix`), the value bins' range (`i2a.value_low`, `i2a.value_high`), the RMSNorm epsilon
/// (`i2a.norm_eps`), the GRU update-gate bias (`i2a.gru_update_bias`), the observation transform (`i2a.obs_transform`
/// = "symlog"), the image scaling (`i2a.image_transform` = "x/255-0.5") and the continuous-action scale bounds
/// (`i2a.action_std_min`, `i2a.action_std_max`). Weights::save writes them; Weights::load refuses a file whose
/// value differs (numbers compared as numbers).
std::map<std::string, std::string> model_metadata(const HyperParams& hp);

/// The encoder the weights were trained with, from `__metadata__` keys `i2a.encoder.kind`, `i2a.encoder.model`,
/// `i2a.encoder.dim` and `i2a.encoder.normalisation`. Weights without these keys (files written before the
/// encoder was recorded) are taken to use the built-in hashing encoder of `embed_dim` floats. Throws i2a::Error
/// naming the key when they are present but incomplete or malformed.
EncoderIdentity encoder_identity(const Weights& weights);

/// Records `id` in the weights' metadata (the keys above).
void set_encoder_identity(Weights& weights, const EncoderIdentity& id);

/// Refuses to pair the weights with an encoder other than the one they were trained with: throws i2a::Error
/// naming `origin`, both identities and the first field that differs. Call it once when a controller and its
/// encoder are set up (the runtime does, before the first instruction is encoded).
void check_encoder(const Weights& weights, const LanguageEncoder& encoder, const std::string& origin = "weights");

}  // namespace i2a::controller
