// Integration: the `i2a` command line as separate processes on one scenario file and a domain of
// the test's own (run once per vendor, I2A_TEST_VENDOR): `i2a run` solves the four-agent
// coop_switches puzzle and prints every metric as JSON; an agent process killed mid-episode is
// lost to the environment (its heartbeats stop) while the other agent finishes the episode; an
// agent process started again mid-episode takes the instruction in force from its remote gateway;
// and a run split into five processes (the environment, two agents on different vendors, two planner
// gateways) solves the puzzle and ends every process by itself.
#include <csignal>
#include <nlohmann/json.hpp>
#include <regex>
#include <tuple>
#include <vector>

#include "i2a_test/cli_checks.hpp"
#include "i2a_test/cli_process.hpp"
#include "test_support.hpp"

namespace i2a::agent::testing {
namespace {

using test_support::CliProcess;
using Json = nlohmann::json;

using test_support::exit_code;
using test_support::report;
using test_support::progress_steps;

bool is_number(const Json& j, const char* key) { return j.contains(key) && j.at(key).is_number(); }

const std::string cli = I2A_CLI;

TEST(CoopSwitchesRun, FourAgentsSolveThePuzzleAndTheJsonHasEveryMetric) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("coop_run");
    CliProcess run(cli,
                   std::string("run ") + I2A_COOP_FOUR_AGENTS + " --json --vendor " + vendor() + " --domain " +
                       std::to_string(test_domain()),
                   dir.path(), "run");
    ASSERT_EQ(exit_code(run, "i2a run"), 0) << run.describe("i2a run");
    const Json j = report(run, "i2a run");
    EXPECT_NE(run.log().find("[run] "), std::string::npos) << "progress goes to stderr\n" << run.log();

    ASSERT_TRUE(j.contains("agents") && j.at("agents").is_array()) << j.dump(2);
    const Json& agents = j.at("agents");
    ASSERT_EQ(agents.size(), 4u) << j.dump(2);
    std::uint64_t sent = 0;
    std::uint64_t received = 0;
    for (std::size_t i = 0; i < agents.size(); ++i) {
        const Json& a = agents.at(i);
        SCOPED_TRACE(a.dump());
        EXPECT_EQ(a.at("id"), "a" + std::to_string(i));
        EXPECT_GT(a.at("steps").get<std::uint64_t>(), 0u);
        EXPECT_GT(a.at("steps_per_s").get<double>(), 0.0);
        ASSERT_TRUE(a.contains("planner_latency_ms"));
        EXPECT_TRUE(is_number(a.at("planner_latency_ms"), "mean"));
        EXPECT_TRUE(is_number(a.at("planner_latency_ms"), "p95"));
        EXPECT_GT(a.at("planner_latency_ms").at("count").get<std::uint64_t>(), 0u);
        EXPECT_TRUE(is_number(a, "staleness_mean"));
        EXPECT_TRUE(is_number(a, "blocking_steps"));
        EXPECT_GT(a.at("instructions").get<std::uint64_t>(), 0u);
        EXPECT_TRUE(is_number(a, "chat_sent"));
        EXPECT_TRUE(is_number(a, "chat_received"));
        EXPECT_TRUE(is_number(a, "missed_steps"));
        sent += a.value("chat_sent", 0u);
        received += a.value("chat_received", 0u);
    }
    // Decentralised chat: every agent claims a switch, and every claim reaches the others.
    EXPECT_GE(sent, 4u);
    EXPECT_GE(received, sent);
    ASSERT_TRUE(j.contains("env")) << j.dump(2);
    const Json& env = j.at("env");
    EXPECT_EQ(env.at("kind"), "coop_switches");
    EXPECT_EQ(env.at("solved").get<double>(), 1.0) << env.dump(2);
    EXPECT_EQ(env.at("score").get<double>(), 1.0) << env.dump(2);
    EXPECT_EQ(env.at("episodes").get<std::uint64_t>(), 1u);
    EXPECT_EQ(env.at("steps_to_solve").get<double>(), static_cast<double>(env.at("steps").get<std::uint64_t>()));
    EXPECT_EQ(j.at("ok"), true);
}

TEST(CoopSwitchesRun, BadParamsAreErrorsNamingTheFileLineAndKey) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("coop_bad");
    const std::string two =
        "agents:\n  - {id: a0, controller: {kind: scripted}, planner: {kind: environment}}\n"
        "  - {id: a1, controller: {kind: scripted}, planner: {kind: environment}}\n";
    const struct {
        const char* yaml;
        std::string agents;
        const char* error;
    } cases[] = {
        {"environment: {kind: coop_switches, params: {patiense: 3}}\n", two,
         "bad.yaml:2: 'environment.params.patiense': unknown key (expected one of: horizon, wait_steps, hold_steps, "
         "patience, sidestep_after, planner_wait_steps, max_message_chars)"},
        {"environment: {kind: coop_switches}\n",
         "agents:\n  - {id: a0, controller: {kind: scripted}, planner: {kind: environment}}\n",
         "bad.yaml:2: 'environment.params': coop_switches takes 2 to 32 agents; the scenario names 1"},
        {"environment:\n  kind: coop_switches\n  params:\n    patience: -1\n", two,
         "bad.yaml:5: 'environment.params.patience': value -1 is out of range [0, 1000000]"},
        {"environment: {kind: coop_switches}\n",
         "agents:\n  - {id: a0, controller: {kind: scripted}, planner: {kind: environment, params: {role: cook}}}\n"
         "  - {id: a1, controller: {kind: scripted}, planner: {kind: environment}}\n",
         "'agents.a0.planner.params.role': the coop_switches planner takes no params of its own"},
    };
    for (const auto& c : cases) {
        const std::string file = dir.write("bad.yaml", transport_yaml() + c.yaml + c.agents);
        const bench::CapturedRun r = bench::run_captured(cli + " run " + file + " --quiet");
        EXPECT_EQ(r.code, 2) << r.out;
        EXPECT_NE(r.out.find(c.error), std::string::npos) << r.out;
    }
}

// Two point-world agents with scripted controllers and a replay planner in their own processes.
std::string point_scenario(const TempDir& dir, std::uint64_t horizon) {
    dir.write("goal.yaml", "loop: true\ninstructions: [go to the goal]\n");
    return dir.write("scenario.yaml",
                     transport_yaml() +
                         "environment: {kind: point}\n"
                         "run: {mode: lockstep, control_period: 10ms, deadline: 500ms, horizon: " +
                         std::to_string(horizon) +
                         "}\n"
                         "agents:\n"
                         "  - {id: a0, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n"
                         "  - {id: a1, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n");
}

TEST(SplitRun, AKilledAgentProcessIsLostAndTheOtherAgentFinishesTheEpisode) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("split_kill");
    const std::uint64_t horizon = 600;  // at least 6 s at the 10 ms shortest step
    const std::string scenario = point_scenario(dir, horizon);
    CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env");
    CliProcess a0(cli, "agent " + scenario + " --agent a0 --json", dir.path(), "a0");
    CliProcess a1(cli, "agent " + scenario + " --agent a1 --json", dir.path(), "a1");
    // The episode is under way (the environment steps only once both agents are heard), and far
    // from its end, when a1 dies without a word.
    ASSERT_TRUE(eventually([&] { return progress_steps(env.log()) > 0; }, 60s)) << env.describe("env");
    const std::uint64_t killed_at = progress_steps(env.log());
    ASSERT_LT(killed_at, horizon / 2) << env.describe("env");
    ASSERT_EQ(::kill(a1.pid(), SIGKILL), 0);
    EXPECT_EQ(exit_code(a1, "a1"), 128 + SIGKILL);

    ASSERT_EQ(exit_code(env, "env"), 0) << env.describe("env") << a0.describe("a0");
    ASSERT_EQ(exit_code(a0, "a0"), 0) << "the environment's end ends the agent process\n" << a0.describe("a0");
    const std::string env_log = env.log();
    EXPECT_NE(env_log.find("agent 'a1' lost: nothing heard for"), std::string::npos) << env_log;
    EXPECT_EQ(env_log.find("agent 'a0' lost"), std::string::npos) << env_log;
    const Json e = report(env, "env");
    ASSERT_TRUE(e.contains("env")) << e.dump(2);
    EXPECT_EQ(e.at("env").at("episodes"), 1u);
    EXPECT_EQ(e.at("env").at("steps").get<std::uint64_t>(), horizon);
    EXPECT_EQ(e.at("env").at("lost"), Json::array({0, 1})) << e.dump(2);
    // a1 missed the steps until the lease ran out, and no more: once lost it is not waited for.
    const std::uint64_t missed = e.at("env").at("missed_steps").at(1).get<std::uint64_t>();
    EXPECT_GE(missed, 1u);
    EXPECT_LT(missed, horizon - killed_at) << e.dump(2);
    const Json r0 = report(a0, "a0");
    ASSERT_EQ(r0.at("agents").size(), 1u) << r0.dump(2);
    EXPECT_EQ(r0.at("agents").at(0).at("steps").get<std::uint64_t>(), horizon) << "a0 acted on every step";
    EXPECT_GE(r0.at("agents").at(0).at("instructions").get<std::uint64_t>(), 1u);
}

TEST(SplitRun, AnAgentProcessThatJoinsLateGetsTheInstructionInForceFromTheRemoteGateway) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("split_late");
    const std::uint64_t horizon = 800;  // at least 8 s at the 10 ms shortest step
    // One instruction only: whatever a0 acts on after it joins again comes from the gateway's history.
    dir.write("once.yaml", "instructions: [go to the goal]\n");
    dir.write("goal.yaml", "loop: true\ninstructions: [go to the goal]\n");
    const std::string scenario = dir.write(
        "scenario.yaml", transport_yaml() +
                             "environment: {kind: point}\n"
                             "run: {mode: lockstep, control_period: 10ms, deadline: 500ms, horizon: " +
                             std::to_string(horizon) +
                             "}\n"
                             "agents:\n"
                             "  - {id: a0, controller: {kind: scripted}, planner: {kind: replay, file: once.yaml},"
                             " gateway: remote}\n"
                             "  - {id: a1, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n");
    CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env");
    CliProcess planner(cli, "planner " + scenario + " --agent a0", dir.path(), "planner");
    CliProcess a1(cli, "agent " + scenario + " --agent a1", dir.path(), "a1");
    std::string in_force;
    {
        CliProcess first(cli, "agent " + scenario + " --agent a0 --verbose --json", dir.path(), "a0_first");
        static const std::regex taken(R"(a0: step [0-9]+: instruction #1 \(epoch ([0-9]+)\) in force)");
        std::smatch m;
        ASSERT_TRUE(eventually(
            [&] {
                const std::string log = first.log();
                if (!std::regex_search(log, m, taken)) return false;
                in_force = m[1].str();
                return true;
            },
            60s))
            << first.describe("a0 (first)") << planner.describe("planner");
        ASSERT_EQ(::kill(first.pid(), SIGKILL), 0);
        EXPECT_EQ(exit_code(first, "a0 (first)"), 128 + SIGKILL);
    }
    ASSERT_LT(progress_steps(env.log()), horizon / 2) << "the episode must outlast the restart\n"
                                                      << env.describe("env");
    CliProcess late(cli, "agent " + scenario + " --agent a0 --verbose --json", dir.path(), "a0_late");
    ASSERT_EQ(exit_code(env, "env"), 0) << env.describe("env") << late.describe("a0 (late)");
    EXPECT_EQ(exit_code(late, "a0 (late)"), 0) << late.describe("a0 (late)");
    EXPECT_EQ(exit_code(a1, "a1"), 0) << a1.describe("a1");
    EXPECT_EQ(exit_code(planner, "planner", 30s), 0) << planner.describe("planner");

    // The late process took the same instruction (same epoch, same id) that the gateway issued once.
    EXPECT_NE(late.log().find("instruction #1 (epoch " + in_force + ") in force"), std::string::npos)
        << late.describe("a0 (late)");
    const std::string plan_log = planner.log();
    EXPECT_NE(plan_log.find("epoch " + in_force), std::string::npos) << plan_log;
    EXPECT_NE(plan_log.find("\"instructions_issued\":1,"), std::string::npos) << plan_log;
    const Json r = report(late, "a0 (late)");
    ASSERT_EQ(r.at("agents").size(), 1u) << r.dump(2);
    EXPECT_EQ(r.at("agents").at(0).at("instructions").get<std::uint64_t>(), 1u) << r.dump(2);
    EXPECT_GT(r.at("agents").at(0).at("steps").get<std::uint64_t>(), 0u) << r.dump(2);
}

TEST(SplitRun, FiveProcessesOnTwoVendorsSolveThePuzzleAndAllEndWithTheEnvironment) {
    I2A_REQUIRE_VENDOR();
    for (const char* v : {"fastdds", "cyclonedds"}) {
        if (!mw::has_vendor(v)) {
            if (std::getenv("CI") != nullptr) FAIL() << "CI must build " << v;
            GTEST_SKIP() << v << " not compiled in";
        }
    }
    TempDir dir("split_five");
    // The agents wait for each instruction (offline planning), so the planners may join the run
    // after it started. The environment starts once it hears the agents, whatever the planners'
    // gateways know of each other: chat is transient-local, so a claim written before the other
    // gateway was discovered still reaches it (measured: across vendors that can take longer than
    // a whole 72-step episode at full speed), and the horizon leaves the discovery time to do so.
    const std::string scenario =
        dir.write("scenario.yaml",
                  transport_yaml() +
                      "environment: {kind: coop_switches}\n"
                      "run: {mode: lockstep, seed: 1002, deadline: 2s, horizon: 400, control_period: 20ms}\n"
                      "agents:\n"
                      "  - {id: a0, vendor: fastdds, controller: {kind: scripted}, planner: {kind: environment},"
                      " gateway: remote, planning: offline}\n"
                      "  - {id: a1, vendor: cyclonedds, controller: {kind: scripted}, planner: {kind: environment},"
                      " gateway: remote, planning: offline}\n"
                      "chat: {mode: decentralised, room: switches}\n"
                      "qos:\n  topics:\n    chat: {durability: transient_local}\n");
    CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env");
    CliProcess a0(cli, "agent " + scenario + " --agent a0 --json", dir.path(), "a0");
    CliProcess a1(cli, "agent " + scenario + " --agent a1 --json", dir.path(), "a1");
    CliProcess p0(cli, "planner " + scenario + " --agent a0 --vendor fastdds", dir.path(), "p0");
    CliProcess p1(cli, "planner " + scenario + " --agent a1 --vendor cyclonedds", dir.path(), "p1");
    const auto all = [&] {
        return env.describe("env") + a0.describe("a0") + a1.describe("a1") + p0.describe("p0") + p1.describe("p1");
    };
    ASSERT_EQ(exit_code(env, "env"), 0) << all();
    EXPECT_EQ(exit_code(a0, "a0"), 0) << a0.describe("a0");
    EXPECT_EQ(exit_code(a1, "a1"), 0) << a1.describe("a1");
    // The planners end by themselves when the environment says the run is over.
    EXPECT_EQ(exit_code(p0, "p0", 30s), 0) << p0.describe("p0");
    EXPECT_EQ(exit_code(p1, "p1", 30s), 0) << p1.describe("p1");

    const Json e = report(env, "env");
    ASSERT_TRUE(e.contains("env")) << e.dump(2) << env.describe("env");
    EXPECT_EQ(e.at("env").at("solved").get<double>(), 1.0) << e.dump(2) << env.describe("env");
    EXPECT_EQ(e.at("env").at("lost"), Json::array({0, 0})) << e.dump(2);
    for (CliProcess* a : {&a0, &a1}) {
        const Json r = report(*a, "agent");
        ASSERT_EQ(r.at("agents").size(), 1u) << r.dump(2);
        EXPECT_GE(r.at("agents").at(0).at("instructions").get<std::uint64_t>(), 2u) << r.dump(2);
    }
    std::vector<Json> metrics;  // of p0, p1
    for (const auto& [p, id, v] : {std::tuple<CliProcess*, const char*, const char*>{&p0, "a0", "fastdds"},
                                   std::tuple<CliProcess*, const char*, const char*>{&p1, "a1", "cyclonedds"}}) {
        const std::string log = p->log();
        EXPECT_NE(log.find(std::string("environment planner for agent '") + id + "' on " + v), std::string::npos)
            << log;
        EXPECT_NE(log.find("the environment ended the run"), std::string::npos) << log;
        const std::string tag = std::string(id) + ": metrics ";
        const std::size_t at = log.find(tag);
        ASSERT_NE(at, std::string::npos) << log;
        metrics.push_back(Json::parse(log.substr(at + tag.size(), log.find('\n', at) - at - tag.size())));
        EXPECT_GE(metrics.back().at("chat_sent").get<std::uint64_t>(), 1u) << id << ": " << metrics.back().dump();
    }
    // a0's claim reached a1 across the two vendors: a1's claim is final only once it knows a0's,
    // so the puzzle is not solved without it. a1's claim is not needed by a0 (the first agent's
    // claim is final at once), and the run may end before it has crossed the vendors' discovery.
    EXPECT_GE(metrics.at(1).at("chat_received").get<std::uint64_t>(), 1u) << "a1: " << metrics.at(1).dump();
}

}  // namespace
}  // namespace i2a::agent::testing
