// Reliability, once per vendor (I2A_TEST_VENDOR), real `i2a` processes over real DDS and real HTTP
// on loopback: an `openai` planner driving the point world through an endpoint that goes through
// every fault; a planner gateway and an environment killed (SIGKILL) mid-episode and started
// again; the link between two hosts (network namespaces joined by a veth pair) cut for a few
// seconds. Killing an agent process is covered by tests/agent (SplitRun.*).
#include <csignal>
#include <nlohmann/json.hpp>
#include <set>

#include "fault_server.hpp"
#include "faults_support.hpp"
#include "i2a_test/namespace_pair.hpp"

namespace i2a::faults::testing {
namespace {

using Json = nlohmann::json;
const std::string cli = I2A_CLI;

std::string transport(int slot) {
    return "transport: {vendor: " + vendor() + ", domain: " + std::to_string(domain(slot)) + "}\n";
}

TEST(OpenAiRun, TheAgentActsThroughEveryEndpointFaultAndRecovers) {
    I2A_REQUIRE_VENDOR();
    FaultServerOptions so;
    so.slow_delay = 400ms;
    FaultServer server(so);
    TempDir dir("faults_openai");
    const std::string scenario =
        dir.write("scenario.yaml", transport(0) +
                                       "environment: {kind: point}\n"
                                       "run: {mode: lockstep, control_period: 20ms, deadline: 2s, horizon: 1000000}\n"
                                       "agents:\n"
                                       "  - id: a0\n"
                                       "    controller: {kind: scripted}\n"
                                       "    planner:\n"
                                       "      kind: openai\n"
                                       "      base_url: " +
                                       server.base_url() +
                                       "\n"
                                       "      model: fault-model\n"
                                       "      timeout: 1s\n"
                                       "      frames: 1\n"
                                       "      instruction_mode: {kind: fixed_cadence, every: 16}\n"
                                       "      budget: {min_period: 100ms}\n"
                                       "      retry: {max_retries: 1, initial_backoff: 50ms, max_backoff: 200ms}\n");
    StatusWatch status(domain(0));
    CliProcess run(cli, "run " + scenario + " --json --verbose", dir.path(), "run");
    ASSERT_TRUE(eventually([&] { return status.counter("a0", "instructions") >= 1; }, 60s)) << run.describe("run");
    ASSERT_GE(server.requests_in(Fault::Ok), 1u);

    const Fault faults[] = {Fault::Slow,    Fault::Hang,      Fault::ServerError, Fault::RateLimited,
                            Fault::Garbage, Fault::Truncated, Fault::Refusal,     Fault::Reset};
    for (Fault f : faults) {
        SCOPED_TRACE(to_string(f));
        const std::int64_t failures = status.counter("a0", "planner_failures");
        const std::int64_t step = status.step("a0");
        ASSERT_GE(failures, 0) << "the heartbeat carries the planner's failures";
        server.set(f);
        if (f == Fault::Slow) {
            // Slow is not a failure: a reply accepted, then the next request.
            ASSERT_TRUE(server.wait_for(f, 2, 30s)) << run.describe("run");
            EXPECT_EQ(status.counter("a0", "planner_failures"), failures);
        } else {
            ASSERT_TRUE(server.wait_for(f, 1, 30s)) << run.describe("run");
            ASSERT_TRUE(eventually([&] { return status.counter("a0", "planner_failures") > failures; }))
                << "not counted in i2a/status\n"
                << run.describe("run");
        }
        // The agent acts throughout: its steps go on at control rate under the instruction in force.
        ASSERT_TRUE(eventually([&] { return status.step("a0") >= step + 25; })) << run.describe("run");
    }
    // Recovery: the endpoint answers again, new drafts come in and instructions keep being issued.
    const std::size_t ok_before = server.requests_in(Fault::Ok);
    const std::int64_t instructions = status.counter("a0", "instructions");
    server.set(Fault::Ok);
    ASSERT_TRUE(server.wait_for(Fault::Ok, ok_before + 3, 30s)) << run.describe("run");
    ASSERT_TRUE(eventually([&] { return status.counter("a0", "instructions") >= instructions + 2; }));
    // Once calls begun under the last fault have ended, no failure is added.
    const std::int64_t failures = status.fresh_counter("a0", "planner_failures");
    ASSERT_TRUE(server.wait_for(Fault::Ok, server.requests_in(Fault::Ok) + 3, 30s)) << run.describe("run");
    EXPECT_EQ(status.fresh_counter("a0", "planner_failures"), failures) << "no failure once the endpoint is ok";

    EXPECT_EQ(run.terminate(30s), 130) << run.describe("run");
    const Json r = report(run, "run");
    ASSERT_EQ(r.at("agents").size(), 1u) << r.dump(2);
    const Json& a = r.at("agents").at(0);
    EXPECT_EQ(a.at("missed_steps").get<std::uint64_t>(), 0u) << "no step waited for the planner\n" << a.dump(2);
    const Json& fails = a.at("gateway").at("planner").at("failures");
    for (const char* kind :
         {"timeout", "http_5xx", "rate_limited", "malformed_json", "truncated", "refusal", "connection"}) {
        EXPECT_GE(fails.at(kind).get<std::uint64_t>(), 1u) << kind << "\n" << a.dump(2);
    }
    EXPECT_EQ(a.at("gateway").at("planner_exceptions").get<std::uint64_t>(), 0u);
    const std::string log = run.log();
    EXPECT_NE(log.find("planner failure"), std::string::npos) << log;
}

// Two point-world agents in their own processes; a0's planner gateway is a process of its own.
std::string split_scenario(const TempDir& dir, int slot, std::uint64_t horizon, const std::string& a0_extra) {
    dir.write("goal.yaml", "loop: true\ninstructions: [go to the goal]\n");
    return dir.write("scenario.yaml",
                     transport(slot) +
                         "environment: {kind: point}\n"
                         "run: {mode: lockstep, control_period: 10ms, deadline: 500ms, horizon: " +
                         std::to_string(horizon) +
                         "}\n"
                         "agents:\n"
                         "  - {id: a0, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml," +
                         " instruction_mode: {kind: fixed_cadence, every: 20}}" + a0_extra +
                         "}\n"
                         "  - {id: a1, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n");
}

// The epochs of the instructions a0 took, from its --verbose log.
std::set<std::string> epochs_taken(const std::string& log) {
    static const std::regex taken(R"(a0: step [0-9]+: instruction #[0-9]+ \(epoch ([0-9]+)\) in force)");
    std::set<std::string> out;
    for (std::sregex_iterator it(log.begin(), log.end(), taken), end; it != end; ++it) out.insert((*it)[1].str());
    return out;
}

TEST(KilledProcess, APlannerGatewayKilledMidEpisodeLeavesTheInstructionInForceAndItsRestartTakesOver) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("faults_kill_planner");
    const std::uint64_t horizon = 1500;  // at least 15 s at the 10 ms shortest step
    const std::string scenario = split_scenario(dir, 1, horizon, ", gateway: remote");
    StatusWatch status(domain(1));
    CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env");
    CliProcess a0(cli, "agent " + scenario + " --agent a0 --json --verbose", dir.path(), "a0");
    CliProcess a1(cli, "agent " + scenario + " --agent a1 --json", dir.path(), "a1");
    std::int64_t instructions = 0;
    {
        CliProcess planner(cli, "planner " + scenario + " --agent a0", dir.path(), "planner_first");
        ASSERT_TRUE(eventually([&] { return epochs_taken(a0.log()).size() == 1; }, 60s))
            << a0.describe("a0") << planner.describe("planner");
        ASSERT_EQ(::kill(planner.pid(), SIGKILL), 0);
        EXPECT_EQ(exit_code(planner, "planner (first)"), 128 + SIGKILL);
    }
    // Without its planner a0 keeps acting under the instruction in force: its steps go on and no
    // new instruction arrives (the cadence asks every 20 steps; nobody answers). The count is
    // taken once the heartbeats are past anything the killed gateway had already written.
    const std::int64_t killed_at = status.step("a0");
    ASSERT_TRUE(eventually([&] { return status.step("a0") >= killed_at + 30; })) << a0.describe("a0");
    instructions = status.counter("a0", "instructions");
    const std::int64_t step = status.step("a0");
    ASSERT_TRUE(eventually([&] { return status.step("a0") >= step + 100; }))
        << a0.describe("a0") << env.describe("env");
    EXPECT_EQ(status.counter("a0", "instructions"), instructions);
    ASSERT_LT(progress_steps(env.log()), horizon * 2 / 3) << "the episode must outlast the restart\n"
                                                          << env.describe("env");
    // A new gateway run: its first instruction (a newer epoch) replaces the one in force at once.
    CliProcess planner(cli, "planner " + scenario + " --agent a0", dir.path(), "planner_second");
    ASSERT_TRUE(eventually([&] { return epochs_taken(a0.log()).size() == 2; }, 60s))
        << a0.describe("a0") << planner.describe("planner (second)");
    ASSERT_EQ(exit_code(env, "env", 120s), 0) << env.describe("env");
    EXPECT_EQ(exit_code(a0, "a0"), 0) << a0.describe("a0");
    EXPECT_EQ(exit_code(a1, "a1"), 0) << a1.describe("a1");
    EXPECT_EQ(exit_code(planner, "planner (second)"), 0) << "the environment's end ends it\n"
                                                         << planner.describe("planner (second)");
    const Json e = report(env, "env");
    EXPECT_EQ(e.at("env").at("steps").get<std::uint64_t>(), horizon) << e.dump(2);
    EXPECT_EQ(e.at("env").at("missed_steps"), Json::array({0, 0})) << "the controller never waited\n" << e.dump(2);
}

TEST(KilledProcess, AnEnvironmentKilledMidEpisodeLeavesTheAgentsWaitingAndItsRestartRunsTheEpisode) {
    I2A_REQUIRE_VENDOR();
    TempDir dir("faults_kill_env");
    const std::uint64_t horizon = 600;
    const std::string scenario = split_scenario(dir, 2, horizon, "");
    StatusWatch status(domain(2));
    CliProcess a0(cli, "agent " + scenario + " --agent a0 --json", dir.path(), "a0");
    CliProcess a1(cli, "agent " + scenario + " --agent a1 --json", dir.path(), "a1");
    const auto heard = [&] {
        const auto s = status.latest("a0");
        return s ? s->stamp_ns : 0;
    };
    // The step a0 stands at once the kill has settled: an observation the environment wrote just
    // before it died may still be acted on, and a heartbeat may predate that step, so the step is
    // read from the second heartbeat that follows the kill.
    const auto settled_step = [&] {
        for (int i = 0; i < 2; ++i) {
            const std::int64_t stamp = heard();
            if (!eventually([&] { return heard() > stamp; })) return std::int64_t{-1};
        }
        return status.step("a0");
    };
    std::int64_t step_at_kill = 0;
    {
        CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env_first");
        ASSERT_TRUE(eventually([&] { return status.step("a0") >= 200; }, 60s)) << env.describe("env (first)");
        ASSERT_EQ(::kill(env.pid(), SIGKILL), 0);
        EXPECT_EQ(exit_code(env, "env (first)"), 128 + SIGKILL);
        step_at_kill = settled_step();
        ASSERT_GE(step_at_kill, 200) << "a0's heartbeats stopped\n" << a0.describe("a0");
    }
    // With the environment gone the agents stay up, heartbeating, and wait: no step is taken.
    const std::int64_t stamp = heard();
    ASSERT_TRUE(eventually([&] { return heard() > stamp; })) << "a0's heartbeats stopped\n" << a0.describe("a0");
    EXPECT_FALSE(a0.wait(0ms).has_value()) << a0.describe("a0");
    EXPECT_FALSE(a1.wait(0ms).has_value()) << a1.describe("a1");
    EXPECT_EQ(status.step("a0"), step_at_kill);
    // A new environment starts the run again from step 0: the agents take its steps (lower than the
    // ones they saw) as a new run, act on every one, and end with it.
    CliProcess env(cli, "env " + scenario + " --json", dir.path(), "env_second");
    ASSERT_EQ(exit_code(env, "env (second)", 120s), 0) << env.describe("env (second)") << a0.describe("a0");
    EXPECT_EQ(exit_code(a0, "a0"), 0) << a0.describe("a0");
    EXPECT_EQ(exit_code(a1, "a1"), 0) << a1.describe("a1");
    const Json e = report(env, "env (second)");
    EXPECT_EQ(e.at("env").at("steps").get<std::uint64_t>(), horizon) << e.dump(2);
    // The first step of the new run may pass its deadline while the agents' readers match the new
    // environment's writer (seen on Fast DDS: one step each); after that every step is acted on
    // (without the restart fix the agents ignored it until the old step, hundreds of steps).
    for (int i = 0; i < 2; ++i) EXPECT_LE(e.at("env").at("missed_steps").at(i).get<std::uint64_t>(), 2u) << e.dump(2);
    const Json r0 = report(a0, "a0");
    EXPECT_GE(r0.at("agents").at(0).at("episodes").get<std::uint64_t>(), 2u) << r0.dump(2);
}

TEST(NetworkCut, TheAgentsResumeWhenTheLinkBetweenTheHostsComesBack) {
    I2A_REQUIRE_VENDOR();
    test_support::NamespacePair hosts;
    if (!hosts.made()) {
        if (std::getenv("CI") != nullptr) FAIL() << "cannot make network namespaces: " << hosts.error();
        GTEST_SKIP() << "cannot make network namespaces here (needs root): " << hosts.error();
    }
    TempDir dir("faults_netcut");
    const std::uint64_t horizon = 3000;  // at least 30 s at the 10 ms shortest step
    dir.write("goal.yaml", "loop: true\ninstructions: [go to the goal]\n");
    const std::string scenario = dir.write(
        "scenario.yaml", "transport:\n  vendor: " + vendor() + "\n  domain: " + std::to_string(domain(3)) +
                             "\n  network: {interfaces: [i2a0]}\n"
                             "environment: {kind: point}\n"
                             "run: {mode: lockstep, control_period: 10ms, deadline: 500ms, horizon: " +
                             std::to_string(horizon) +
                             ", start_timeout: 60s}\n"
                             "agents:\n"
                             "  - {id: a0, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n"
                             "  - {id: a1, controller: {kind: scripted}, planner: {kind: replay, file: goal.yaml}}\n");
    CliProcess env(hosts.in_a() + cli, "env " + scenario + " --json", dir.path(), "env");
    CliProcess agents(hosts.in_b() + cli, "agent " + scenario + " --agent a0 --agent a1 --json", dir.path(), "agents");
    ASSERT_TRUE(eventually([&] { return progress_steps(env.log()) >= 100; }, 60s))
        << env.describe("env") << agents.describe("agents");
    // The link goes down for longer than the status lease (3 s), then up again.
    ASSERT_TRUE(hosts.set_link(false));
    const std::uint64_t cut_at = progress_steps(env.log());
    std::this_thread::sleep_for(5s);  // the fault lasts this long
    ASSERT_TRUE(hosts.set_link(true));
    ASSERT_LT(progress_steps(env.log()), horizon / 2) << "the episode must outlast the cut\n" << env.describe("env");
    ASSERT_TRUE(eventually([&] { return env.log().find("agent 'a0' is back") != std::string::npos; }, 60s))
        << env.describe("env") << agents.describe("agents");
    ASSERT_EQ(exit_code(env, "env", 120s), 0) << env.describe("env");
    ASSERT_EQ(exit_code(agents, "agents"), 0) << "the environment's end reaches them\n" << agents.describe("agents");
    const std::string env_log = env.log();
    EXPECT_NE(env_log.find("agent 'a0' lost: nothing heard for"), std::string::npos) << env_log;
    const Json e = report(env, "env");
    EXPECT_EQ(e.at("env").at("steps").get<std::uint64_t>(), horizon) << e.dump(2);
    const Json r = report(agents, "agents");
    ASSERT_EQ(r.at("agents").size(), 2u) << r.dump(2);
    for (const Json& a : r.at("agents")) {
        // Each acted on the steps before the cut and, once back, on the rest of the episode.
        EXPECT_GT(a.at("steps").get<std::uint64_t>(), cut_at + 100) << a.dump(2);
    }
    for (int i = 0; i < 2; ++i) {
        EXPECT_GE(e.at("env").at("missed_steps").at(i).get<std::uint64_t>(), 1u) << "the cut cost steps\n" << e.dump(2);
        EXPECT_GE(e.at("env").at("lost").at(i).get<std::uint64_t>(), 1u) << e.dump(2);
    }
}

}  // namespace
}  // namespace i2a::faults::testing
