// What the training commands run against: an environment made from a scenario file or a kind name, with the
// sub-task judge the environment offers (the kitchen's), and the encoder the flags choose.
#pragma once

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/trainer/annotate.hpp"
#include "i2a/trainer/commands.hpp"

namespace i2a::cli {

struct TrainingEnvironment {
    std::string kind;
    std::unique_ptr<agent::Environment> environment;
    std::unique_ptr<trainer::SubtaskJudge> judge;  ///< null when the environment has none
    std::vector<std::string> agents;
    trainer::ScoreInputs score;  ///< the task score's inputs (empty when the environment offers none)
};

/// `spec` is a scenario file (its environment: section) or a kind name (kitchen: agents chef_0 and chef_1,
/// others: one agent a0). Throws i2a::ConfigError naming --env.
TrainingEnvironment training_environment(const std::string& spec);

/// --encoder, --encoder-url, --encoder-model, --encoder-dim, --encoder-key-env.
struct EncoderFlags {
    std::string kind = "hashing";
    std::string url;
    std::string model;
    int dim = 0;  ///< 0: the model's embed_dim
    std::string api_key_env;

    void add_to(CLI::App& cmd);
    /// The encoder the flags describe, of `embed_dim` floats. Throws i2a::ConfigError naming the flag.
    std::unique_ptr<controller::LanguageEncoder> make(int embed_dim) const;
};

/// The inputs of a trainer command: the environment, its judge, `encoder`.
trainer::CommandInputs command_inputs(TrainingEnvironment& env, controller::LanguageEncoder* encoder);

}  // namespace i2a::cli
