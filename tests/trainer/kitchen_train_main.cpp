// A program (not a test): trains the kitchen controller with the library's train() and evaluates it, or
// evaluates given weights, or measures the scripted controller on the evaluation's trials (what is achievable).
//   i2a_kitchen_train train OUT_DIR [key=value ...]     (keys: TrainCommandOptions fields, listed in usage())
//   i2a_kitchen_train eval WEIGHTS [preset=auto] [held_out=1] [n=200] [tolerance=2] [max_steps=40]
//   i2a_kitchen_train scripted [held_out=1] [n=200] [tolerance=2] [max_steps=40]
//   i2a_kitchen_train stats REPLAY_FILE                 (labels per sub-task and the cloned actions' entropy)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <map>
#include <string>

#include "i2a/kitchen/controller.hpp"
#include "i2a/kitchen/training.hpp"
#include "i2a/trainer/train_command.hpp"

namespace {

using namespace i2a;

std::map<std::string, std::string> keys(int argc, char** argv, int from) {
    std::map<std::string, std::string> m;
    for (int i = from; i < argc; ++i) {
        const std::string a = argv[i];
        const auto eq = a.find('=');
        if (eq == std::string::npos) {
            std::cerr << "argument '" << a << "' is not key=value\n";
            std::exit(2);
        }
        m[a.substr(0, eq)] = a.substr(eq + 1);
    }
    return m;
}

struct Keys {
    std::map<std::string, std::string> m;
    double num(const std::string& k, double def) {
        const auto it = m.find(k);
        if (it == m.end()) return def;
        char* end = nullptr;
        const double v = std::strtod(it->second.c_str(), &end);
        if (end == it->second.c_str() || *end != '\0') {
            std::cerr << "key " << k << ": '" << it->second << "' is not a number\n";
            std::exit(2);
        }
        m.erase(it);
        return v;
    }
    std::string str(const std::string& k, const std::string& def) {
        const auto it = m.find(k);
        if (it == m.end()) return def;
        const std::string v = it->second;
        m.erase(it);
        return v;
    }
    void done() {
        for (const auto& [k, v] : m) {
            std::cerr << "unknown key " << k << "\n";
            std::exit(2);
        }
    }
};

void eval_options(Keys& k, trainer::EvalOptions& e) {
    e.held_out = k.num("held_out", 1) != 0;
    e.instructions = static_cast<std::size_t>(k.num("n", 200));
    e.tolerance = static_cast<std::size_t>(k.num("tolerance", static_cast<double>(e.tolerance)));
    e.max_steps = static_cast<std::size_t>(k.num("max_steps", static_cast<double>(e.max_steps)));
    e.stop_threshold = static_cast<float>(k.num("stop_threshold", e.stop_threshold));
    e.greedy = k.num("greedy", 1) != 0;
}

// The evaluation's trials (evaluate_instructions: phrasing trial % items, seed + trial) with the scripted
// controller as chef 0 and a partner that stays: how many are achievable at all.
int scripted(Keys& k) {
    trainer::EvalOptions e;
    eval_options(k, e);
    k.done();
    kitchen::KitchenTraining kt = kitchen::make_kitchen_training();
    const auto vocab = kt.judge->vocabulary();
    std::vector<std::pair<std::size_t, std::string>> items;
    for (std::size_t v = 0; v < vocab.size(); ++v) {
        for (const auto& p : e.held_out ? vocab[v].held_out : vocab[v].phrasings) items.emplace_back(v, p);
    }
    std::vector<std::size_t> ok(vocab.size()), n(vocab.size()), done(vocab.size());
    std::size_t total = 0;
    std::uint64_t next_seed = e.seed;
    for (std::size_t trial = 0; trial < e.instructions; ++trial) {
        const auto& [v, text] = items[trial % items.size()];
        kitchen::KitchenControllerConfig cc;
        cc.seed = trial;
        kitchen::KitchenController c(cc);
        if (!c.set_instruction(text).empty()) return 1;
        msg::Observation o;
        for (;;) {
            kt.environment->reset(next_seed++);
            kt.environment->observe(0, o);
            trainer::Step first;
            first.text = o.text_state;
            if (kt.judge->applicable(first, vocab[v].id)) break;
        }
        std::vector<trainer::Step> steps;
        std::size_t completion = SIZE_MAX, stop = SIZE_MAX;
        for (std::size_t t = 0; t < e.max_steps; ++t) {
            kt.environment->observe(0, o);
            trainer::Step s;
            s.text = o.text_state;
            steps.push_back(std::move(s));
            if (completion == SIZE_MAX && kt.judge->completes(steps.data(), steps.size(), vocab[v].id)) completion = t;
            const auto d = c.step(o);
            if (d.stopped && stop == SIZE_MAX) stop = t;
            if (stop != SIZE_MAX && (completion != SIZE_MAX || t >= stop + e.tolerance)) break;
            if (kt.environment->done()) break;
            kt.environment->step_moves({static_cast<kitchen::Move>(d.discrete), kitchen::Move::Stay});
        }
        ++n[v];
        done[v] += completion != SIZE_MAX;
        const bool success = completion != SIZE_MAX && stop != SIZE_MAX &&
                             (stop > completion ? stop - completion : completion - stop) <= e.tolerance;
        ok[v] += success;
        total += success;
    }
    std::printf("scripted controller: %zu/%zu (%.1f%%)\n", total, e.instructions, 100.0 * total / e.instructions);
    for (std::size_t v = 0; v < vocab.size(); ++v) {
        std::printf("  %-22s %zu/%zu followed, %zu completed\n", vocab[v].name.c_str(), ok[v], n[v], done[v]);
    }
    return 0;
}

// Label statistics of a replay store: per sub-task, segments and steps, and the entropy of the recorded actions
// on the step before completion (the action that completed it) and on the other cloned steps.
int store_stats(const std::string& path) {
    const trainer::ReplayStore store = trainer::ReplayStore::load(path, 1u << 20);
    const auto vocab = kitchen::training_vocabulary();
    struct Acc {
        std::size_t segments = 0, steps = 0;
        std::vector<double> last = std::vector<double>(6), rest = std::vector<double>(6);
    };
    std::vector<Acc> acc(vocab.size());
    std::size_t steps = 0, labelled = 0;
    auto entropy = [](const std::vector<double>& c) {
        double n = 0, h = 0;
        for (double x : c) n += x;
        for (double x : c) h -= x > 0 ? x / n * std::log(x / n) : 0.0;
        return h;
    };
    for (const auto& e : store.episodes()) {
        for (const auto& t : e.tracks) {
            for (std::size_t i = 0; i < t.steps.size(); ++i) {
                const auto& s = t.steps[i];
                ++steps;
                if (!s.labelled || s.subtask < 0) continue;
                ++labelled;
                Acc& a = acc[static_cast<std::size_t>(s.subtask)];
                ++a.steps;
                if (s.complete) {
                    ++a.segments;
                    continue;
                }
                const bool before_end = i + 1 < t.steps.size() && t.steps[i + 1].complete;
                (before_end ? a.last : a.rest)[static_cast<std::size_t>(s.discrete)] += 1;
            }
        }
    }
    std::printf("%zu episodes, %zu steps, %zu labelled; uniform action entropy %.3f\n", store.size(), steps, labelled,
                std::log(6.0));
    std::printf("%-22s %8s %8s %14s %14s\n", "sub-task", "segments", "steps", "H(a) last", "H(a) others");
    for (std::size_t v = 0; v < vocab.size(); ++v) {
        std::printf("%-22s %8zu %8zu %14.3f %14.3f\n", vocab[v].name.c_str(), acc[v].segments, acc[v].steps,
                    entropy(acc[v].last), entropy(acc[v].rest));
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "stats" && argc == 3) return store_stats(argv[2]);
    if (mode == "scripted") {
        Keys k{keys(argc, argv, 2)};
        return scripted(k);
    }
    if ((mode != "train" && mode != "eval") || argc < 3) {
        std::cerr << "usage: i2a_kitchen_train train OUT_DIR [key=value ...] | eval WEIGHTS [key=value ...] | "
                     "scripted [key=value ...]\n";
        return 2;
    }
    kitchen::KitchenTraining kt = kitchen::make_kitchen_training();
    const trainer::CommandInputs in = kt.inputs();
    Keys k{keys(argc, argv, 3)};
    if (mode == "eval") {
        trainer::EvalCommandOptions e;
        e.weights = argv[2];
        e.preset = k.str("preset", "auto");
        eval_options(k, e.eval);
        k.done();
        return trainer::eval_command(e, in, std::cout).ok() ? 0 : 1;
    }
    trainer::TrainCommandOptions o;
    o.out_dir = argv[2];
    o.preset = k.str("preset", "tiny");
    o.seed = static_cast<std::uint64_t>(k.num("seed", 1));
    o.rounds = static_cast<std::size_t>(k.num("rounds", 40));
    o.prefill_episodes = static_cast<std::size_t>(k.num("prefill_episodes", 16));
    o.episodes_per_round = static_cast<std::size_t>(k.num("episodes_per_round", 4));
    o.updates_per_round = static_cast<std::size_t>(k.num("updates_per_round", 50));
    o.annotate.share = k.num("share", o.annotate.share);
    o.annotate.placement = trainer::parse_placement(k.str("placement", "events"));
    o.config.batch = static_cast<std::size_t>(k.num("batch", 16));
    o.config.sequence = static_cast<std::size_t>(k.num("sequence", 32));
    o.config.imagine_starts = static_cast<std::size_t>(k.num("imagine_starts", 256));
    o.config.bc_scale = k.num("bc_scale", 1.0);
    o.config.bc_last_step = k.num("bc_last_step", 0) != 0;
    o.annotate.max_length = static_cast<std::size_t>(k.num("max_length", 20));
    o.config.stop_scale = k.num("stop_scale", 1.0);
    o.config.balance_labels = k.num("balance_labels", 0.0);
    o.config.actor_scale = k.num("actor_scale", 1.0);
    o.config.learning_rate = k.num("learning_rate", o.config.learning_rate);
    o.collect.temperature = static_cast<float>(k.num("temperature", 1.0));
    o.collect.max_steps = static_cast<std::size_t>(k.num("collect_max_steps", 1000));
    o.collect.instructed_share = k.num("instructed_share", 0.0);
    o.collect.instruction_steps = static_cast<std::size_t>(k.num("instruction_steps", 20));
    o.evaluate_every = static_cast<std::size_t>(k.num("evaluate_every", 0));
    o.max_minutes = k.num("max_minutes", 0.0);
    o.log_every = static_cast<std::size_t>(k.num("log_every", 50));
    o.resume = k.num("resume", 1) != 0;
    eval_options(k, o.eval);
    k.done();
    const trainer::TrainReport r = trainer::train(o, in, std::cout);
    if (!r.ok()) return 1;
    if (r.eval) {
        for (const auto& s : r.eval->per_subtask) std::printf("  %-22s %zu/%zu\n", s.name.c_str(), s.successes, s.trials);
    }
    return 0;
}
