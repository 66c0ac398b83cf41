// i2a::trainer — collecting rollouts of the current controller into the replay store.
//
// Collection sits behind a small interface so that the in-process collector (the Eigen controller stepping an
// Environment in this thread) can be swapped for the DDS runtime's recorder. Torch-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/controller/controller.hpp"
#include "i2a/controller/hparams.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/trainer/replay.hpp"

namespace i2a::trainer {

struct CollectStats {
    std::size_t episodes = 0;
    std::size_t steps = 0;          ///< agent-steps recorded
    double mean_return = 0.0;       ///< mean over tracks of the summed reward
    double seconds = 0.0;           ///< wall time
    std::size_t instructions = 0;   ///< instructions given during instructed collection
};

/// Runs the controller exported at a weights path and returns its episodes. Implementations say their
/// thread-safety; collect() throws i2a::Error for a broken environment or weights file.
class Collector {
  public:
    virtual ~Collector() = default;
    /// Collects `episodes` episodes with the weights at `weights_path` (sizes `hp`), environment seeds
    /// `seed`, `seed + 1`, ... Appends them to `out` and returns what it did.
    virtual CollectStats collect(const std::string& weights_path, const controller::HyperParams& hp,
                                 std::size_t episodes, std::uint64_t seed, std::vector<Episode>& out) = 0;
};

struct CollectOptions {
    /// Exploration as DreamerV3 does it: actions sampled from the actor (temperature 1 keeps the trained
    /// distribution; the controller's deployment default is 0.8).
    float temperature = 1.0f;
    std::size_t max_steps = 1000;  ///< an episode is cut here when the environment does not end it sooner
    std::uint32_t image_channels = 0;  ///< channels of raw images (the EnvironmentInfo does not carry them)
    /// Goal-conditioned collection (not the paper's, which collects on the null embedding): the share of agent
    /// episodes that run with an instruction drawn uniformly from `instructions`, a new one after the stop head
    /// fires or `instruction_steps` steps. The recorded steps carry no trace of it: labels still come from
    /// annotation after the fact. 0 (the default) collects on the null embedding only.
    double instructed_share = 0.0;
    std::vector<std::string> instructions;
    std::size_t instruction_steps = 20;
    /// Embeds `instructions` (must outlive the collector; needed when instructed_share > 0).
    controller::LanguageEncoder* encoder = nullptr;
};

/// The Eigen controller against an Environment, in the calling thread, one controller for every agent of the
/// environment (batched). Not thread-safe. The environment must outlive it.
class InProcessCollector final : public Collector {
  public:
    InProcessCollector(agent::Environment& env, const CollectOptions& options = {});
    CollectStats collect(const std::string& weights_path, const controller::HyperParams& hp, std::size_t episodes,
                         std::uint64_t seed, std::vector<Episode>& out) override;

  private:
    agent::Environment& env_;
    CollectOptions options_;
    std::vector<float> embeddings_;  // of options_.instructions, one row each
};

/// The store dimensions of an environment's observations and actions (embed_dim from the model).
ReplayDims replay_dims(const agent::EnvironmentInfo& info, std::uint32_t image_channels, std::uint32_t embed_dim);

/// The model sizes of preset `preset` for an environment (obs_dim, image, actions filled in). Throws
/// i2a::ConfigError for an unknown preset.
controller::HyperParams model_for(const std::string& preset, const agent::EnvironmentInfo& info,
                                  std::uint32_t image_channels = 0, int cnn_depth = 16, int embed_dim = 384);

/// Views `obs` as the controller's Observation (features and a raw image; `channels` for the image). The view
/// borrows `obs`'s buffers.
controller::Observation view_of(const msg::Observation& obs, int channels);

/// The environment's action for a controller action.
void to_message(const controller::Action& action, bool has_discrete, msg::Action& out);

}  // namespace i2a::trainer
