// The task score of planner + controller, controller alone and planner alone on the same seeds.
#include "i2a/trainer/task_score.hpp"

#include <cstring>
#include <optional>

#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"
#include "i2a/trainer/collect.hpp"

namespace i2a::trainer {

double ScoreRow::figure(const std::string& key) const {
    for (const agent::Figure& f : figures) {
        if (f.first == key) return f.second;
    }
    return 0.0;
}

namespace {

enum class Row { PlannerController, ControllerOnly, PlannerOnly };

// What the rows share: the environment of the score, the model, the options.
struct Setup {
    const ScoreInputs& inputs;
    const ScoreOptions& o;
    controller::LanguageEncoder& encoder;
    std::shared_ptr<const controller::Model> model;
    std::unique_ptr<agent::Environment> env;
    agent::EnvironmentInfo info;
    bool discrete = false;
};

void digest(std::uint64_t& h, const msg::Action& a) {
    auto mix = [&h](std::uint64_t v) {
        for (int b = 0; b < 8; ++b) {
            h ^= (v >> (8 * b)) & 0xffu;
            h *= 0x100000001b3ULL;
        }
    };
    mix(a.has_discrete ? static_cast<std::uint64_t>(static_cast<std::uint32_t>(a.discrete)) : ~0ULL);
    for (const float c : a.continuous) {
        std::uint32_t bits = 0;
        static_assert(sizeof(bits) == sizeof(c), "float is 32 bits");
        std::memcpy(&bits, &c, sizeof(bits));
        mix(bits);
    }
}

msg::Action noop_of(const agent::EnvironmentInfo& info) {
    msg::Action a;
    a.has_discrete = info.actions.discrete > 0;
    a.discrete = a.has_discrete ? info.actions.noop : 0;
    a.continuous.assign(info.actions.continuous, 0.0f);
    return a;
}

// One agent's planner between answers.
struct Instructed {
    std::unique_ptr<planner::Planner> planner;
    std::string agent_id;
    std::optional<std::string> pending;  // the answer being computed
    std::string text;                    // the instruction in force ("" = none yet)
    std::uint64_t id = 0;
    std::uint64_t issued = 0;
    bool stopped = false;  // the stop head fired since the instruction was put in force
    std::optional<msg::StopEvent> last_stop;
    float p_stop = 0.0f;
    controller::Setpoint setpoint;
};

// Queries the planner with the observation of step `t` (advance, then emit: one answer per period).
void query(Instructed& a, std::uint64_t t, const std::shared_ptr<const msg::Observation>& obs) {
    planner::PlannerContext ctx;
    ctx.agent_id = a.agent_id;
    ctx.step = t;
    ctx.observation = obs;
    ctx.p_stop = a.p_stop;
    ctx.last_stop = a.last_stop;
    ctx.instruction_id = a.id;
    ctx.instruction = a.text;
    ctx.instruction_step = a.issued;
    (void)a.planner->advance(ctx);
    ctx.reason = a.id == 0   ? planner::EmitReason::First
                 : a.stopped ? planner::EmitReason::Stop
                             : planner::EmitReason::Cadence;
    a.pending = a.planner->emit(ctx).instruction;
}

// Puts the pending answer in force at step `t`; returns whether it is a new instruction.
bool land(Instructed& a, std::uint64_t t, controller::LanguageEncoder& encoder) {
    std::optional<std::string> answer = std::move(a.pending);
    a.pending.reset();
    if (!answer || answer->empty()) return false;
    if (a.id != 0 && !a.stopped && *answer == a.text) return false;  // the instruction in force goes on
    std::vector<float> e(encoder.dim());
    const controller::EncodeResult er = encoder.encode(*answer, e.data());
    if (!er.ok()) throw Error("task score: encoder " + encoder.name() + " failed on '" + *answer + "': " + er.error);
    a.text = std::move(*answer);
    a.id += 1;
    a.issued = t;
    a.stopped = false;
    const controller::EncodeResult sr = controller::make_setpoint(a.id, e.data(), e.size(), a.setpoint);
    if (!sr.ok()) throw Error("task score: setpoint for '" + a.text + "': " + sr.error);
    return true;
}

void run_episode(Setup& s, Row row, std::uint64_t seed, ScoreRow& out) {
    const ScoreOptions& o = s.o;
    const std::size_t n = s.info.agents;
    const std::uint64_t period = o.planner_period;
    agent::Environment& env = *s.env;
    env.reset(seed);

    std::optional<controller::Controller> ctl;
    std::vector<Instructed> chefs(row == Row::PlannerController ? n : 0);
    std::vector<ScriptedActor> actors(row == Row::PlannerOnly ? n : 0);
    if (row != Row::PlannerOnly) {
        controller::ControllerOptions copt;
        copt.greedy = o.greedy;
        copt.temperature = o.temperature;
        copt.stop_threshold = o.stop_threshold;
        copt.noop_action = s.discrete ? s.info.actions.noop : 0;
        copt.seed = seed;
        ctl.emplace(s.model, copt, n);
    }
    for (std::size_t i = 0; i < chefs.size(); ++i) {
        chefs[i].planner = s.inputs.planner(i, seed);
        if (!chefs[i].planner)
            throw Error("task score: the environment made no planner for agent " + std::to_string(i));
        chefs[i].agent_id = "agent_" + std::to_string(i);
    }
    for (std::size_t i = 0; i < actors.size(); ++i) {
        actors[i] = s.inputs.actor(i, seed);
        if (!actors[i])
            throw Error("task score: the environment made no scripted actor for agent " + std::to_string(i));
    }

    const msg::Action noop = noop_of(s.info);
    std::vector<std::shared_ptr<msg::Observation>> obs(n);
    for (auto& p : obs) p = std::make_shared<msg::Observation>();
    std::vector<controller::Observation> views(n);
    std::vector<controller::Setpoint> null_setpoints(n);  // inactive: the null embedding
    std::vector<controller::Setpoint> setpoints(n);
    std::vector<controller::StepResult> results(n);
    std::vector<msg::Action> actions(n), pending_actions(n, noop);
    for (std::uint64_t t = 0; t < o.horizon && !env.done(); ++t) {
        const bool asks = t % period == 0;
        const bool answers = t % period == period - 1;
        for (std::size_t i = 0; i < n; ++i) {
            env.observe(i, *obs[i]);
            obs[i]->step = t;
        }
        if (row == Row::PlannerOnly) {
            for (std::size_t i = 0; i < n; ++i) {
                if (asks) {
                    pending_actions[i] = actors[i](*obs[i]);
                    ++out.answers;
                }
                actions[i] = answers ? pending_actions[i] : noop;
            }
        } else {
            for (std::size_t i = 0; i < n; ++i) views[i] = view_of(*obs[i], static_cast<int>(o.image_channels));
            const controller::Setpoint* sp = null_setpoints.data();
            if (row == Row::PlannerController) {
                for (std::size_t i = 0; i < n; ++i) {
                    Instructed& a = chefs[i];
                    if (asks) {
                        query(a, t, obs[i]);
                        ++out.answers;
                    }
                    if (answers && land(a, t, s.encoder)) ++out.instructions;
                    setpoints[i] = a.setpoint;
                }
                sp = setpoints.data();
            }
            const auto status = ctl->step_batch(views.data(), sp, results.data(), n);
            if (status != controller::StepStatus::ok) {
                throw Error(std::string(env.kind()) + ": the controller refused step " + std::to_string(t) + ": " +
                            controller::to_string(status));
            }
            for (std::size_t i = 0; i < n; ++i) {
                to_message(results[i].action, s.discrete, actions[i]);
                if (!results[i].stopped) continue;
                ++out.stops;
                if (row != Row::PlannerController) continue;
                Instructed& a = chefs[i];
                a.stopped = true;
                msg::StopEvent stop;
                stop.agent_id = a.agent_id;
                stop.instruction_id = a.id;
                stop.step = t + 1;
                stop.p_stop = results[i].p_stop;
                stop.cause = msg::StopCause::Head;
                a.last_stop = stop;
            }
            if (row == Row::PlannerController) {
                for (std::size_t i = 0; i < n; ++i) chefs[i].p_stop = results[i].p_stop;
            }
        }
        for (const msg::Action& a : actions) digest(out.actions_digest, a);
        env.step(actions);
    }
    const std::vector<agent::Figure> figures = env.summary();
    bool has_score = false;
    for (const agent::Figure& f : figures) {
        if (f.first == "score") {
            has_score = true;
            out.episode_scores.push_back(f.second);
        }
    }
    if (!has_score) throw Error(std::string(env.kind()) + ": its episode summary has no 'score' figure");
    if (out.figures.empty()) {
        for (const agent::Figure& f : figures) out.figures.emplace_back(f.first, 0.0);
    }
    for (agent::Figure& mean : out.figures) {
        for (const agent::Figure& f : figures) {
            if (f.first == mean.first) mean.second += f.second;
        }
    }
}

ScoreRow run_row(Setup& s, Row row, const std::vector<std::uint64_t>& seeds) {
    ScoreRow r;
    r.actions_digest = 0xcbf29ce484222325ULL;
    switch (row) {
        case Row::PlannerController:
            r.name = "planner_controller";
            r.meaning =
                "each agent runs the learned controller on the instruction its language planner last answered "
                "(one answer per planner period, asynchronous: the controller never waits)";
            break;
        case Row::ControllerOnly:
            r.name = "controller_only";
            r.meaning = "each agent runs the learned controller on the null embedding: no instruction, no planner";
            break;
        case Row::PlannerOnly:
            r.name = "planner_only";
            r.meaning =
                "no controller: once per planner period each agent takes the action the environment's "
                "scripted actor picks from the observation the planner saw, and the no-op otherwise";
            break;
    }
    for (const std::uint64_t seed : seeds) run_episode(s, row, seed, r);
    const double count = static_cast<double>(seeds.size());
    for (agent::Figure& f : r.figures) f.second /= count;
    r.score = r.figure("score");
    return r;
}

}  // namespace

TaskScore score_task(const ScoreInputs& inputs, const std::string& weights_path, const controller::HyperParams& hp,
                     controller::LanguageEncoder& encoder, const ScoreOptions& o) {
    if (!inputs.available()) {
        throw ConfigError("", 0, "environment", "the environment offers no planner and scripted actor to score with");
    }
    if (o.episodes == 0) throw ConfigError("", 0, "episodes", "must be at least 1");
    if (o.horizon == 0) throw ConfigError("", 0, "horizon", "must be at least 1 step");
    if (o.planner_period == 0) throw ConfigError("", 0, "planner_period", "must be at least 1 step");
    const auto weights = controller::Weights::load(weights_path, hp);
    controller::check_encoder(weights, encoder, weights_path);
    Setup s{inputs, o, encoder, controller::Model::create(hp, weights), inputs.environment(o.horizon), {}, false};
    if (!s.env) throw Error("task score: the environment factory made no environment");
    s.info = s.env->info();
    s.discrete = s.info.actions.discrete > 0;
    TaskScore ts;
    ts.options = o;
    for (std::size_t k = 0; k < o.episodes; ++k) ts.seeds.push_back(o.seed + k);
    ts.planner_controller = run_row(s, Row::PlannerController, ts.seeds);
    ts.controller_only = run_row(s, Row::ControllerOnly, ts.seeds);
    ts.planner_only = run_row(s, Row::PlannerOnly, ts.seeds);
    return ts;
}

}  // namespace i2a::trainer
