// Integration: record -> annotate -> train -> eval through the real `i2a` binary on a kitchen scenario run over
// DDS (the run and its recorder on Cyclone DDS, the replay's recorder on Fast DDS), `i2a replay` recorded back,
// `i2a train --resume` continuing the same run, and every command refusing a malformed or mismatched input
// (wrong version, wrong dimensions, truncated file, bad YAML, bad flags, another encoder) with an error naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "i2a/controller/weights.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/trainer/replay.hpp"
#include "i2a_test/cli_checks.hpp"
#include "i2a_test/cli_process.hpp"
#include "i2a_test/temp_dir.hpp"

namespace i2a::trainer {
namespace {

using test_support::CliProcess;
using test_support::exit_code;
using test_support::report;
using Json = nlohmann::json;
using namespace std::chrono_literals;

const std::string cli = I2A_CLI;

void require_vendors() {
    for (const char* v : {"fastdds", "cyclonedds"}) {
        if (!mw::has_vendor(v)) {
            if (std::getenv("CI") != nullptr) FAIL() << "CI must build " << v;
            GTEST_SKIP() << v << " not compiled in";
        }
    }
}

// Domains 220..232, which the runtime's tests (10..219) do not use; the agent ids are this test's own too.
int domain_for(const std::string& tag) { return static_cast<int>(220 + std::hash<std::string>{}(tag) % 13); }

// Two learned (untrained) chefs; the replay planner gives each one instruction, stopped by the step timer after
// 3 steps, so the run records a few labelled steps and a completion, and leaves most steps for annotation. The run
// takes a few milliseconds, less than discovery: `observers: 1` makes its environment wait until the recorder says
// its readers have matched the run's writers.
std::string scenario(const test_support::TempDir& dir, int domain) {
    dir.write("instr.yaml", "instructions:\n  - pick up an onion\n");
    return dir.write(
        "kitchen.yaml",
        "transport: {vendor: cyclonedds, domain: " + std::to_string(domain) +
            "}\n"
            "environment: {kind: kitchen, params: {layout: cramped_room}}\n"
            "run: {mode: lockstep, episodes: 1, horizon: 30, seed: 3, observers: 1}\n"
            "controller: {preset: tiny, observation: {dim: 61}, actions: {discrete: 6}, stop_threshold: 1.0}\n"
            "agents:\n"
            "  - {id: chef_0, planner: {kind: replay, file: instr.yaml}, stop: {max_steps: 3}}\n"
            "  - {id: chef_1, planner: {kind: replay, file: instr.yaml}, stop: {max_steps: 3}}\n");
}

bool wait_for_text(CliProcess& p, const std::string& text, std::chrono::seconds timeout = 60s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (p.log().find(text) != std::string::npos) return true;
        std::this_thread::sleep_for(20ms);
    }
    return false;
}

Json run_json(const std::string& args, const test_support::TempDir& dir, const std::string& stem, int want = 0) {
    CliProcess p(cli, args, dir.path(), stem);
    const int code = exit_code(p, stem, 300s);
    EXPECT_EQ(code, want) << args << "\n" << p.describe(stem) << p.out();
    return code == 0 ? report(p, stem) : Json::object();
}

// The stderr of a command expected to fail with `want` (non-zero).
std::string fails(const std::string& args, const test_support::TempDir& dir, const std::string& stem) {
    CliProcess p(cli, args, dir.path(), stem);
    const int code = exit_code(p, stem, 120s);
    EXPECT_NE(code, 0) << args << "\n" << p.out();
    return p.log();
}

// Random weights of the kitchen's sizes (the tiny preset, 61 features, 6 actions), the hashing identity.
std::string random_weights(const test_support::TempDir& dir, const std::string& name, int obs_dim = 61) {
    controller::HyperParams hp = controller::hparams_preset("tiny");
    hp.obs_dim = obs_dim;
    hp.discrete_actions = 6;
    controller::Weights w = controller::Weights::random(hp, 5);
    controller::set_encoder_identity(w, controller::hashing_encoder_identity(static_cast<std::size_t>(hp.embed_dim)));
    const std::string path = (dir.path() / name).string();
    w.save(path);
    return path;
}

std::string bytes_of(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

TEST(TrainingCli, RecordAnnotateTrainEvalFromTheCommandLine) {
    require_vendors();
    test_support::TempDir dir("training_cli");
    const std::string sc = scenario(dir, domain_for("pipeline"));
    const std::string rec = (dir.path() / "rec.i2ar").string();

    // record (the record_replay_tests record across vendors too).
    CliProcess recorder(cli, "record " + sc + " -o " + rec + " --episodes 1 --timeout 240", dir.path(),
                        "record");
    ASSERT_TRUE(wait_for_text(recorder, "[record] recording")) << recorder.describe("record");
    CliProcess run(cli, "run " + sc + " --quiet --json", dir.path(), "run");
    ASSERT_EQ(exit_code(run, "run", 240s), 0) << run.describe("run");
    ASSERT_EQ(exit_code(recorder, "record", 240s), 0) << recorder.describe("record");
    const Json r = report(recorder, "record");
    EXPECT_EQ(r.at("ended_by"), "episodes") << r.dump();
    EXPECT_EQ(r.at("episodes"), 1) << r.dump();
    EXPECT_EQ(r.at("steps"), 62) << r.dump();                     // two chefs, steps 0..30
    EXPECT_GE(r.at("labelled_steps").get<int>(), 2) << r.dump();  // the instruction in force
    EXPECT_GE(r.at("complete_steps").get<int>(), 1) << r.dump();  // a timer stop after 3 steps
    const ReplayStore recorded = ReplayStore::load(rec);
    ASSERT_EQ(recorded.size(), 1u);
    EXPECT_EQ(recorded.dims().obs_dim, 61u);
    EXPECT_EQ(recorded.dims().discrete_actions, 6u);
    bool said = false;
    for (const auto& t : recorded.episodes()[0].tracks) {
        for (const auto& s : t.steps) said = said || s.instruction == "pick up an onion";
    }
    EXPECT_TRUE(said);
    {
        // The same run without its recorder waits for it, then fails naming the key.
        std::string text = bytes_of(sc);
        const std::string key = "observers: 1}";
        ASSERT_NE(text.find(key), std::string::npos);
        text.replace(text.find(key), key.size(), "observers: 1, start_timeout: 3s}");
        CliProcess alone(cli, "run " + dir.write("alone.yaml", text) + " --quiet", dir.path(), "run_alone");
        EXPECT_NE(exit_code(alone, "run_alone", 60s), 0);
        EXPECT_NE(alone.out().find("error: run.observers: 1 observer(s) expected, 0 ready within 3 s"), std::string::npos)
            << alone.describe("run_alone") << alone.out();
    }

    // replay, recorded back by a second recorder.
    const std::string again = (dir.path() / "again.i2ar").string();
    CliProcess rec2(cli, "record " + sc + " -o " + again + " --vendor fastdds --episodes 1 --timeout 120",
                    dir.path(), "record2");
    ASSERT_TRUE(wait_for_text(rec2, "[record] recording")) << rec2.describe("record2");
    const Json p = run_json("replay " + rec + " " + sc + " --rate 2 --wait 30", dir, "replay");
    EXPECT_EQ(p.value("observations", 0), 62) << p.dump();
    ASSERT_EQ(exit_code(rec2, "record2", 120s), 0) << rec2.describe("record2");
    const ReplayStore back = ReplayStore::load(again);
    ASSERT_EQ(back.size(), 1u);
    EXPECT_EQ(back.total_steps(), recorded.total_steps());
    EXPECT_EQ(back.labelled_steps(), recorded.labelled_steps());

    // annotate: the template annotator labels segments of the unlabelled steps; the env annotator runs too.
    const std::string ann = (dir.path() / "ann.i2ar").string();
    CliProcess a(cli, "annotate " + rec + " --env " + sc + " --annotator template -o " + ann, dir.path(), "annotate");
    ASSERT_EQ(exit_code(a, "annotate"), 0) << a.describe("annotate");
    EXPECT_GT(ReplayStore::load(ann).labelled_steps(), recorded.labelled_steps()) << a.log();
    CliProcess ae(cli, "annotate " + rec + " --env " + sc + " --annotator env --placement events -o " + ann + "2",
                  dir.path(), "annotate_env");
    ASSERT_EQ(exit_code(ae, "annotate_env"), 0) << ae.describe("annotate_env");

    // train a few updates, then resume: the same run continues.
    std::string weights = random_weights(dir, "random.safetensors");
    CliProcess probe(cli, "train --help", dir.path(), "train_help");
    ASSERT_EQ(exit_code(probe, "train --help"), 0);
    if (probe.out().find("--resume") != std::string::npos) {
        const std::string common = " --env kitchen -o " + (dir.path() / "tr").string() +
                                   " --updates 2 --prefill 2 --episodes 1 --batch 2 --sequence 8 --imagine-starts 8 "
                                   "--max-steps 40 --eval-trials 4 --no-png";
        // From the recorded and annotated store: its episode, then one collected in the round.
        CliProcess t1p(cli, "train --rounds 1 --replay " + ann + common, dir.path(), "train1");
        ASSERT_EQ(exit_code(t1p, "train1", 300s), 0) << t1p.describe("train1");
        const Json t1 = report(t1p, "train1");
        EXPECT_EQ(t1.value("rounds", 0), 1) << t1.dump();
        EXPECT_EQ(t1.value("updates", 0), 2) << t1.dump();
        EXPECT_EQ(t1.value("episodes", 0), 2) << t1.dump();
        EXPECT_NE(t1p.log().find("starting from " + ann + ": 1 episodes"), std::string::npos) << t1p.log();
        CliProcess t2p(cli, "train --resume --rounds 2" + common, dir.path(), "train2");
        ASSERT_EQ(exit_code(t2p, "train2", 300s), 0) << t2p.describe("train2");
        const Json t2 = report(t2p, "train2");
        EXPECT_EQ(t2.value("rounds", 0), 2) << t2.dump();
        EXPECT_EQ(t2.value("updates", 0), 4) << t2.dump();
        EXPECT_NE(t2p.log().find("resumed"), std::string::npos) << t2p.log();
        EXPECT_NE(t2p.log().find("at round 1, update 2"), std::string::npos) << t2p.log();
        std::ifstream csv(dir.path() / "tr" / "losses.csv");
        std::size_t rows = 0;
        for (std::string line; std::getline(csv, line);) ++rows;
        EXPECT_EQ(rows, 5u);  // the header and the 4 updates of both calls
        weights = (dir.path() / "tr" / "controller.safetensors").string();
    } else {
        // Built without libtorch: it says so.
        const std::string log = fails("train --env kitchen", dir, "train_none");
        EXPECT_NE(log.find("built without the trainer"), std::string::npos) << log;
    }

    // eval, on the held-out phrasings and on a list of our own.
    const Json e = run_json("eval " + weights + " --env kitchen --trials 6 --json", dir, "eval");
    EXPECT_EQ(e.value("n_instructions", 0), 6) << e.dump();
    ASSERT_TRUE(e.contains("instruction_accuracy") && e.at("instruction_accuracy").is_number()) << e.dump();
    ASSERT_TRUE(e.contains("per_entry") && e.at("per_entry").is_object()) << e.dump();
    EXPECT_FALSE(e.at("per_entry").empty());
    const std::string list = dir.write("mine.yaml",
                                       "- {text: 'grab me an onion please', task: pickup_onion}\n"
                                       "- text: 'bring the soup to the window'\n  task: serve_soup\n");
    const Json m =
        run_json("eval " + weights + " --env kitchen --trials 4 --json --instructions " + list, dir, "eval_list");
    EXPECT_EQ(m.value("n_instructions", 0), 4) << m.dump();
    ASSERT_TRUE(m.contains("per_entry")) << m.dump();
    std::set<std::string> entries;
    for (const auto& [k, v] : m.at("per_entry").items()) entries.insert(k);
    EXPECT_EQ(entries, (std::set<std::string>{"pickup_onion", "serve_soup"})) << m.dump();
}

TEST(TrainingCli, EachCommandRejectsMalformedOrMismatchedInputNamingIt) {
    test_support::TempDir dir("training_cli_bad");
    // A good kitchen store to break: one short episode of two chefs.
    ReplayDims d;
    d.obs_dim = 61;
    d.discrete_actions = 6;
    d.embed_dim = 384;
    ReplayStore store(d, 8);
    Episode ep;
    for (std::uint32_t a = 0; a < 2; ++a) {
        Track t;
        t.agent = a;
        for (int k = 0; k < 3; ++k) {
            Step s;
            s.features.assign(61, 0.0f);
            s.discrete = 4;
            s.first = k == 0;
            s.last = k == 2;
            t.steps.push_back(s);
        }
        ep.tracks.push_back(t);
    }
    store.add(ep);
    const std::string good = (dir.path() / "good.i2ar").string();
    store.save(good);
    const std::string bytes = bytes_of(good);
    std::string v9 = bytes;
    v9[8] = 9;
    const std::string wrong_version = dir.write("v9.i2ar", v9);
    const std::string truncated = dir.write("cut.i2ar", bytes.substr(0, bytes.size() - 10));
    ReplayDims other = d;
    other.obs_dim = 4;
    ReplayStore small(other, 8);
    const std::string wrong_dims = (dir.path() / "dims.i2ar").string();
    small.save(wrong_dims);

    // The positive path on the same command and environment first.
    {
        CliProcess ok(cli, "annotate " + good + " --env kitchen --annotator template -o " + good + ".out", dir.path(),
                      "ok");
        ASSERT_EQ(exit_code(ok, "annotate"), 0) << ok.describe("annotate");
    }
    std::string log = fails("annotate " + wrong_version + " --env kitchen", dir, "a_version");
    EXPECT_NE(log.find(wrong_version + ": offset 12: format version 9 is not supported"), std::string::npos) << log;
    log = fails("annotate " + truncated + " --env kitchen", dir, "a_cut");
    EXPECT_NE(log.find(truncated + ": offset"), std::string::npos) << log;
    EXPECT_NE(log.find("truncated"), std::string::npos) << log;
    log = fails("annotate " + wrong_dims + " --env kitchen", dir, "a_dims");
    EXPECT_NE(log.find(wrong_dims + ": 'header': the store has obs_dim 4"), std::string::npos) << log;
    EXPECT_NE(log.find("kitchen (--env kitchen) has obs_dim 61"), std::string::npos) << log;
    log = fails("annotate " + good + " --env kitchen --share 2", dir, "a_flag");
    EXPECT_NE(log.find("--share"), std::string::npos) << log;
    log = fails("annotate " + good + " --env kitchen --annotator gpt", dir, "a_annotator");
    EXPECT_NE(log.find("unknown annotator 'gpt'"), std::string::npos) << log;

    // replay and record.
    const std::string sc = scenario(dir, domain_for("bad"));
    log = fails("replay " + truncated + " " + sc + " --wait 0", dir, "r_cut");
    EXPECT_NE(log.find(truncated + ": offset"), std::string::npos) << log;
    log = fails("record " + sc + " -o " + good + " --timeout 1", dir, "rec_exists");
    EXPECT_NE(log.find(good + ": 'out': the file exists"), std::string::npos) << log;
    log = fails("replay " + good + " " + sc + " --rate -1", dir, "r_rate");
    EXPECT_NE(log.find("--rate"), std::string::npos) << log;

    // eval: weights of other sizes, a truncated weights file, another encoder, bad instruction lists, bad flags.
    const std::string w = random_weights(dir, "w.safetensors");
    {
        CliProcess ok(cli, "eval " + w + " --env kitchen --trials 2 --json", dir.path(), "e_ok");
        ASSERT_EQ(exit_code(ok, "eval"), 0) << ok.describe("eval");
    }
    const std::string w4 = random_weights(dir, "w4.safetensors", 4);
    log = fails("eval " + w4 + " --env kitchen --trials 2", dir, "e_dims");
    EXPECT_NE(log.find(w4), std::string::npos) << log;
    EXPECT_NE(log.find("obs_dim"), std::string::npos) << log;
    const std::string wb = bytes_of(w);
    const std::string wcut = dir.write("wcut.safetensors", wb.substr(0, wb.size() / 2));
    log = fails("eval " + wcut + " --env kitchen --trials 2", dir, "e_cut");
    EXPECT_NE(log.find(wcut), std::string::npos) << log;
    log = fails("eval " + w +
                    " --env kitchen --trials 2 --encoder openai --encoder-url http://127.0.0.1:9/v1 "
                    "--encoder-model mini",
                dir, "e_encoder");
    EXPECT_NE(log.find("trained with encoder hashing/i2a-hashing-v1"), std::string::npos) << log;
    EXPECT_NE(log.find("the kind differs"), std::string::npos) << log;
    struct BadList {
        const char* yaml;
        const char* says;
    };
    for (const BadList& b :
         {BadList{"- {text: 'get an onion', task: fly}\n", ":1: '[0].task': unknown task 'fly'"},
          BadList{"- {text: 'get an onion', task: pickup_onion}\n- {text: x}\n", ":2: '[1].task': missing"},
          BadList{"- {text: 'get an onion', task: pickup_onion, colour: red}\n", "unknown key"},
          BadList{"text: hello\n", "expected a list of {text, task} entries"}, BadList{"- [unclosed\n", "bad.yaml"}}) {
        const std::string f = dir.write("bad.yaml", b.yaml);
        log = fails("eval " + w + " --env kitchen --trials 2 --instructions " + f, dir, "e_list");
        EXPECT_NE(log.find(f), std::string::npos) << b.yaml << log;
        EXPECT_NE(log.find(b.says), std::string::npos) << b.yaml << log;
    }
    {
        CliProcess bad(cli, "eval " + w + " --env kitchen --trials 0", dir.path(), "e_flag");
        EXPECT_EQ(exit_code(bad, "e_flag"), 2) << "a flag error is a configuration error";
        EXPECT_NE(bad.log().find("--trials"), std::string::npos) << bad.log();
    }
    log = fails("eval " + w + " --env nowhere", dir, "e_env");
    EXPECT_NE(log.find("'--env': 'nowhere' is neither a scenario file nor an environment kind"), std::string::npos)
        << log;

    // train: a bad flag, and a resumed run whose store was cut.
    log = fails("train --env kitchen --batch 0", dir, "t_flag");
    EXPECT_NE(log.find("--batch"), std::string::npos) << log;
    CliProcess probe(cli, "train --help", dir.path(), "train_help");
    ASSERT_EQ(exit_code(probe, "train --help"), 0);
    if (probe.out().find("--resume") != std::string::npos) {
        const std::string out = (dir.path() / "tr").string();
        const std::string common = " --env kitchen -o " + out +
                                   " --updates 1 --prefill 1 --episodes 1 --batch 2 --sequence 8 --imagine-starts 8 "
                                   "--max-steps 20 --no-eval --no-png";
        (void)run_json("train --rounds 1" + common, dir, "t1");
        const std::string replay = out + "/replay.i2ar";
        const std::string rb = bytes_of(replay);
        std::ofstream(replay, std::ios::binary | std::ios::trunc) << rb.substr(0, rb.size() - 5);
        log = fails("train --resume --rounds 2" + common, dir, "t_cut");
        EXPECT_NE(log.find(replay + ": offset"), std::string::npos) << log;
        const std::string fresh = " --env kitchen -o " + (dir.path() / "tr2").string() + " --updates 1 --no-eval";
        log = fails("train --replay " + wrong_dims + fresh, dir, "t_dims");
        EXPECT_NE(log.find(wrong_dims + ": header: obs_dim is 4 but the store expects 61"), std::string::npos) << log;
        log = fails("train --replay " + truncated + fresh, dir, "t_replay_cut");
        EXPECT_NE(log.find(truncated + ": offset"), std::string::npos) << log;
    }
}

}  // namespace
}  // namespace i2a::trainer
