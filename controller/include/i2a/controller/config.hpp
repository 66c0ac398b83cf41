// i2a::controller — the `controller:` section of a YAML configuration.
//
//   controller:
//     preset: size12m            # tiny | size1m | size12m | size25m | size50m | size200m | size800m (default tiny)
//     sizes: {deter: 2048, hidden: 256, units: 256, classes: 16}   # optional overrides of the preset
//     observation: {dim: 64, image: {width: 64, height: 64, channels: 3, depth: 32}}   # depth: default the preset's
//     actions: {discrete: 18, continuous: 0}
//     weights: model.safetensors # relative to the YAML file; omitted: seeded random initialisation
//     init_seed: 7               # seed of the random initialisation when no weights file is given
//     precision: int8            # fp32 | bf16 | int8
//     simd: auto                 # auto | portable | avx2 | avx512 (auto: I2A_SIMD, else the fastest available)
//     temperature: 0.8
//     stop_threshold: 0.5
//     strict: false
//     greedy: false              # argmax actions
//     latent_mode: false         # most likely latent classes instead of posterior samples
//     noop_action: 0
//     value: false               # also compute the value head
//     seed: 1                    # sampling seed
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "i2a/controller/controller.hpp"
#include "i2a/controller/hparams.hpp"

namespace i2a::controller {

/// Everything needed to build a controller, as read from YAML. Plain data.
struct ControllerConfig {
    HyperParams hparams = hparams_preset("tiny");
    std::string preset = "tiny";
    std::string weights_path;  ///< empty: Weights::random(hparams, init_seed)
    std::uint64_t init_seed = 1;
    ModelOptions model{};
    ControllerOptions options{};
};

/// Reads the `controller:` section of the YAML file at `path` and, when `agent_id` is given, that agent's
/// `agents[i].controller:` mapping on top of it (the same keys; what it does not set comes from the section;
/// a preset keeps the observation and action sizes). Throws i2a::ConfigError naming the file, line and
/// dotted key (e.g. `controller.actions.discrete`) on any error.
ControllerConfig load_controller_config(const std::string& path, const std::string& agent_id = {});

/// Same for YAML text; `name` stands for the file in errors and relative weight paths resolve from the
/// current directory.
ControllerConfig parse_controller_config(const std::string& text, const std::string& name,
                                         const std::string& agent_id = {});

/// Loads (or randomly initialises) the weights the config names and packs them. Throws i2a::Error.
std::shared_ptr<const Model> load_model(const ControllerConfig& config);

}  // namespace i2a::controller
