// i2a::trainer — `i2a train`: alternate collection with optimisation (paper section 3.4).
//
// Each round: collect episodes with the current exported weights (in-process by default, or through any
// Collector), annotate the new tracks, run a number of updates, export the weights, checkpoint, and optionally
// evaluate. Library i2a::trainer (libtorch); this header needs no libtorch.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>

#include "i2a/trainer/collect.hpp"
#include "i2a/trainer/commands.hpp"
#include "i2a/trainer/trainer.hpp"

namespace i2a::trainer {

struct TrainCommandOptions {
    /// Holds controller.safetensors (the exported weights), checkpoint/, replay.i2ar, losses.csv, losses.png
    /// and progress.json.
    std::string out_dir = "i2a-train";
    std::string preset = "tiny";
    int embed_dim = 384;
    int cnn_depth = 16;
    std::uint64_t seed = 1;
    std::size_t rounds = 20;              ///< collect -> annotate -> train -> export rounds (in all, with resume)
    std::size_t prefill_episodes = 16;    ///< episodes collected before the first update
    std::size_t episodes_per_round = 4;
    std::size_t updates_per_round = 50;
    std::size_t capacity = 1024;          ///< replay FIFO, in episodes (paper: 1024)
    /// A store to start from (`i2a record`, then `i2a annotate`), loaded before the first round in place of the
    /// prefill collection; it must have the environment's dims. A resumed run keeps its own store instead.
    std::string initial_replay;
    std::string annotator = "env";        ///< "env" (needs a judge) or "template"
    AnnotateOptions annotate{0.5, 1, 20, Placement::events, 1, 0};
    TrainConfig config;
    CollectOptions collect;
    bool evaluate_at_end = true;          ///< needs a judge
    std::size_t evaluate_every = 0;       ///< also evaluate every N rounds (0: never mid-run)
    EvalOptions eval;
    bool resume = false;                  ///< continue from out_dir's checkpoint when there is one
    double max_minutes = 0.0;             ///< stop after the round that passes this wall time (0: no limit)
    std::size_t log_every = 25;           ///< updates per progress line
    bool curves_png = true;
};

struct TrainReport : CommandStatus {
    std::size_t rounds = 0;            ///< rounds completed in all (resumed runs count the earlier ones)
    std::uint64_t updates = 0;         ///< trainer step at the end
    std::size_t episodes = 0;          ///< episodes in the store at the end
    double seconds = 0.0;              ///< wall time of this call
    double collect_seconds = 0.0;
    double train_seconds = 0.0;
    double train_cpu_seconds = 0.0;    ///< process CPU time of the updates (the machine may be shared)
    double eval_seconds = 0.0;
    LossHistory history;               ///< every update of this output directory, resumed ones included
    std::optional<EvalResult> eval;    ///< the last evaluation
    std::string weights;               ///< path of the exported weights
};

/// Runs the training rounds. Needs `inputs.environment` (or `collector`); `inputs.judge` for the env annotator and
/// the evaluation. Every error is caught and returned; progress lines go to `log`.
TrainReport train(const TrainCommandOptions& options, const CommandInputs& inputs, std::ostream& log,
                  Collector* collector = nullptr);

}  // namespace i2a::trainer
