// Model sizes: presets from DreamerV3's and the paper's tables, and the checks every other part relies on.
#include "i2a/controller/hparams.hpp"

#include <tuple>

#include "i2a/controller/types.hpp"
#include "i2a/core/error.hpp"

namespace i2a::controller {

namespace {

void require(bool ok, const char* key, const std::string& message) {
    if (!ok) throw ConfigError("", 0, key, message);
}

HyperParams sized(int deter, int hidden, int classes) {
    HyperParams hp;
    hp.deter = deter;
    hp.hidden = hidden;
    hp.units = hidden;
    hp.classes = classes;
    return hp;
}

}  // namespace

int HyperParams::cnn_out_dim() const noexcept {
    if (!has_image()) return 0;
    // Four stride-2 blocks halve each side four times; the last block has 8 x depth channels.
    return (image_width / 16) * (image_height / 16) * 8 * cnn_depth;
}

int HyperParams::token_dim() const noexcept { return (obs_dim > 0 ? units : 0) + cnn_out_dim(); }

void HyperParams::validate() const {
    require(deter > 0 && deter <= 65536, "deter", "must be in [1, 65536]");
    require(blocks > 0 && deter % blocks == 0, "blocks", "must be positive and divide deter");
    require(hidden > 0 && hidden <= 65536, "hidden", "must be in [1, 65536]");
    require(units > 0 && units <= 65536, "units", "must be in [1, 65536]");
    require(stoch > 0 && stoch <= 1024, "stoch", "must be in [1, 1024]");
    require(classes > 1 && classes <= 1024, "classes", "must be in [2, 1024]");
    require(unimix >= 0.0f && unimix < 1.0f, "unimix", "must be in [0, 1)");
    require(enc_layers >= 1 && enc_layers <= 16, "enc_layers", "must be in [1, 16]");
    require(actor_layers >= 1 && actor_layers <= 16, "actor_layers", "must be in [1, 16]");
    require(value_layers >= 1 && value_layers <= 16, "value_layers", "must be in [1, 16]");
    require(stop_layers >= 1 && stop_layers <= 16, "stop_layers", "must be in [1, 16]");
    require(value_bins >= 2 && value_bins <= 4096, "value_bins", "must be in [2, 4096]");
    require(obs_dim >= 0 && obs_dim <= 1 << 20, "obs_dim", "must be in [0, 1048576]");
    require(image_width >= 0 && image_height >= 0 && image_channels >= 0 && cnn_depth >= 0, "image",
            "sizes must not be negative");
    if (has_image() || image_height > 0 || image_channels > 0 || cnn_depth > 0) {
        require(image_width > 0 && image_width % 16 == 0 && image_width <= 1024, "image.width",
                "must be a positive multiple of 16 up to 1024");
        require(image_height > 0 && image_height % 16 == 0 && image_height <= 1024, "image.height",
                "must be a positive multiple of 16 up to 1024");
        require(image_channels >= 1 && image_channels <= 4, "image.channels", "must be in [1, 4]");
        require(cnn_depth >= 1 && cnn_depth <= 256, "image.depth", "must be in [1, 256]");
    }
    require(obs_dim > 0 || has_image(), "obs_dim", "the model needs a vector observation, an image or both");
    require(discrete_actions >= 0 && discrete_actions <= 65536, "discrete_actions", "must be in [0, 65536]");
    require(continuous_actions >= 0 && continuous_actions <= static_cast<int>(Action::kMaxContinuous),
            "continuous_actions", "must be in [0, " + std::to_string(Action::kMaxContinuous) + "]");
    require(discrete_actions + continuous_actions > 0, "discrete_actions",
            "the model needs discrete actions, continuous actions or both");
    require(embed_dim > 0 && embed_dim <= static_cast<int>(Setpoint::kCapacity), "embed_dim",
            "must be in [1, " + std::to_string(Setpoint::kCapacity) + "]");
}

namespace {

struct Preset {
    const char* name;
    int deter, hidden, classes, depth;  // units = hidden in every row
};

// DreamerV3's size table (deter, hidden, classes, the encoders' depth and units), extended to 800M by the paper's
// model-scale table; tiny is this project's own, for tests and demos.
constexpr Preset kPresets[] = {{"tiny", 64, 32, 4, 4},
                               {"size1m", 512, 64, 4, 4},
                               {"size12m", 2048, 256, 16, 16},
                               {"size25m", 3072, 384, 24, 24},
                               {"size50m", 4096, 512, 32, 32},
                               {"size200m", 8192, 1024, 64, 64},
                               {"size800m", 24576, 3072, 192, 192}};

const Preset& preset(std::string_view name) {
    for (const Preset& p : kPresets) {
        if (name == p.name) return p;
    }
    std::string list;
    for (const auto& p : preset_names()) list += (list.empty() ? "" : ", ") + p;
    throw ConfigError("", 0, "preset", "unknown preset '" + std::string(name) + "' (known: " + list + ")");
}

}  // namespace

std::vector<std::string> preset_names() {
    std::vector<std::string> out;
    for (const Preset& p : kPresets) out.emplace_back(p.name);
    return out;
}

HyperParams hparams_preset(std::string_view name) {
    const Preset& p = preset(name);
    return sized(p.deter, p.hidden, p.classes);
}

int preset_cnn_depth(std::string_view name) { return preset(name).depth; }

bool operator==(const HyperParams& a, const HyperParams& b) noexcept {
    auto tie = [](const HyperParams& h) {
        return std::tie(h.deter, h.hidden, h.units, h.stoch, h.classes, h.blocks, h.unimix, h.enc_layers,
                        h.actor_layers, h.value_layers, h.stop_layers, h.value_bins, h.obs_dim, h.image_width,
                        h.image_height, h.image_channels, h.cnn_depth, h.discrete_actions, h.continuous_actions,
                        h.embed_dim);
    };
    return tie(a) == tie(b);
}

}  // namespace i2a::controller
