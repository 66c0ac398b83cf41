// Integration: fleet_sim (a Cyclone DDS application with no i2a code) run as its own process and
// controlled by i2a's agent runtime: an AgentGroup of i2a::agent agents, each pairing the fleet's
// scripted controller with an in-process planner gateway whose replay planner says "dock". Once per
// vendor on the agents' side; the simulator's partition is set on every topic of the agents' QoS.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "fleet_harness.hpp"
#include "i2a/agent/agent.hpp"
#include "i2a/dds_app/fleet_controller.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "reference_run.hpp"

namespace {

using namespace std::chrono_literals;
using fleet_test::SimProcess;

i2a::agent::AgentConfig robot_agent(const std::string& id, const std::string& vendor, std::int32_t domain,
                                    const std::string& partition, const std::vector<std::string>& fleet) {
    i2a::agent::AgentConfig c;
    c.id = id;
    c.transport.vendor = vendor;
    c.transport.domain_id = domain;
    c.transport.participant_name = "fleet-agent-" + id;
    for (auto kind : {i2a::mw::MessageKind::Observation, i2a::mw::MessageKind::Action, i2a::mw::MessageKind::Instruction,
                      i2a::mw::MessageKind::StopEvent, i2a::mw::MessageKind::Status}) {
        i2a::mw::QosProfile q = c.qos.for_topic(kind);
        q.partitions = {partition};
        c.qos.topics[kind] = q;
    }
    c.answer_final_observation = true;  // fleet_sim's lock-step waits for an answer to every observation
    // Offline: a robot waits for "dock" before its first move, as the reference run has it, so the
    // episode takes exactly the reference's steps.
    c.planning = i2a::agent::PlanningMode::Offline;
    c.controller.kind = i2a::agent::ControllerSpec::Kind::Scripted;
    c.controller.make_scripted = [] { return i2a::dds_app::make_fleet_controller(); };
    i2a::planner::GatewayConfig g;
    g.planner.agent_id = id;
    g.planner.kind = i2a::planner::PlannerKind::Replay;
    g.planner.replay.entries = {{"dock", std::nullopt, std::nullopt, ""}};
    g.planner.replay.loop = true;  // a docked robot is told "dock" again: offline, it waits for a word
    g.agents = fleet;
    c.gateway = g;
    c.make_planner = [g] { return std::make_unique<i2a::planner::ReplayPlanner>(g.planner); };
    return c;
}

class FleetSimUnderTheRuntime : public ::testing::TestWithParam<std::string> {};

TEST_P(FleetSimUnderTheRuntime, AgentsOfTheRuntimeDockEveryRobot) {
    const std::string vendor = GetParam();
    const std::vector<std::string> robots = {"r0", "r1", "r2"};
    // Domain 232 is this test's alone; the partition (named after the test and its vendor) keeps the two
    // vendors' runs apart when they overlap.
    const std::int32_t domain = 232;
    const std::string partition = fleet_test::unique_name("p");
    constexpr std::uint64_t horizon = 60, seed = 5;
    // The agents first; the simulator starts once it has matched all three agents' observation
    // readers and action writers (--controllers 3), so that no first observation goes unheard.
    std::vector<i2a::agent::AgentConfig> configs;
    for (const auto& r : robots) configs.push_back(robot_agent(r, vendor, domain, partition, robots));
    i2a::agent::AgentGroup group(std::move(configs));
    group.start();
    SimProcess sim({"--agents", "r0,r1,r2", "--domain", std::to_string(domain), "--partition", partition, "--episodes",
                    "1", "--horizon", std::to_string(horizon), "--seed", std::to_string(seed), "--controllers", "3",
                    "--deadline-ms", "10000", "--json"});
    const auto code = sim.exit_code(120s);
    group.stop();
    ASSERT_TRUE(code) << "fleet_sim did not finish:\n" << sim.output();
    ASSERT_EQ(*code, 0) << sim.output();

    const auto s = sim.summary();
    const auto ref = fleet_test::reference_run(robots, 1, horizon, seed);
    ASSERT_TRUE(s.is_object()) << sim.output();
    EXPECT_EQ(s["solved"], 1u) << sim.output();
    EXPECT_EQ(s["docked"], robots.size()) << sim.output();
    EXPECT_EQ(s["missed"], 0u) << sim.output();
    EXPECT_EQ(s["refused"], 0u) << sim.output();
    EXPECT_EQ(s["episode_steps"].get<std::vector<std::uint64_t>>(), ref.episode_steps) << sim.output();
    std::cout << "[" << vendor << "] " << s.dump() << "\n";
    const std::vector<i2a::agent::AgentMetrics> metrics = group.metrics();
    // A robot that docks before the last step says so by a stop event; the episode's last
    // observation (done) is not acted on, so the robot that docks last may end without one.
    std::uint64_t stops = 0;
    for (const auto& m : metrics) stops += m.stop_events;
    EXPECT_GE(stops, 1u) << "no controller said it was done";
    ASSERT_EQ(metrics.size(), robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const i2a::agent::AgentMetrics& m = metrics[i];
        EXPECT_EQ(m.id, robots[i]);
        EXPECT_GE(m.instructions, 1u) << m.id << ": the planner's \"dock\" reached the controller";
        EXPECT_EQ(m.refused_instructions, 0u) << m.id;
        EXPECT_GT(m.steps, 0u) << m.id;
    }
}

INSTANTIATE_TEST_SUITE_P(Vendors, FleetSimUnderTheRuntime, ::testing::ValuesIn(i2a::mw::compiled_vendors()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

}  // namespace
