// In-process collection: the exported weights in the real Eigen controller, stepping an Environment.
#include "i2a/trainer/collect.hpp"

#include <chrono>
#include <random>

#include "i2a/core/error.hpp"

namespace i2a::trainer {

ReplayDims replay_dims(const agent::EnvironmentInfo& info, std::uint32_t image_channels, std::uint32_t embed_dim) {
    ReplayDims d;
    d.obs_dim = static_cast<std::uint32_t>(info.feature_dim);
    if (info.image_width > 0) {
        d.image_width = info.image_width;
        d.image_height = info.image_height;
        d.image_channels = image_channels;
    }
    d.discrete_actions = static_cast<std::uint32_t>(std::max(info.actions.discrete, 0));
    d.continuous_actions = info.actions.continuous;
    d.embed_dim = embed_dim;
    d.validate();
    return d;
}

controller::HyperParams model_for(const std::string& preset, const agent::EnvironmentInfo& info,
                                  std::uint32_t image_channels, int cnn_depth, int embed_dim) {
    controller::HyperParams hp = controller::hparams_preset(preset);
    hp.obs_dim = static_cast<int>(info.feature_dim);
    if (info.image_width > 0) {
        hp.image_width = static_cast<int>(info.image_width);
        hp.image_height = static_cast<int>(info.image_height);
        hp.image_channels = static_cast<int>(image_channels);
        hp.cnn_depth = cnn_depth;
    }
    hp.discrete_actions = info.actions.discrete;
    hp.continuous_actions = static_cast<int>(info.actions.continuous);
    hp.embed_dim = embed_dim;
    hp.validate();
    return hp;
}

controller::Observation view_of(const msg::Observation& obs, int channels) {
    controller::Observation o;
    o.features = obs.features.data();
    o.size = obs.features.size();
    if (obs.image_encoding == msg::ImageEncoding::Rgb8 || obs.image_encoding == msg::ImageEncoding::Gray8) {
        o.image.data = obs.image_data.data();
        o.image.width = static_cast<int>(obs.image_width);
        o.image.height = static_cast<int>(obs.image_height);
        o.image.channels = channels;
    }
    return o;
}

void to_message(const controller::Action& action, bool has_discrete, msg::Action& out) {
    out.has_discrete = has_discrete;
    out.discrete = has_discrete ? action.discrete : 0;
    out.continuous.assign(action.continuous.begin(), action.continuous.begin() + action.continuous_size);
}

InProcessCollector::InProcessCollector(agent::Environment& env, const CollectOptions& options)
    : env_(env), options_(options) {
    if (options_.max_steps == 0) throw ConfigError("", 0, "max_steps", "must be at least 1");
    if (!(options_.instructed_share >= 0.0 && options_.instructed_share <= 1.0)) {
        throw ConfigError("", 0, "instructed_share", "must be in [0, 1]");
    }
    if (options_.instructed_share > 0.0) {
        if (options_.instructions.empty() || options_.encoder == nullptr) {
            throw ConfigError("", 0, "instructions", "instructed collection needs instructions and an encoder");
        }
        if (options_.instruction_steps == 0) throw ConfigError("", 0, "instruction_steps", "must be at least 1");
        embeddings_.resize(options_.instructions.size() * options_.encoder->dim());
        for (std::size_t k = 0; k < options_.instructions.size(); ++k) {
            const auto r = options_.encoder->encode(options_.instructions[k],
                                                    embeddings_.data() + k * options_.encoder->dim());
            if (!r.ok()) {
                throw ConfigError("", 0, "instructions",
                                  "encoder " + options_.encoder->name() + " failed on '" + options_.instructions[k] +
                                      "': " + r.error);
            }
        }
    }
}

CollectStats InProcessCollector::collect(const std::string& weights_path, const controller::HyperParams& hp,
                                         std::size_t episodes, std::uint64_t seed, std::vector<Episode>& out) {
    const auto t0 = std::chrono::steady_clock::now();
    const agent::EnvironmentInfo info = env_.info();
    const ReplayDims dims = replay_dims(info, options_.image_channels, static_cast<std::uint32_t>(hp.embed_dim));
    const auto weights = controller::Weights::load(weights_path, hp);
    const auto model = controller::Model::create(hp, weights);
    controller::ControllerOptions copt;
    copt.temperature = options_.temperature;
    copt.seed = seed * 0x9e3779b97f4a7c15ULL + 1;
    copt.noop_action = info.actions.discrete > 0 ? info.actions.noop : 0;
    const std::size_t n = info.agents;
    controller::Controller ctl(model, copt, n);
    std::vector<msg::Observation> obs(n);
    std::vector<controller::Observation> views(n);
    std::vector<controller::Setpoint> setpoints(n);  // inactive: rollouts run on the null embedding (paper)
    CollectStats stats;
    const std::size_t dim = options_.encoder != nullptr ? options_.encoder->dim() : 0;
    if (options_.instructed_share > 0.0 && dim != static_cast<std::size_t>(hp.embed_dim)) {
        throw ConfigError("", 0, "embed_dim",
                          "the collector's encoder makes " + std::to_string(dim) + "-float embeddings, the model reads " +
                              std::to_string(hp.embed_dim));
    }
    std::mt19937_64 rng(seed * 0x2545f4914f6cdd1dULL + 7);
    std::vector<char> instructed(n, 0);
    std::vector<std::size_t> since(n, 0);
    std::uint64_t next_id = 1;
    auto instruct = [&](std::size_t i) {
        const std::size_t k = std::uniform_int_distribution<std::size_t>(0, options_.instructions.size() - 1)(rng);
        (void)controller::make_setpoint(next_id++, embeddings_.data() + k * dim, dim, setpoints[i]);
        since[i] = 0;
        ++stats.instructions;
    };
    std::vector<controller::StepResult> results(n);
    std::vector<msg::Action> actions(n);
    const bool discrete = info.actions.discrete > 0;
    double returns = 0.0;
    for (std::size_t ep = 0; ep < episodes; ++ep) {
        Episode e;
        e.seed = seed + ep;
        e.tracks.resize(n);
        for (std::size_t i = 0; i < n; ++i) e.tracks[i].agent = static_cast<std::uint32_t>(i);
        env_.reset(e.seed);
        ctl.reset_all();
        for (std::size_t i = 0; i < n; ++i) {
            setpoints[i] = controller::Setpoint{};
            instructed[i] = options_.instructed_share > 0.0 &&
                            std::uniform_real_distribution<double>(0.0, 1.0)(rng) < options_.instructed_share;
            if (instructed[i]) instruct(i);
        }
        for (std::size_t t = 0;; ++t) {
            for (std::size_t i = 0; i < n; ++i) {
                env_.observe(i, obs[i]);
                views[i] = view_of(obs[i], static_cast<int>(dims.image_channels));
            }
            const bool end = env_.done() || t + 1 >= options_.max_steps;
            const auto status = ctl.step_batch(views.data(), setpoints.data(), results.data(), n);
            if (status != controller::StepStatus::ok) {
                throw Error(std::string(env_.kind()) + ": step " + std::to_string(t) +
                            ": the controller refused the observation: " + controller::to_string(status));
            }
            for (std::size_t i = 0; i < n; ++i) {
                Step s;
                s.features = obs[i].features;
                if (dims.image_bytes() > 0) s.image = obs[i].image_data;
                s.discrete = discrete ? results[i].action.discrete : -1;
                s.continuous.assign(results[i].action.continuous.begin(),
                                    results[i].action.continuous.begin() + dims.continuous_actions);
                s.reward = obs[i].reward;
                s.first = t == 0;
                s.last = end;
                s.terminal = end && env_.done() && (info.horizon == 0 || t < info.horizon);
                s.text = obs[i].text_state;
                s.p_stop = results[i].p_stop;
                returns += s.reward;
                e.tracks[i].steps.push_back(std::move(s));
                to_message(results[i].action, discrete, actions[i]);
            }
            stats.steps += n;
            if (end) break;
            for (std::size_t i = 0; i < n; ++i) {
                if (instructed[i] && (results[i].stopped || ++since[i] >= options_.instruction_steps)) instruct(i);
            }
            env_.step(actions);
        }
        out.push_back(std::move(e));
        ++stats.episodes;
    }
    stats.mean_return = stats.episodes ? returns / static_cast<double>(stats.episodes * n) : 0.0;
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return stats;
}

}  // namespace i2a::trainer
