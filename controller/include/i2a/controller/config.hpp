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
//     encoder:                   # what embeds the instruction text (default: the built-in hashing encoder)
//       kind: openai             # hashing | openai (POST <base_url>/embeddings)
//       base_url: http://127.0.0.1:8000/v1
//       model: all-MiniLM-L6-v2
//       dim: 384                 # default: the model's embed_dim (must equal it)
//       normalise: true          # L2-normalise what the server returns (identity normalisation "l2", else "none")
//       timeout: 5s
//       api_key_env: EMBEDDINGS_API_KEY   # optional: the NAME of the variable holding the key
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "i2a/controller/controller.hpp"
#include "i2a/controller/hparams.hpp"

namespace i2a::controller {

/// Which encoder turns instruction text into the embedding (the `encoder:` key). Plain data; the planner
/// gateway's make_language_encoder builds it (the openai kind needs its HTTP client).
struct EncoderSpec {
    std::string kind = "hashing";  ///< "hashing" or "openai"
    std::string base_url;          ///< openai: e.g. "http://127.0.0.1:8000/v1"; POST <base_url>/embeddings
    std::string model;             ///< openai: the model name sent and recorded in the identity
    int dim = 0;                   ///< 0: the model's embed_dim
    bool normalise = true;         ///< openai: L2-normalise the returned vector
    int timeout_ms = 5000;         ///< openai: per request
    std::string api_key_env;       ///< openai: the environment variable holding a bearer token (empty: none)
    std::string source_file;       ///< where it was read, for errors
    int line = 0;
};

/// Everything needed to build a controller, as read from YAML. Plain data.
struct ControllerConfig {
    HyperParams hparams = hparams_preset("tiny");
    std::string preset = "tiny";
    std::string weights_path;  ///< empty: Weights::random(hparams, init_seed)
    std::uint64_t init_seed = 1;
    ModelOptions model{};
    ControllerOptions options{};
    EncoderSpec encoder{};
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
