// The torch-free command entry points: annotate a replay file, evaluate exported weights.
#include "i2a/trainer/commands.hpp"

#include <chrono>
#include <cstdio>
#include <ostream>

#include "i2a/controller/weights.hpp"
#include "i2a/core/error.hpp"
#include "i2a/trainer/collect.hpp"

namespace i2a::trainer {

controller::LanguageEncoder& encoder_for(const CommandInputs& inputs, std::size_t dim,
                                         std::unique_ptr<controller::LanguageEncoder>& fallback) {
    if (inputs.encoder != nullptr) return *inputs.encoder;
    fallback = std::make_unique<controller::HashingEncoder>(dim);
    return *fallback;
}

std::unique_ptr<Annotator> make_annotator(const std::string& name, const CommandInputs& inputs,
                                          const std::vector<std::string>& default_action_names,
                                          std::size_t max_length) {
    if (name == "template") {
        return std::make_unique<TemplateAnnotator>(inputs.action_names.empty() ? default_action_names
                                                                               : inputs.action_names);
    }
    if (name == "env") {
        if (inputs.judge == nullptr) {
            throw ConfigError("", 0, "annotator", "the env annotator needs the environment's sub-task judge");
        }
        return std::make_unique<EnvAnnotator>(*inputs.judge, max_length);
    }
    throw ConfigError("", 0, "annotator", "unknown annotator '" + name + "' (known: template, env)");
}

CommandStatus annotate_command(const AnnotateCommandOptions& o, const CommandInputs& inputs, std::ostream& log) {
    CommandStatus st;
    try {
        ReplayStore store = ReplayStore::load(o.replay, o.capacity);
        std::unique_ptr<controller::LanguageEncoder> own;
        controller::LanguageEncoder& enc = encoder_for(inputs, store.dims().embed_dim, own);
        std::vector<std::string> names;
        if (inputs.environment != nullptr) names = inputs.environment->info().actions.names;
        const auto annotator = make_annotator(o.annotator, inputs, names, o.annotate.max_length);
        const AnnotateStats s = annotate(store, *annotator, enc, o.annotate);
        const std::string out = o.output.empty() ? o.replay : o.output;
        store.save(out);
        log << "annotate: " << annotator->name() << " annotator, " << s.tracks << " tracks (" << s.steps
            << " steps): " << s.segments << " segments labelled, " << s.declined << " declined, " << s.labelled_steps
            << " steps labelled; wrote " << out << '\n';
    } catch (const std::exception& e) {
        st.status = 1;
        st.error = e.what();
        log << "annotate: error: " << st.error << '\n';
    }
    return st;
}

namespace {

void print_eval(const char* label, const EvalResult& r, std::ostream& log) {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "eval %s: %zu/%zu instructions followed (%.1f%%); condition reached %zu, stop fired %zu; %zu starts "
                  "skipped (instruction not applicable)\n",
                  label, r.successes, r.trials, 100.0 * r.accuracy(), r.completed, r.stopped, r.skipped_starts);
    log << line;
    for (const auto& p : r.per_subtask) {
        if (p.trials == 0) continue;
        std::snprintf(line, sizeof(line), "  %-24s %zu/%zu\n", p.name.c_str(), p.successes, p.trials);
        log << line;
    }
}

void print_score(const TaskScore& ts, double seconds, std::ostream& log) {
    char line[320];
    std::snprintf(line, sizeof(line),
                  "eval task score: %zu episodes of %llu steps per row, seeds %llu..%llu, planner period %llu steps\n",
                  ts.seeds.size(), static_cast<unsigned long long>(ts.options.horizon),
                  static_cast<unsigned long long>(ts.seeds.front()), static_cast<unsigned long long>(ts.seeds.back()),
                  static_cast<unsigned long long>(ts.options.planner_period));
    log << line;
    for (const ScoreRow* r : {&ts.planner_controller, &ts.controller_only, &ts.planner_only}) {
        std::snprintf(line, sizeof(line), "  %-20s score %.2f (soups served %.2f, shaped score %.2f)\n",
                      r->name.c_str(), r->score, r->figure("soups_served"), r->figure("shaped_score"));
        log << line;
    }
    log << "eval: task score in " << seconds << " s\n";
}

}  // namespace

EvalCommandResult eval_command(const EvalCommandOptions& o, const CommandInputs& inputs, std::ostream& log) {
    EvalCommandResult res;
    try {
        if (inputs.environment == nullptr || inputs.judge == nullptr) {
            throw ConfigError("", 0, "environment", "evaluation needs an environment and its sub-task judge");
        }
        const bool from_file = o.preset == "auto";
        auto hp = model_for(from_file ? "tiny" : o.preset, inputs.environment->info(), o.eval.image_channels,
                            o.cnn_depth, o.embed_dim);
        if (from_file) hp = controller::model_sizes_in(o.weights, hp);
        std::unique_ptr<controller::LanguageEncoder> own;
        controller::LanguageEncoder& enc = encoder_for(inputs, static_cast<std::size_t>(hp.embed_dim), own);
        const auto t0 = std::chrono::steady_clock::now();
        res.result = evaluate_instructions(*inputs.environment, *inputs.judge, o.weights, hp, enc, o.eval);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        print_eval("controller", res.result, log);
        EvalOptions random = o.eval;
        random.random_policy = true;
        print_eval("random policy (reference)",
                   evaluate_instructions(*inputs.environment, *inputs.judge, o.weights, hp, enc, random), log);
        log << "eval: " << o.eval.instructions << " trials in " << s << " s\n";
        if (o.score.episodes == 0) {
            log << "eval: task score skipped (0 episodes asked for)\n";
        } else if (!inputs.score.available()) {
            log << "eval: no task score: environment '" << inputs.environment->kind()
                << "' offers no planner and scripted actor to score with\n";
        } else {
            ScoreOptions so = o.score;
            so.greedy = o.eval.greedy;
            so.temperature = o.eval.temperature;
            so.stop_threshold = o.eval.stop_threshold;
            so.image_channels = o.eval.image_channels;
            const auto t1 = std::chrono::steady_clock::now();
            res.score = score_task(inputs.score, o.weights, hp, enc, so);
            print_score(*res.score, std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), log);
        }
    } catch (const std::exception& e) {
        res.status = 1;
        res.error = e.what();
        log << "eval: error: " << res.error << '\n';
    }
    return res;
}

}  // namespace i2a::trainer
