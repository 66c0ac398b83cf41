// i2a::trainer — the task score of three configurations on the same environment seeds (the paper's Table 1
// rows): the learned controller instructed by a slow language planner, the same controller without
// instructions, and a planner that picks primitive actions itself at its own rate. Torch-free: the exported
// weights run in the Eigen controller, batched over the environment's agents.
//
// Timing (one clock for every row): the planner of each agent is queried at steps 0, P, 2P, ... (P =
// `planner_period`) with the observation of that step; its answer takes P steps counting that one, so it is
// in force from step kP + P - 1 on (P = 1: an instant planner). The controller never waits: until the first
// answer it runs on the null embedding, an instruction stays in force until the next answer replaces it, and
// after its stop head fires it runs on the null embedding (the controller's own rule) until the next answer,
// which still takes the period.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/controller/hparams.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/msg/messages.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::trainer {

/// One agent's scripted policy for one episode: the action it takes on an observation (called once per
/// planner answer; it keeps its own state between calls).
using ScriptedActor = std::function<msg::Action(const msg::Observation&)>;

/// What the task score needs from the environment. An environment that leaves these empty gets no score.
struct ScoreInputs {
    /// A fresh environment whose episodes last `horizon` steps, started by reset(seed) from its normal start
    /// (the seed draws what the environment varies between starts).
    std::function<std::unique_ptr<agent::Environment>(std::uint64_t horizon)> environment;
    /// The language planner of agent `agent` for the episode of environment seed `seed`. Its chat messages are
    /// not delivered: the environment's planners must not need them.
    std::function<std::unique_ptr<planner::Planner>(std::size_t agent, std::uint64_t seed)> planner;
    /// The scripted actor of agent `agent` for the episode of seed `seed`: the best action a planner could pick.
    std::function<ScriptedActor(std::size_t agent, std::uint64_t seed)> actor;

    bool available() const noexcept { return environment && planner && actor; }
};

struct ScoreOptions {
    std::size_t episodes = 20;  ///< per row; episode k of every row runs on environment seed `seed + k`
    std::uint64_t horizon = 400;
    /// Env steps a planner answer takes: the paper's Overcooked figures, 37.5 env steps/s online with a mean
    /// planner latency of 1.04 s, give 39.
    std::uint64_t planner_period = 39;
    std::uint64_t seed = std::uint64_t{1} << 40;  ///< apart from training's seeds (EvalOptions::seed)
    bool greedy = true;                           ///< argmax actions (false: sample with `temperature`)
    float temperature = 0.8f;
    float stop_threshold = 0.5f;
    std::uint32_t image_channels = 0;
};

/// One configuration's figures, means over the episodes.
struct ScoreRow {
    std::string name;     ///< "planner_controller", "controller_only" or "planner_only"
    std::string meaning;  ///< one sentence: what acts and on what
    double score = 0.0;   ///< mean of the environment's "score" figure
    /// Mean of every figure the environment's summary() reports at the end of an episode, in its order.
    std::vector<agent::Figure> figures;
    std::vector<double> episode_scores;  ///< "score" of each episode, in seed order
    std::uint64_t answers = 0;           ///< planner answers (all agents, all episodes)
    std::uint64_t instructions = 0;      ///< answers that put a new instruction in force (planner_controller)
    std::uint64_t stops = 0;             ///< stop-head firings (planner_controller, controller_only)
    std::uint64_t actions_digest = 0;    ///< FNV-1a over every action taken: tells two runs' behaviour apart

    /// The mean of figure `name`; 0 when the environment does not report it.
    double figure(const std::string& key) const;
};

struct TaskScore {
    ScoreOptions options;
    std::vector<std::uint64_t> seeds;  ///< the environment seeds, the same for every row
    ScoreRow planner_controller;
    ScoreRow controller_only;
    ScoreRow planner_only;
};

/// Scores the weights at `weights_path` (instructions embedded by `encoder`, checked against the weights'
/// recorded encoder) in the three configurations. Throws i2a::ConfigError for options out of range (key
/// names the option: episodes, horizon, planner_period) or inputs that are not available, i2a::Error for a
/// broken environment, weights, encoder or planner.
TaskScore score_task(const ScoreInputs& inputs, const std::string& weights_path, const controller::HyperParams& hp,
                     controller::LanguageEncoder& encoder, const ScoreOptions& options);

}  // namespace i2a::trainer
