// i2a::trainer — instruction-following accuracy, judged by the environment (DESIGN.md "Measures"): the share
// of held-out instructions whose condition the environment sees hold, with the controller's stop head firing
// within a tolerance of that step. Torch-free: it runs the exported weights in the Eigen controller.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/controller/hparams.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/trainer/annotate.hpp"

namespace i2a::trainer {

struct EvalOptions {
    std::size_t instructions = 200;  ///< trials, each a fresh episode and one instruction for agent 0
    /// Environment seeds seed, seed + 1, ..., one per episode started (an episode whose first step the judge finds
    /// the instruction not applicable to is skipped and counted). Apart from training's seeds, seed x 1000003 + k.
    std::uint64_t seed = std::uint64_t{1} << 40;
    bool held_out = true;            ///< use the vocabulary's held-out phrasings (false: its training phrasings)
    std::size_t max_steps = 40;      ///< steps an instruction may take
    std::size_t tolerance = 2;       ///< |stop step - completion step| allowed
    bool greedy = true;              ///< argmax actions (false: sample with `temperature`)
    float temperature = 0.8f;
    float stop_threshold = 0.5f;
    std::uint32_t image_channels = 0;
    /// Ignore the controller and act uniformly at random (stop head still read): the chance reference.
    bool random_policy = false;
};

struct EvalResult {
    std::size_t trials = 0;
    std::size_t successes = 0;   ///< condition held and the stop fired within the tolerance
    std::size_t completed = 0;   ///< the condition held at some step (stop or not)
    std::size_t stopped = 0;     ///< the stop head fired
    double mean_steps_to_stop = 0.0;
    std::size_t skipped_starts = 0;  ///< episodes drawn and not used: the instruction was not applicable there
    double accuracy() const noexcept { return trials ? static_cast<double>(successes) / trials : 0.0; }
    /// Per sub-task: (name, trials, successes).
    struct PerSubtask {
        std::string name;
        std::size_t trials = 0;
        std::size_t successes = 0;
    };
    std::vector<PerSubtask> per_subtask;
};

/// Runs `options.instructions` trials of the weights at `weights_path` in `env`, instructions drawn in turn from
/// `judge`'s vocabulary, embedded by `encoder` (checked against the weights' recorded encoder). Throws
/// i2a::Error for a broken environment, weights or encoder.
EvalResult evaluate_instructions(agent::Environment& env, const SubtaskJudge& judge, const std::string& weights_path,
                                 const controller::HyperParams& hp, controller::LanguageEncoder& encoder,
                                 const EvalOptions& options);

}  // namespace i2a::trainer
