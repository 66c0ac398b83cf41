// Unit: the latest-value mailbox under two threads, and scenario files with every kind of mistake.
#include <gtest/gtest.h>

#include <thread>

#include "i2a/agent/environment_node.hpp"
#include "i2a/agent/mailbox.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::agent::testing {
namespace {

// A value that is torn when its words disagree.
struct Stamp {
    std::uint64_t seq = 0;
    std::array<std::uint64_t, 64> copies{};
};

TEST(Mailbox, TheConsumerSeesOnlyWholeValuesNewestFirstAndNeverGoesBack) {
    LatestValueMailbox<Stamp> box;
    EXPECT_FALSE(box.refresh());
    EXPECT_EQ(box.current().seq, 0u);
    constexpr std::uint64_t n = 200000;
    std::thread producer([&] {
        Stamp s;
        for (std::uint64_t i = 1; i <= n; ++i) {
            s.seq = i;
            s.copies.fill(i);
            box.publish(s);
        }
    });
    std::uint64_t last = 0, refreshes = 0;
    while (last < n) {
        if (!box.refresh()) continue;
        ++refreshes;
        const Stamp& s = box.current();
        for (std::uint64_t c : s.copies) ASSERT_EQ(c, s.seq) << "a torn value";
        ASSERT_GT(s.seq, last) << "an older value after a newer one";
        last = s.seq;
    }
    producer.join();
    EXPECT_EQ(last, n) << "the last value published is the one that stays";
    EXPECT_GE(refreshes, 1u);
    EXPECT_FALSE(box.refresh()) << "nothing new after the last one was taken";
}

struct Bad {
    const char* name;
    std::string yaml;
    std::string expected;  // a substring of the error, which names "scenario.yaml:<line>: '<key>'"
};

TEST(Scenario, EveryMistakeNamesTheFileTheLineAndTheKey) {
    TempDir dir;
    dir.write("r.yaml", "instructions: [go]\n");
    const std::string agent = "agents:\n  - id: a\n    controller: {kind: scripted}\n    planner: {kind: replay, file: r.yaml}\n";
    const std::string env = "environment: {kind: point}\n";
    const std::vector<Bad> cases = {
        {"unknown environment", "environment: {kind: moon}\n" + agent, ":1: 'environment.kind': unknown environment 'moon' (known: point)"},
        {"no environment", agent, "'environment': missing"},
        {"unknown section", env + agent + "runn: {}\n", ":6: 'runn': unknown section"},
        {"unknown planner kind", env + "agents:\n  - id: a\n    controller: {kind: scripted}\n    planner: {kind: gpt}\n",
         ":5: 'agents[0].planner.kind': unknown value 'gpt'"},
        {"missing weights", env + "agents:\n  - id: a\n    controller: {preset: tiny, observation: {dim: 4}, actions: "
                                  "{discrete: 5}, weights: nowhere.safetensors}\n    planner: {kind: replay, file: r.yaml}\n",
         ":4: 'agents[0].controller.weights': weights file"},
        {"wrong feature count", env + "agents:\n  - id: a\n    controller: {preset: tiny, observation: {dim: 7}, actions: "
                                      "{discrete: 5}}\n    planner: {kind: replay, file: r.yaml}\n",
         "'agents[0].controller': the controller takes 7 features; the point environment gives 4"},
        {"unknown agent key", env + "agents:\n  - id: a\n    controler: {kind: scripted}\n", ":4: 'agents[0].controler': unknown key"},
        {"unknown vendor", env + "agents:\n  - id: a\n    vendor: opendds\n    controller: {kind: scripted}\n    planner: {kind: "
                                 "replay, file: r.yaml}\n",
         ":4: 'agents[0].vendor': unknown DDS vendor 'opendds'"},
        {"run mode", env + agent + "run: {mode: turbo}\n", ":6: 'run.mode': unknown value 'turbo'"},
        {"realtime without period", env + agent + "run: {mode: realtime}\n", "'run.mode': real-time mode needs a positive control_period"},
        {"observers", env + agent + "run: {observers: -1}\n", ":6: 'run.observers'"},
        {"environment planner", env + "agents:\n  - id: a\n    controller: {kind: scripted}\n    planner: {kind: environment}\n",
         ":5: 'agents[0].planner.kind': the point environment has no planner of its own"},
        {"env param", "environment: {kind: point, params: {horizn: 5}}\n" + agent, ":1: 'environment.params.horizn': unknown key"},
        {"env step time", "environment: {kind: point, params: {step_ms: -1}}\n" + agent, ":1: 'environment.params.step_ms'"},
        {"stop", env + "agents:\n  - id: a\n    controller: {kind: scripted}\n    planner: {kind: replay, file: r.yaml}\n"
                       "    stop: {threshold: 2}\n",
         ":6: 'agents[0].stop.threshold': must be in (0, 1]"},
    };
    const EnvironmentRegistry registry = EnvironmentRegistry::builtin();
    for (const Bad& c : cases) {
        const std::string path = dir.write("scenario.yaml", c.yaml);
        try {
            (void)load_scenario(path, registry);
            ADD_FAILURE() << c.name << ": no error";
        } catch (const ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find(c.expected), std::string::npos) << c.name << ": " << e.what();
            EXPECT_NE(std::string(e.what()).find("scenario.yaml"), std::string::npos) << c.name << ": " << e.what();
        }
    }
    // And an unknown agent for `i2a agent --agent`:
    const Scenario s = load_scenario(dir.write("scenario.yaml", env + agent), registry);
    try {
        (void)s.agent("zed");
        ADD_FAILURE() << "no error for an unknown agent";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("no agent 'zed' in the scenario (agents: a)"), std::string::npos) << e.what();
    }
}

TEST(Scenario, AGoodFileIsReadWholeAndDerivedSettingsFollowTheControlPeriod) {
    TempDir dir;
    dir.write("r.yaml", "instructions: [go]\n");
    const std::string path = dir.write(
        "scenario.yaml",
        "name: two points\n"
        "environment: {kind: point, params: {horizon: 20}}\n"
        "run: {mode: realtime, control_period: 20ms, episodes: 3, seed: 5, planning: offline, observers: 2}\n"
        "controller: {preset: tiny, observation: {dim: 4}, actions: {discrete: 5}}\n"
        "agents:\n"
        "  - id: p0\n    planner: {kind: replay, file: r.yaml}\n    stop: {max_steps: 30}\n"
        "  - id: p1\n    planning: online\n    gateway: remote\n    controller: {kind: scripted}\n"
        "    planner: {kind: replay, file: r.yaml}\n"
        "chat: {mode: decentralised, room: pts}\n");
    const EnvironmentRegistry registry = EnvironmentRegistry::builtin();
    const Scenario s = load_scenario(path, registry);
    EXPECT_EQ(s.name, "two points");
    EXPECT_EQ(s.run.mode, StepMode::RealTime);
    EXPECT_EQ(s.run.episodes, 3u);
    EXPECT_EQ(s.run.observers, 2u);
    ASSERT_EQ(s.agents.size(), 2u);
    EXPECT_EQ(s.agents[0].planning, PlanningMode::Offline);
    EXPECT_EQ(s.agents[0].stop.max_steps, 30u);
    EXPECT_EQ(s.agents[1].planning, PlanningMode::Online);
    EXPECT_TRUE(s.agents[1].remote_gateway);
    EXPECT_EQ(s.agents[1].controller, ControllerSpec::Kind::Scripted);
    EXPECT_EQ(s.chat.mode, planner::ChatConfig::Mode::Decentralised);
    const AgentConfig local = agent_config(s, registry, "p0");
    EXPECT_TRUE(local.gateway.has_value());
    EXPECT_EQ(local.control_period, std::chrono::milliseconds(20));
    EXPECT_EQ(local.gateway->planner.planning, PlanningMode::Offline);
    const AgentConfig remote = agent_config(s, registry, "p1");
    EXPECT_FALSE(remote.gateway.has_value()) << "its planner runs in another process";
}

}  // namespace
}  // namespace i2a::agent::testing

namespace i2a::agent::testing {
namespace {

// The end of a run concerns the processes of that run only: another run's environment on the same
// domain ends none of them.
TEST(EnvironmentEnd, OnlyTheEnvironmentOfOnesOwnRunEndsIt) {
    msg::AgentStatus end;
    end.agent_id = environment_status_id;
    end.state = msg::AgentState::Stopped;
    end.counters = {{"agent:chef_0", 1}, {"agent:chef_1", 1}};
    EXPECT_TRUE(ends_run_of(end, {"chef_1"}));
    EXPECT_TRUE(ends_run_of(end, {"rover_0", "chef_0"}));
    EXPECT_FALSE(ends_run_of(end, {"rover_0"})) << "another run's environment";
    EXPECT_FALSE(ends_run_of(end, {"chef"})) << "a prefix is not an agent";
    msg::AgentStatus running = end;
    running.state = msg::AgentState::Running;
    EXPECT_FALSE(ends_run_of(running, {"chef_0"}));
    msg::AgentStatus agent = end;
    agent.agent_id = "chef_0";
    EXPECT_FALSE(ends_run_of(agent, {"chef_0"})) << "an agent's own Stopped is not the end of the run";
    msg::AgentStatus nameless = end;
    nameless.counters.clear();
    EXPECT_FALSE(ends_run_of(nameless, {"chef_0"}));
}

// An observer (i2a record) is ready for a run once its readers see an observation writer and as many action writers
// as the run has agents (each agent writes its own), and only for a run whose agents it names.
TEST(ObserverStatus, ReadyOnlyForItsOwnRunOnceItsReadersMatchedTheWriters) {
    msg::AgentStatus ready;
    ready.agent_id = std::string(observer_status_prefix) + "i2a-record-42";
    ready.state = msg::AgentState::Running;
    ready.counters = {{"agent:chef_0", 1}, {"agent:chef_1", 1}, {"observation_writers", 1}, {"action_writers", 2}};
    EXPECT_TRUE(observes_run_of(ready, {"chef_0", "chef_1"}, 2));
    EXPECT_TRUE(observes_run_of(ready, {"chef_0"}, 1));
    EXPECT_FALSE(observes_run_of(ready, {"rover_0"}, 1)) << "another run's recorder";
    EXPECT_FALSE(observes_run_of(ready, {"chef_0", "chef_1"}, 3)) << "one agent's action writer not matched yet";
    msg::AgentStatus early = ready;
    early.counters[2].value = 0;
    EXPECT_FALSE(observes_run_of(early, {"chef_0", "chef_1"}, 2)) << "the observation writer not matched yet";
    msg::AgentStatus unsaid = ready;
    unsaid.counters.resize(2);
    EXPECT_FALSE(observes_run_of(unsaid, {"chef_0", "chef_1"}, 0)) << "no writer counts at all";
    msg::AgentStatus agent = ready;
    agent.agent_id = "chef_0";
    EXPECT_FALSE(observes_run_of(agent, {"chef_0", "chef_1"}, 2)) << "an agent's status is not an observer's";
    msg::AgentStatus stopped = ready;
    stopped.state = msg::AgentState::Stopped;
    EXPECT_FALSE(observes_run_of(stopped, {"chef_0", "chef_1"}, 2));
}

}  // namespace
}  // namespace i2a::agent::testing
