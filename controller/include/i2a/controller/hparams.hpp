// i2a::controller — model dimensions, kept apart from the weights.
//
// The sizes follow DreamerV3's model table and the paper's model-scale table (size200m, size800m); the environment
// fixes the observation and action sizes.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace i2a::controller {

/// Dimensions of the instruction-conditioned RSSM. Plain data; see controller/README.md for the equations
/// and for the tensor each field shapes.
struct HyperParams {
    // World-model sizes (DreamerV3's deter/hidden/classes; `units` is the width of every MLP).
    int deter = 512;       ///< h_t size; must be a multiple of `blocks`.
    int hidden = 64;       ///< width of the core's input layers, the posterior layer and the language projection.
    int units = 64;        ///< width of the encoder and head MLPs.
    int stoch = 32;        ///< number of discrete latents in z_t.
    int classes = 4;       ///< classes per discrete latent.
    int blocks = 8;        ///< GRU blocks of the block-diagonal core.
    float unimix = 0.01f;  ///< share of the uniform distribution mixed into each latent's softmax.

    // Layer counts.
    int enc_layers = 3;
    int actor_layers = 3;
    int value_layers = 3;
    int stop_layers = 1;
    int value_bins = 255;  ///< two-hot value bins on symlog scale, from -20 to 20.

    // Environment interface.
    int obs_dim = 0;      ///< length of the vector observation (0: image only).
    int image_width = 0;  ///< 0: no image input (no CNN).
    int image_height = 0;
    int image_channels = 0;
    int cnn_depth = 0;           ///< channels of the first conv block; blocks use depth x {1, 2, 4, 8}.
    int discrete_actions = 0;    ///< size of the discrete action space (0: none).
    int continuous_actions = 0;  ///< size of the continuous action vector (0: none).

    int embed_dim = 384;  ///< language embedding size d_l.

    /// True when an image encoder is configured.
    bool has_image() const noexcept { return image_width > 0; }
    /// Length of the encoder's output (MLP tokens plus flattened CNN features).
    int token_dim() const noexcept;
    /// Flattened size of the CNN output (0 without an image).
    int cnn_out_dim() const noexcept;
    /// z_t size: stoch x classes.
    int latent_dim() const noexcept { return stoch * classes; }
    /// s_t plus the projected embedding: deter + stoch*classes + hidden; the input width of every head.
    int feature_dim() const noexcept { return deter + latent_dim() + hidden; }
    /// Width of the previous-action input of the core: one-hot discrete plus continuous.
    int action_input_dim() const noexcept { return discrete_actions + continuous_actions; }
    /// Actor output width: discrete logits, then continuous means, then continuous pre-scales.
    int actor_out_dim() const noexcept { return discrete_actions + 2 * continuous_actions; }

    /// Throws i2a::ConfigError (key = the field name) when a size is out of range or inconsistent.
    void validate() const;
};

/// Names of the built-in presets: tiny, size1m, size12m, size25m, size50m, size200m, size800m.
std::vector<std::string> preset_names();

/// The model sizes of a preset (environment fields left at 0). Throws i2a::ConfigError listing the
/// presets when `name` is unknown.
HyperParams hparams_preset(std::string_view name);

/// The image encoder depth of a preset (channels of its first conv block; DreamerV3's and the paper's tables, e.g. 32
/// for size50m, 64 for size200m, 192 for size800m): the `cnn_depth` an image observation gets when its
/// configuration sets none. Throws i2a::ConfigError listing the presets when `name` is unknown.
int preset_cnn_depth(std::string_view name);

/// True when every field of `a` equals that of `b`.
bool operator==(const HyperParams& a, const HyperParams& b) noexcept;
inline bool operator!=(const HyperParams& a, const HyperParams& b) noexcept { return !(a == b); }

}  // namespace i2a::controller
