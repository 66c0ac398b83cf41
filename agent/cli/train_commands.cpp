// `i2a record`, `i2a replay`, `i2a annotate`, `i2a train` and `i2a eval`: flags only; the work is
// i2a::trainer's (record.hpp, commands.hpp, train_command.hpp).
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "environments.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/core/error.hpp"
#include "i2a/trainer/collect.hpp"
#include "i2a/trainer/commands.hpp"
#include "i2a/trainer/instruction_set.hpp"
#include "i2a/trainer/record.hpp"
#include "training_envs.hpp"
#ifdef I2A_HAVE_TORCH
#include "i2a/trainer/train_command.hpp"
#endif

namespace i2a::cli {

namespace {

void log_line(const std::string& line) {
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    std::cerr << line << std::endl;
}

struct ScenarioTopics {
    agent::Scenario scenario;
    mw::MiddlewareConfig middleware;
    agent::EnvironmentInfo info;
};

ScenarioTopics scenario_topics(const std::string& path, const std::string& vendor, int domain) {
    const agent::EnvironmentRegistry registry = environments();
    ScenarioTopics t{agent::load_scenario(path, registry), {}, {}};
    t.middleware = t.scenario.middleware;
    mw::override_transport(t.middleware, vendor, domain, path);
    t.info = registry.at(t.scenario.environment_kind, path, t.scenario.environment_line)
                 .make(t.scenario.environment)
                 ->info();
    return t;
}

struct RecordFlags {
    std::string scenario;
    std::string out;
    std::string vendor;
    int domain = -1;
    std::size_t capacity = 1024;
    std::size_t episodes = 0;
    double timeout_s = 0;
    bool append = false;
    int image_channels = 3;
    EncoderFlags encoder;
};

int run_record(const RecordFlags& f) {
    const ScenarioTopics t = scenario_topics(f.scenario, f.vendor, f.domain);
    trainer::RecordOptions o;
    o.transport = t.middleware.transport;
    o.qos = t.middleware.qos;
    o.agents = t.scenario.agent_ids();
    const int embed_dim = t.scenario.agents.empty() ? 384 : t.scenario.agents[0].learned.hparams.embed_dim;
    o.dims = trainer::replay_dims(t.info, t.info.image_width > 0 ? static_cast<std::uint32_t>(f.image_channels) : 0,
                                  static_cast<std::uint32_t>(embed_dim));
    o.noop = t.info.actions.discrete > 0 ? t.info.actions.noop : 0;
    o.horizon = t.scenario.run.horizon > 0 ? t.scenario.run.horizon : t.info.horizon;
    o.seed = t.scenario.run.seed;
    o.path = f.out;
    o.capacity = f.capacity;
    o.append = f.append;
    o.max_episodes = f.episodes;
    o.timeout = std::chrono::nanoseconds(static_cast<long long>(f.timeout_s * 1e9));
    const auto encoder = f.encoder.make(embed_dim);
    o.encoder = encoder.get();
    o.log = [](const std::string& line) { log_line("[record] " + line); };
    const trainer::RecordStats s = trainer::record_topics(o, &stop_requested());
    std::cout << nlohmann::json{{"episodes", s.episodes},
                                {"steps", s.steps},
                                {"labelled_steps", s.labelled_steps},
                                {"complete_steps", s.completed},
                                {"missing_actions", s.missing_actions},
                                {"incomplete_episodes", s.incomplete_episodes},
                                {"bad_instructions", s.bad_instructions},
                                {"dropped", s.dropped},
                                {"store_episodes", s.store_episodes},
                                {"ended_by", s.ended_by},
                                {"file", f.out}}
                     .dump()
              << std::endl;
    return s.ended_by == "timeout" && s.episodes == 0 ? 4 : 0;
}

struct ReplayFlags {
    std::string file;
    std::string scenario;
    std::string vendor;
    int domain = -1;
    double rate = 1.0;
    double period_ms = 0;
    bool loop = false;
    double wait_s = 5;
};

int run_replay(const ReplayFlags& f) {
    const ScenarioTopics t = scenario_topics(f.scenario, f.vendor, f.domain);
    trainer::PlayOptions o;
    o.transport = t.middleware.transport;
    o.qos = t.middleware.qos;
    o.agents = t.scenario.agent_ids();
    o.path = f.file;
    o.rate = f.rate;
    o.period = std::chrono::nanoseconds(static_cast<long long>(f.period_ms * 1e6));
    o.loop = f.loop;
    o.wait_for_reader = std::chrono::nanoseconds(static_cast<long long>(f.wait_s * 1e9));
    o.log = [](const std::string& line) { log_line("[replay] " + line); };
    const trainer::PlayStats s = trainer::play_topics(o, &stop_requested());
    std::cout << nlohmann::json{{"episodes", s.episodes},
                                {"steps", s.steps},
                                {"observations", s.observations},
                                {"actions", s.actions},
                                {"instructions", s.instructions},
                                {"stop_events", s.stop_events},
                                {"write_failures", s.write_failures},
                                {"seconds", s.seconds}}
                     .dump()
              << std::endl;
    return s.write_failures == 0 ? 0 : 1;
}

struct AnnotateFlags {
    trainer::AnnotateCommandOptions o;
    std::string env = "kitchen";
    std::string placement = "uniform";
    EncoderFlags encoder;
};

int run_annotate(AnnotateFlags& f) {
    f.o.annotate.placement = trainer::parse_placement(f.placement);
    TrainingEnvironment env = training_environment(f.env);
    // The store's embed_dim decides the encoder's length; annotate_command checks it again.
    const trainer::ReplayStore head = trainer::ReplayStore::load(f.o.replay, 1);
    // A store of another environment (other sizes) is refused before its steps are judged.
    const trainer::ReplayDims d = head.dims();
    const trainer::ReplayDims want = trainer::replay_dims(env.environment->info(), d.image_channels, d.embed_dim);
    if (d != want) {
        throw ConfigError(
            f.o.replay, 0, "header",
            "the store has " + to_string(d) + " but " + env.kind + " (--env " + f.env + ") has " + to_string(want));
    }
    const auto encoder = f.encoder.make(static_cast<int>(head.dims().embed_dim));
    const trainer::CommandStatus st = trainer::annotate_command(f.o, command_inputs(env, encoder.get()), std::cerr);
    return st.ok() ? 0 : 1;
}

struct EvalFlags {
    trainer::EvalCommandOptions o;
    std::string env = "kitchen";
    std::string instructions;
    bool training_phrasings = false;
    bool json = false;
    EncoderFlags encoder;
};

nlohmann::json eval_json(const trainer::EvalResult& r) {
    nlohmann::json per = nlohmann::json::object();
    for (const auto& p : r.per_subtask) {
        if (p.trials == 0) continue;
        per[p.name] = {{"trials", p.trials},
                       {"successes", p.successes},
                       {"accuracy", static_cast<double>(p.successes) / static_cast<double>(p.trials)}};
    }
    return {{"instruction_accuracy", r.accuracy()},
            {"n_instructions", r.trials},
            {"successes", r.successes},
            {"completed", r.completed},
            {"stopped", r.stopped},
            {"mean_steps_to_stop", r.mean_steps_to_stop},
            {"per_entry", per}};
}

nlohmann::json score_json(const trainer::TaskScore& s) {
    nlohmann::json rows = nlohmann::json::object();
    for (const trainer::ScoreRow* r : {&s.planner_controller, &s.controller_only, &s.planner_only}) {
        rows[r->name] = {{"meaning", r->meaning},
                         {"score", r->score},
                         {"soups_served", r->figure("soups_served")},
                         {"shaped_score", r->figure("shaped_score")},
                         {"episode_scores", r->episode_scores},
                         {"planner_answers", r->answers},
                         {"instructions", r->instructions},
                         {"stops", r->stops}};
    }
    return {{"planner_controller", s.planner_controller.score},
            {"controller_only", s.controller_only.score},
            {"planner_only", s.planner_only.score},
            {"episodes", s.seeds.size()},
            {"horizon", s.options.horizon},
            {"planner_period", s.options.planner_period},
            {"seeds", s.seeds},
            {"rows", rows}};
}

int run_eval(EvalFlags& f) {
    TrainingEnvironment env = training_environment(f.env);
    if (!env.judge) {
        throw ConfigError("", 0, "--env", "environment '" + env.kind + "' offers no sub-task judge to evaluate with");
    }
    f.o.eval.held_out = !f.training_phrasings;
    std::unique_ptr<trainer::SubtaskJudge> listed;
    if (!f.instructions.empty()) {
        listed = trainer::judge_with_instructions(
            *env.judge, trainer::load_instruction_set(f.instructions, env.judge->vocabulary()));
        f.o.eval.held_out = true;
    }
    f.o.score.seed = f.o.eval.seed;
    const auto encoder = f.encoder.make(f.o.embed_dim);
    trainer::CommandInputs in = command_inputs(env, encoder.get());
    if (listed) in.judge = listed.get();
    const trainer::EvalCommandResult r = trainer::eval_command(f.o, in, std::cerr);
    if (!r.ok()) return 1;
    if (f.json) {
        nlohmann::json j = eval_json(r.result);
        j["weights"] = f.o.weights;
        if (r.score) j["score"] = score_json(*r.score);
        j["instructions"] = f.instructions.empty() ? (f.training_phrasings ? "training" : "held_out") : f.instructions;
        std::cout << j.dump() << std::endl;
    }
    return 0;
}

#ifdef I2A_HAVE_TORCH
struct TrainFlags {
    trainer::TrainCommandOptions o;
    std::string env = "kitchen";
    std::string placement = "events";
    bool no_eval = false;
    EncoderFlags encoder;
};

int run_train(TrainFlags& f) {
    f.o.annotate.placement = trainer::parse_placement(f.placement);
    f.o.evaluate_at_end = !f.no_eval;
    TrainingEnvironment env = training_environment(f.env);
    const auto encoder = f.encoder.make(f.o.embed_dim);
    const trainer::TrainReport r = trainer::train(f.o, command_inputs(env, encoder.get()), std::cerr);
    if (!r.ok()) return 1;
    nlohmann::json j{{"rounds", r.rounds},   {"updates", r.updates}, {"episodes", r.episodes},
                     {"seconds", r.seconds}, {"weights", r.weights}, {"train_cpu_seconds", r.train_cpu_seconds}};
    if (r.eval) j["eval"] = eval_json(*r.eval);
    std::cout << j.dump() << std::endl;
    return 0;
}
#endif

void add_placement(CLI::App& cmd, std::string& placement, trainer::AnnotateOptions& a) {
    cmd.add_option("--placement", placement, "Segment placement: uniform (the paper's) or events (hindsight)")
        ->check(CLI::IsMember({"uniform", "events"}))
        ->capture_default_str();
    cmd.add_option("--share", a.share, "Share of the unannotated steps to cover with segments")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    cmd.add_option("--min-length", a.min_length, "Shortest segment")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd.add_option("--max-length", a.max_length, "Longest segment")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
}

}  // namespace

void add_train_commands(CLI::App& app, Action& action) {
    static RecordFlags rec;
    CLI::App* r = app.add_subcommand(
        "record", "Record a running scenario's observation, action, instruction and stop topics into a replay store");
    r->add_option("scenario", rec.scenario, "Scenario YAML of the run (its transport, qos, agents, environment)")
        ->required()
        ->check(CLI::ExistingFile);
    r->add_option("-o,--out", rec.out, "Replay store file to write")->required();
    r->add_option("--vendor", rec.vendor, "DDS vendor (overrides the file)");
    r->add_option("--domain", rec.domain, "DDS domain id, 0..232 (overrides the file)")
        ->check(CLI::Range(0, mw::max_domain_id));
    r->add_option("--capacity", rec.capacity, "FIFO capacity in episodes")
        ->check(CLI::Range(1, 1 << 24))
        ->capture_default_str();
    r->add_option("--episodes", rec.episodes, "Stop after this many episodes (0: when the run ends)");
    r->add_option("--timeout", rec.timeout_s, "Stop after this many seconds (0: no limit)")
        ->check(CLI::NonNegativeNumber);
    r->add_flag("--append", rec.append, "Add to an existing store file of the same dimensions");
    r->add_option("--image-channels", rec.image_channels, "Channels of the raw images (when there are images)")
        ->check(CLI::Range(1, 4))
        ->capture_default_str();
    rec.encoder.add_to(*r);
    r->callback([&action] { action = [] { return guarded([] { return run_record(rec); }); }; });

    static ReplayFlags rep;
    CLI::App* p = app.add_subcommand("replay", "Publish a replay store onto a scenario's topics at the recorded pace");
    p->add_option("file", rep.file, "Replay store file")->required()->check(CLI::ExistingFile);
    p->add_option("scenario", rep.scenario, "Scenario YAML (transport, qos, agent ids)")
        ->required()
        ->check(CLI::ExistingFile);
    p->add_option("--rate", rep.rate, "Multiple of the recorded pace (0: as fast as possible)")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    p->add_option("--period", rep.period_ms, "Milliseconds per step for stores without stamps");
    p->add_flag("--loop", rep.loop, "Start again at the end until interrupted");
    p->add_option("--wait", rep.wait_s, "Seconds to wait for an observation reader first")->capture_default_str();
    p->add_option("--vendor", rep.vendor, "DDS vendor (overrides the file)");
    p->add_option("--domain", rep.domain, "DDS domain id, 0..232 (overrides the file)")
        ->check(CLI::Range(0, mw::max_domain_id));
    p->callback([&action] { action = [] { return guarded([] { return run_replay(rep); }); }; });

    static AnnotateFlags ann;
    CLI::App* a = app.add_subcommand("annotate", "Label random segments of a replay store with instructions");
    a->add_option("file", ann.o.replay, "Replay store file")->required()->check(CLI::ExistingFile);
    a->add_option("-o,--out", ann.o.output, "Write here (default: replace the file)");
    a->add_option("--annotator", ann.o.annotator, "env (the environment's judge) or template (the packed actions)")
        ->capture_default_str();
    a->add_option("--env", ann.env, "Scenario file or environment kind the store was recorded in")
        ->capture_default_str();
    a->add_option("--seed", ann.o.annotate.seed, "Random seed")->capture_default_str();
    a->add_option("--capacity", ann.o.capacity, "FIFO capacity in episodes")
        ->check(CLI::Range(1, 1 << 24))
        ->capture_default_str();
    add_placement(*a, ann.placement, ann.o.annotate);
    ann.encoder.add_to(*a);
    a->callback([&action] { action = [] { return guarded([] { return run_annotate(ann); }); }; });

    static EvalFlags ev;
    CLI::App* e = app.add_subcommand("eval",
                                     "Instruction-following accuracy and task score of exported weights, judged by the "
                                     "environment");
    e->add_option("weights", ev.o.weights, "Exported controller weights (safetensors)")
        ->required()
        ->check(CLI::ExistingFile);
    e->add_option("--env", ev.env, "Scenario file or environment kind")->capture_default_str();
    e->add_option("--preset", ev.o.preset, "Model sizes the weights were trained with (auto: read from the file)")->capture_default_str();
    e->add_option("--embed-dim", ev.o.embed_dim, "Instruction embedding length")
        ->check(CLI::Range(1, 65536))
        ->capture_default_str();
    e->add_option("--trials", ev.o.eval.instructions, "Instructions to try")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    e->add_option("--instructions", ev.instructions, "YAML list of {text, task} to try instead of the held-out set")
        ->check(CLI::ExistingFile);
    e->add_flag("--training-phrasings", ev.training_phrasings, "Try the vocabulary's training phrasings instead");
    e->add_option("--seed", ev.o.eval.seed, "First environment seed")->capture_default_str();
    e->add_option("--max-steps", ev.o.eval.max_steps, "Steps an instruction may take")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    e->add_option("--tolerance", ev.o.eval.tolerance, "Steps the stop may be off the completion")
        ->capture_default_str();
    e->add_option(
         "--score-episodes", ev.o.score.episodes,
         "Episodes per row of the task score (planner + controller, controller only, planner only); 0 skips it")
        ->check(CLI::Range(0, 100000))
        ->capture_default_str();
    e->add_option("--planner-period", ev.o.score.planner_period,
                  "Task score: env steps one planner answer takes (the paper's 1.04 s at 37.5 steps/s)")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    e->add_option("--horizon", ev.o.score.horizon, "Task score: steps per episode")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    e->add_flag("--json", ev.json, "Print the result as one JSON object on stdout");
    ev.encoder.add_to(*e);
    e->callback([&action] { action = [] { return guarded([] { return run_eval(ev); }); }; });

    CLI::App* t = app.add_subcommand("train", "Train a controller from its own relabelled rollouts (libtorch)");
#ifdef I2A_HAVE_TORCH
    static TrainFlags tr;
    t->add_option("--env", tr.env, "Scenario file or environment kind to collect in")->capture_default_str();
    t->add_option("-o,--out", tr.o.out_dir, "Output folder (weights, checkpoint, store, losses)")
        ->capture_default_str();
    t->add_flag("--resume", tr.o.resume, "Continue the run in the output folder from its checkpoint");
    t->add_option("--replay", tr.o.initial_replay,
                  "Start from this store (from i2a record and i2a annotate) instead of collecting the prefill")
        ->check(CLI::ExistingFile);
    t->add_option("--preset", tr.o.preset, "Model sizes")->capture_default_str();
    t->add_option("--embed-dim", tr.o.embed_dim, "Instruction embedding length")
        ->check(CLI::Range(1, 65536))
        ->capture_default_str();
    t->add_option("--seed", tr.o.seed, "Random seed")->capture_default_str();
    t->add_option("--rounds", tr.o.rounds, "Collect-annotate-train rounds in all (a resumed run counts the earlier)")
        ->check(CLI::Range(1, 10000000))
        ->capture_default_str();
    t->add_option("--updates", tr.o.updates_per_round, "Updates per round")
        ->check(CLI::Range(0, 10000000))
        ->capture_default_str();
    t->add_option("--episodes", tr.o.episodes_per_round, "Episodes collected per round")->capture_default_str();
    t->add_option("--prefill", tr.o.prefill_episodes, "Episodes collected before the first update")
        ->check(CLI::Range(1, 10000000))
        ->capture_default_str();
    t->add_option("--capacity", tr.o.capacity, "Replay FIFO capacity in episodes")
        ->check(CLI::Range(1, 1 << 24))
        ->capture_default_str();
    t->add_option("--annotator", tr.o.annotator, "env or template")->capture_default_str();
    add_placement(*t, tr.placement, tr.o.annotate);
    t->add_option("--batch", tr.o.config.batch, "Windows per update")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
    t->add_option("--sequence", tr.o.config.sequence, "Steps per window")
        ->check(CLI::Range(2, 4096))
        ->capture_default_str();
    t->add_option("--imagine-starts", tr.o.config.imagine_starts, "Imagination start states per update")
        ->capture_default_str();
    t->add_option("--balance-labels", tr.o.config.balance_labels,
                  "Share of windows drawn around a completed segment, every instruction equally often (0: uniform)")
        ->check(CLI::Range(0.0, 1.0))
        ->capture_default_str();
    t->add_option("--max-steps", tr.o.collect.max_steps, "Steps an episode is cut at")
        ->check(CLI::Range(1, 10000000))
        ->capture_default_str();
    t->add_option("--max-minutes", tr.o.max_minutes, "Stop after the round that passes this wall time")
        ->check(CLI::NonNegativeNumber);
    t->add_option("--eval-trials", tr.o.eval.instructions, "Held-out instructions of the final evaluation")
        ->check(CLI::Range(1, 1000000))
        ->capture_default_str();
    t->add_flag("--no-eval", tr.no_eval, "Skip the final evaluation");
    t->add_flag("!--no-png", tr.o.curves_png, "Do not draw losses.png");
    tr.encoder.add_to(*t);
    t->callback([&action] { action = [] { return guarded([] { return run_train(tr); }); }; });
#else
    t->allow_extras();
    t->callback([&action] {
        action = [] {
            std::cerr << "i2a: error: train: this i2a was built without the trainer (libtorch was not found at build "
                         "time; install Debian's libtorch-dev and configure again with -DI2A_WITH_TORCH=ON)\n";
            return 2;
        };
    });
#endif
}

}  // namespace i2a::cli
