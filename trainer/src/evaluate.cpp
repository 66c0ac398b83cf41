// Environment-judged instruction following: one instruction per fresh episode, the Eigen controller acting.
#include "i2a/trainer/evaluate.hpp"

#include <random>

#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "i2a/trainer/collect.hpp"

namespace i2a::trainer {

EvalResult evaluate_instructions(agent::Environment& env, const SubtaskJudge& judge, const std::string& weights_path,
                                 const controller::HyperParams& hp, controller::LanguageEncoder& encoder,
                                 const EvalOptions& o) {
    if (o.max_steps == 0) throw ConfigError("", 0, "max_steps", "must be at least 1");
    const agent::EnvironmentInfo info = env.info();
    const ReplayDims dims = replay_dims(info, o.image_channels, static_cast<std::uint32_t>(hp.embed_dim));
    const auto weights = controller::Weights::load(weights_path, hp);
    controller::check_encoder(weights, encoder, weights_path);
    const auto model = controller::Model::create(hp, weights);
    controller::ControllerOptions copt;
    copt.greedy = o.greedy;
    copt.temperature = o.temperature;
    copt.stop_threshold = o.stop_threshold;
    copt.noop_action = info.actions.discrete > 0 ? info.actions.noop : 0;
    copt.seed = o.seed;
    const std::size_t n = info.agents;
    controller::Controller ctl(model, copt, n);

    const std::vector<Subtask> vocab = judge.vocabulary();
    std::vector<std::pair<std::size_t, std::string>> items;  // (vocabulary index, phrasing)
    for (std::size_t k = 0; k < vocab.size(); ++k) {
        for (const auto& p : o.held_out ? vocab[k].held_out : vocab[k].phrasings) items.emplace_back(k, p);
    }
    if (items.empty()) {
        throw ConfigError("", 0, "vocabulary",
                          std::string("the environment's vocabulary has no ") +
                              (o.held_out ? "held-out" : "training") + " phrasing to evaluate");
    }
    EvalResult r;
    r.per_subtask.resize(vocab.size());
    for (std::size_t k = 0; k < vocab.size(); ++k) r.per_subtask[k].name = vocab[k].name;
    std::mt19937_64 rng(o.seed);
    std::vector<msg::Observation> obs(n);
    std::vector<controller::Observation> views(n);
    std::vector<controller::Setpoint> setpoints(n);
    std::vector<controller::StepResult> results(n);
    std::vector<msg::Action> actions(n);
    const bool discrete = info.actions.discrete > 0;
    std::vector<float> embedding(encoder.dim());
    double stop_steps = 0.0;
    std::uint64_t next_seed = o.seed;
    for (std::size_t trial = 0; trial < o.instructions; ++trial) {
        const auto& [k, text] = items[trial % items.size()];
        const controller::EncodeResult er = encoder.encode(text, embedding.data());
        if (!er.ok()) throw Error("evaluation: encoder " + encoder.name() + " failed on '" + text + "': " + er.error);
        for (auto& sp : setpoints) sp = controller::Setpoint{};
        (void)controller::make_setpoint(trial + 1, embedding.data(), embedding.size(), setpoints[0]);
        for (std::size_t tries = 0;; ++tries) {
            env.reset(next_seed++);
            env.observe(0, obs[0]);
            Step first;
            first.features = obs[0].features;
            first.text = obs[0].text_state;
            if (judge.applicable(first, vocab[k].id)) break;
            ++r.skipped_starts;
            if (tries >= 1000) {
                throw Error("evaluation: no start of 1000 drawn where '" + vocab[k].name + "' is applicable");
            }
        }
        ctl.reset_all();
        std::vector<Step> steps;
        std::size_t completion = SIZE_MAX, stop = SIZE_MAX;
        for (std::size_t t = 0; t < o.max_steps; ++t) {
            for (std::size_t i = 0; i < n; ++i) {
                env.observe(i, obs[i]);
                views[i] = view_of(obs[i], static_cast<int>(dims.image_channels));
            }
            Step s;
            s.features = obs[0].features;
            s.text = obs[0].text_state;
            s.reward = obs[0].reward;
            s.first = t == 0;
            steps.push_back(std::move(s));
            if (completion == SIZE_MAX && judge.completes(steps.data(), steps.size(), vocab[k].id)) {
                completion = t;
            }
            const auto status = ctl.step_batch(views.data(), setpoints.data(), results.data(), n);
            if (status != controller::StepStatus::ok) {
                throw Error(std::string(env.kind()) + ": the controller refused step " + std::to_string(t) + ": " +
                            controller::to_string(status));
            }
            if (results[0].stopped && stop == SIZE_MAX) stop = t;
            if (stop != SIZE_MAX && completion != SIZE_MAX) break;
            if (stop != SIZE_MAX && t >= stop + o.tolerance) break;
            if (env.done()) break;
            for (std::size_t i = 0; i < n; ++i) {
                if (o.random_policy) {
                    if (discrete) results[i].action.discrete = std::uniform_int_distribution<int>(0, info.actions.discrete - 1)(rng);
                    for (std::uint32_t c = 0; c < results[i].action.continuous_size; ++c)
                        results[i].action.continuous[c] = std::uniform_real_distribution<float>(-1.0f, 1.0f)(rng);
                }
                to_message(results[i].action, discrete, actions[i]);
            }
            env.step(actions);
        }
        ++r.trials;
        ++r.per_subtask[k].trials;
        if (completion != SIZE_MAX) ++r.completed;
        if (stop != SIZE_MAX) {
            ++r.stopped;
            stop_steps += static_cast<double>(stop);
        }
        const bool ok = completion != SIZE_MAX && stop != SIZE_MAX &&
                        (stop >= completion ? stop - completion : completion - stop) <= o.tolerance;
        if (ok) {
            ++r.successes;
            ++r.per_subtask[k].successes;
        }
    }
    r.mean_steps_to_stop = r.stopped ? stop_steps / static_cast<double>(r.stopped) : 0.0;
    return r;
}

}  // namespace i2a::trainer
