// The environment and encoder the training commands use (training_envs.hpp).
#include "training_envs.hpp"

#include <filesystem>

#include "environments.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/core/error.hpp"
#include "i2a/kitchen/score.hpp"
#include "i2a/kitchen/training.hpp"
#include "i2a/planner_gateway/embeddings_encoder.hpp"

namespace i2a::cli {

TrainingEnvironment training_environment(const std::string& spec) {
    const agent::EnvironmentRegistry registry = environments();
    TrainingEnvironment out;
    agent::EnvironmentSetup setup;
    const bool is_file = std::filesystem::is_regular_file(spec);
    if (is_file) {
        const agent::Scenario s = agent::load_scenario(spec, registry);
        out.kind = s.environment_kind;
        setup = s.environment;
    } else {
        std::string names;
        for (const std::string& n : registry.names()) names += (names.empty() ? "" : ", ") + n;
        bool known = false;
        for (const std::string& n : registry.names()) known = known || n == spec;
        if (!known) {
            throw ConfigError("", 0, "--env",
                              "'" + spec + "' is neither a scenario file nor an environment kind (" + names + ")");
        }
        out.kind = spec;
        setup.agents =
            spec == "kitchen" ? std::vector<std::string>{"chef_0", "chef_1"} : std::vector<std::string>{"a0"};
    }
    out.agents = setup.agents;
    if (out.kind == "kitchen") {
        // The kind name: the kitchen trainers train and evaluate on; a scenario: its own params.
        const std::string layout = setup.params.get_string("layout", "cramped_room");
        out.judge = kitchen::make_kitchen_judge(layout);
        out.score = kitchen::score_inputs(layout);
        if (!is_file) {
            kitchen::KitchenTraining k = kitchen::make_kitchen_training();
            out.environment = std::move(k.environment);
            return out;
        }
    }
    out.environment = registry.at(out.kind, spec, 0, "--env").make(setup);
    return out;
}

void EncoderFlags::add_to(CLI::App& cmd) {
    cmd.add_option("--encoder", kind, "Instruction encoder: hashing (built in) or openai (POST <url>/embeddings)")
        ->check(CLI::IsMember({"hashing", "openai"}))
        ->capture_default_str();
    cmd.add_option("--encoder-url", url, "openai encoder: the server's base URL, e.g. http://127.0.0.1:8000/v1");
    cmd.add_option("--encoder-model", model, "openai encoder: the embedding model's name");
    cmd.add_option("--encoder-dim", dim, "openai encoder: the embedding length (default: the model's embed_dim)")
        ->check(CLI::Range(1, 65536));
    cmd.add_option("--encoder-key-env", api_key_env, "openai encoder: environment variable holding the API key");
}

std::unique_ptr<controller::LanguageEncoder> EncoderFlags::make(int embed_dim) const {
    if (kind == "hashing" && (!url.empty() || !model.empty() || !api_key_env.empty())) {
        throw ConfigError("", 0, "--encoder",
                          "--encoder-url, --encoder-model and --encoder-key-env need --encoder openai");
    }
    if (kind == "openai" && (url.empty() || model.empty())) {
        throw ConfigError("", 0, "--encoder", "--encoder openai needs --encoder-url and --encoder-model");
    }
    controller::EncoderSpec spec;
    spec.kind = kind;
    spec.base_url = url;
    spec.model = model;
    spec.dim = dim;
    spec.api_key_env = api_key_env;
    spec.source_file = "command line";
    return planner::make_language_encoder(spec, static_cast<std::size_t>(embed_dim));
}

trainer::CommandInputs command_inputs(TrainingEnvironment& env, controller::LanguageEncoder* encoder) {
    trainer::CommandInputs in;
    in.environment = env.environment.get();
    in.judge = env.judge.get();
    in.encoder = encoder;
    in.action_names = env.environment->info().actions.names;
    in.score = env.score;
    return in;
}

}  // namespace i2a::cli
