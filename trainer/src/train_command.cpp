// The training rounds: collect with the exported weights, annotate, update, export, checkpoint, evaluate.
#include "i2a/trainer/train_command.hpp"

#include <chrono>
#include <ctime>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "i2a/core/error.hpp"

namespace i2a::trainer {

namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// CPU seconds of this process: on a shared machine wall time includes what the scheduler gave to others.
double cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

LossHistory read_history(const std::string& path) {
    LossHistory h;
    std::ifstream in(path);
    if (!in) return h;
    std::string line;
    if (!std::getline(in, line)) return h;
    std::stringstream head(line);
    std::string cell;
    std::getline(head, cell, ',');  // "update"
    while (std::getline(head, cell, ',')) h.names.push_back(cell);
    std::size_t row = 1;
    while (std::getline(in, line)) {
        ++row;
        std::stringstream ss(line);
        std::getline(ss, cell, ',');
        std::vector<double> v;
        while (std::getline(ss, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
        if (v.size() != h.names.size()) {
            throw Error(path + ":" + std::to_string(row) + ": " + std::to_string(v.size()) + " values, the header has " +
                        std::to_string(h.names.size()));
        }
        h.rows.push_back(std::move(v));
    }
    return h;
}

void write_progress(const std::string& path, std::size_t rounds, std::uint64_t next_seed) {
    std::ofstream out(path + ".tmp", std::ios::trunc);
    out << nlohmann::json{{"rounds", rounds}, {"next_seed", next_seed}}.dump(2) << '\n';
    out.close();
    if (!out) throw Error(path + ": write failed");
    std::filesystem::rename(path + ".tmp", path);
}

std::string progress_line(std::size_t round, std::uint64_t step, const LossTerms& t, double ms, double cpu_ms) {
    char buf[512];
    auto g = [&t](const char* k) {
        const auto it = t.find(k);
        return it == t.end() ? 0.0 : it->second;
    };
    std::snprintf(buf, sizeof(buf),
                  "round %zu update %llu: recon %.3f reward %.3f cont %.3f kl %.3f (dyn %.3f rep %.3f) bc %.3f stop "
                  "%.4f actor %.4f value %.3f return %.3f | %.1f ms/update (cpu %.1f ms)\n",
                  round, static_cast<unsigned long long>(step), g("recon"), g("reward"), g("cont"), g("kl"), g("dyn"),
                  g("rep"), g("bc"), g("stop"), g("actor"), g("value"), g("return"), ms, cpu_ms);
    return buf;
}

}  // namespace

TrainReport train(const TrainCommandOptions& o, const CommandInputs& inputs, std::ostream& log, Collector* collector) {
    TrainReport rep;
    const auto t_start = Clock::now();
    try {
        if (inputs.environment == nullptr) {
            throw ConfigError("", 0, "environment", "training needs an environment to collect from");
        }
        agent::Environment& env = *inputs.environment;
        const agent::EnvironmentInfo info = env.info();
        const auto hp = model_for(o.preset, info, o.collect.image_channels, o.cnn_depth, o.embed_dim);
        std::unique_ptr<controller::LanguageEncoder> own;
        controller::LanguageEncoder& enc = encoder_for(inputs, static_cast<std::size_t>(hp.embed_dim), own);
        const auto annotator = make_annotator(o.annotator, inputs, info.actions.names, o.annotate.max_length);
        CollectOptions copt = o.collect;
        if (copt.instructed_share > 0.0) {
            if (copt.instructions.empty() && inputs.judge != nullptr) {
                for (const Subtask& t : inputs.judge->vocabulary()) {
                    copt.instructions.insert(copt.instructions.end(), t.phrasings.begin(), t.phrasings.end());
                }
            }
            if (copt.encoder == nullptr) copt.encoder = &enc;
        }
        InProcessCollector in_process(env, copt);
        Collector& col = collector != nullptr ? *collector : in_process;

        std::error_code ec;
        std::filesystem::create_directories(o.out_dir, ec);
        if (ec) throw Error(o.out_dir + ": cannot create the output directory: " + ec.message());
        const std::string weights = o.out_dir + "/controller.safetensors", ckpt = o.out_dir + "/checkpoint",
                          replay = o.out_dir + "/replay.i2ar", csv = o.out_dir + "/losses.csv",
                          progress = o.out_dir + "/progress.json";
        rep.weights = weights;
        Trainer trainer(hp, o.config, o.seed);
        const ReplayDims dims = replay_dims(info, o.collect.image_channels, static_cast<std::uint32_t>(hp.embed_dim));
        ReplayStore store(dims, o.capacity);
        std::size_t round = 0;
        std::uint64_t next_seed = o.seed * 1000003ull;
        if (o.resume && std::filesystem::exists(progress)) {
            trainer.load_checkpoint(ckpt);
            store = ReplayStore::load(replay, o.capacity, &dims);
            std::ifstream in(progress);
            const auto j = nlohmann::json::parse(in);
            round = j.at("rounds").get<std::size_t>();
            next_seed = j.at("next_seed").get<std::uint64_t>();
            rep.history = read_history(csv);
            log << "train: resumed " << o.out_dir << " at round " << round << ", update " << trainer.step() << ", "
                << store.size() << " episodes"
                << (o.initial_replay.empty() ? "" : " (its own store, not " + o.initial_replay + ")") << "\n";
        } else if (!o.initial_replay.empty()) {
            store = ReplayStore::load(o.initial_replay, o.capacity, &dims);
            log << "train: starting from " << o.initial_replay << ": " << store.size() << " episodes, "
                << store.labelled_steps() << "/" << store.total_steps() << " steps labelled\n";
        }
        log << "train: preset " << o.preset << " (deter " << hp.deter << ", hidden " << hp.hidden << ", classes "
            << hp.classes << "), obs " << hp.obs_dim << ", actions " << hp.discrete_actions << "+"
            << hp.continuous_actions << ", encoder " << controller::to_string(enc.identity()) << ", batch "
            << o.config.batch << "x" << o.config.sequence << ", horizon " << o.config.horizon << "\n";
        trainer.export_weights(weights, enc.identity());
        for (; round < o.rounds; ++round) {
            auto t = Clock::now();
            const std::size_t n = store.size() == 0 ? o.prefill_episodes : o.episodes_per_round;
            std::vector<Episode> eps;
            const CollectStats cs = col.collect(weights, hp, n, next_seed, eps);
            next_seed += n;
            for (auto& e : eps) store.add(std::move(e));
            const AnnotateStats as = annotate(store, *annotator, enc, [&] {
                AnnotateOptions a = o.annotate;
                a.seed = o.annotate.seed + round * 7919;
                return a;
            }());
            rep.collect_seconds += since(t);
            log << "round " << round + 1 << ": collected " << cs.episodes << " episodes (" << cs.steps
                << " steps, mean return " << cs.mean_return
                << (cs.instructions > 0 ? ", " + std::to_string(cs.instructions) + " instructions given" : std::string())
                << ") in " << cs.seconds << " s; annotated "
                << as.segments << " segments (" << as.labelled_steps << " steps); store " << store.size()
                << " episodes, " << store.labelled_steps() << "/" << store.total_steps() << " steps labelled\n";
            t = Clock::now();
            for (std::size_t u = 0; u < o.updates_per_round; ++u) {
                const auto tu = Clock::now();
                const double cu = cpu_seconds();
                const LossTerms terms = trainer.update(store);
                rep.train_cpu_seconds += cpu_seconds() - cu;
                rep.history.add(terms);
                if (o.log_every > 0 && (trainer.step() % o.log_every == 0 || u + 1 == o.updates_per_round)) {
                    log << progress_line(round + 1, trainer.step(), terms, 1e3 * since(tu), 1e3 * (cpu_seconds() - cu));
                }
            }
            rep.train_seconds += since(t);
            trainer.export_weights(weights, enc.identity());
            trainer.save_checkpoint(ckpt);
            store.save(replay);
            rep.history.write_csv(csv);
            write_progress(progress, round + 1, next_seed);
            rep.rounds = round + 1;
            const bool last = round + 1 == o.rounds || (o.max_minutes > 0 && since(t_start) > 60.0 * o.max_minutes);
            if (inputs.judge != nullptr && ((o.evaluate_every > 0 && (round + 1) % o.evaluate_every == 0) ||
                                            (last && o.evaluate_at_end))) {
                t = Clock::now();
                rep.eval = evaluate_instructions(env, *inputs.judge, weights, hp, enc, o.eval);
                rep.eval_seconds += since(t);
                char line[160];
                std::snprintf(line, sizeof(line), "round %zu: eval %zu/%zu held-out instructions followed (%.1f%%)\n",
                              round + 1, rep.eval->successes, rep.eval->trials, 100.0 * rep.eval->accuracy());
                log << line;
            }
            if (last) {
                ++round;
                break;
            }
        }
        rep.rounds = round;
        if (o.curves_png && !rep.history.rows.empty()) write_loss_curves_png(rep.history, o.out_dir + "/losses.png");
        rep.updates = trainer.step();
        rep.episodes = store.size();
    } catch (const std::exception& e) {
        rep.status = 1;
        rep.error = e.what();
        log << "train: error: " << rep.error << '\n';
    }
    rep.seconds = since(t_start);
    log << "train: " << rep.rounds << " rounds, " << rep.updates << " updates in " << rep.seconds << " s (collect "
        << rep.collect_seconds << " s, train " << rep.train_seconds << " s (cpu " << rep.train_cpu_seconds
        << " s), eval " << rep.eval_seconds << " s)\n";
    return rep;
}

}  // namespace i2a::trainer
