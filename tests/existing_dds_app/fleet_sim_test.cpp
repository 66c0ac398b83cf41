// Integration: fleet_sim — a Cyclone DDS application built from idl/ with no i2a code — run as its
// own process and driven by i2a agents through i2a's middleware, with each vendor and both at once.
//
// Domains 220..229 and a partition per test and process keep these runs apart from every other
// suite and from each other.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <regex>
#include <thread>

#include "fleet_harness.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "reference_run.hpp"

namespace {

using namespace std::chrono_literals;
using fleet_test::FleetAgents;
using fleet_test::SimProcess;

constexpr std::uint64_t horizon = 60;
constexpr std::uint64_t seed = 5;

std::int32_t domain_for(const std::string& vendor, std::int32_t base) { return base + (vendor == "fastdds" ? 1 : 0); }

std::vector<std::string> sim_args(const std::vector<std::string>& robots, std::int32_t domain,
                                  const std::string& partition, std::uint64_t episodes,
                                  std::vector<std::string> extra = {}) {
    std::string ids;
    for (const auto& r : robots) ids += (ids.empty() ? "" : ",") + r;
    std::vector<std::string> a = {"--agents",    ids,
                                  "--domain",    std::to_string(domain),
                                  "--partition", partition,
                                  "--episodes",  std::to_string(episodes),
                                  "--horizon",   std::to_string(horizon),
                                  "--seed",      std::to_string(seed),
                                  "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
}

// Answers observations (one thread per participant) until the simulator exits; returns its exit code.
int drive_to_the_end(SimProcess& sim, const std::vector<FleetAgents*>& agents, std::chrono::seconds limit = 120s) {
    std::atomic<bool> done{false};
    std::vector<std::thread> threads;
    for (FleetAgents* a : agents)
        threads.emplace_back([a, &done] {
            while (!done) a->pump(20ms);
        });
    const auto code = sim.exit_code(limit);
    done = true;
    for (auto& t : threads) t.join();
    if (!code) ADD_FAILURE() << "fleet_sim did not finish within " << limit.count() << " s:\n" << sim.output();
    return code.value_or(-1);
}

void expect_reference_summary(const nlohmann::json& s, const std::vector<std::string>& robots, std::uint64_t episodes,
                              const std::string& output) {
    const auto ref = fleet_test::reference_run(robots, episodes, horizon, seed);
    ASSERT_TRUE(s.is_object()) << output;
    EXPECT_EQ(s["episodes"], episodes) << output;
    EXPECT_EQ(s["solved"], episodes) << output;
    EXPECT_EQ(s["docked"], episodes * robots.size()) << output;
    EXPECT_EQ(s["robot_episodes"], episodes * robots.size()) << output;
    EXPECT_EQ(s["missed"], 0u) << output;
    EXPECT_EQ(s["refused"], 0u) << output;
    EXPECT_FALSE(s["gave_up"].get<bool>()) << output;
    // Deterministic on both sides: over DDS the run takes exactly the steps it takes in process.
    EXPECT_EQ(s["episode_steps"].get<std::vector<std::uint64_t>>(), ref.episode_steps) << output;
    std::uint64_t steps = 0;
    for (auto n : ref.episode_steps) steps += n;
    EXPECT_EQ(s["steps"], steps) << output;
    EXPECT_NEAR(s["score"].get<double>(), ref.score, 1e-3) << output;
    EXPECT_GT(s["steps_per_s"].get<double>(), 0.0) << output;
}

class FleetSimDriven : public ::testing::TestWithParam<std::string> {};

TEST_P(FleetSimDriven, ThreeRobotsDockInEveryEpisode) {
    const std::string vendor = GetParam();
    const std::vector<std::string> robots = {"r0", "r1", "r2"};
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args(robots, domain_for(vendor, 220), partition, 10, {"--deadline-ms", "10000"}));
    FleetAgents agents(vendor, domain_for(vendor, 220), partition, robots, {});
    ASSERT_EQ(drive_to_the_end(sim, {&agents}), 0) << sim.output();

    std::cout << "[" << vendor << "] " << sim.summary().dump() << ", observation latency " << agents.mean_latency_us()
              << " us\n";
    expect_reference_summary(sim.summary(), robots, 10, sim.output());
    for (const auto& r : robots) {
        const auto& log = agents.robot(r);
        EXPECT_EQ(log.episodes, 10u) << r;
        EXPECT_EQ(log.stops, 10u) << r;
        EXPECT_EQ(log.last.episode, 9u) << r;
        EXPECT_TRUE(log.last.done) << r;
        ASSERT_EQ(log.last.features.size(), static_cast<std::size_t>(fleet::feature_count)) << r;
        EXPECT_EQ(log.last.features[fleet::Docked], 1.0f) << r << " ends on its dock";
        EXPECT_EQ(log.last.image_encoding, i2a::msg::ImageEncoding::Gray8) << r;
        EXPECT_EQ(log.last.image_data.size(), static_cast<std::size_t>(fleet::floor_width * fleet::floor_height));
        EXPECT_NE(log.last.text_state.find("robot '" + r + "' at"), std::string::npos) << log.last.text_state;
    }
}

// The simulator may observe the planner side too: with --watch it reads i2a/instruction and
// i2a/stop_event, and sees every instruction and stop event the agents publish.
TEST_P(FleetSimDriven, TheSimulatorSeesInstructionsAndStopEvents) {
    const std::string vendor = GetParam();
    const std::vector<std::string> robots = {"r0", "r1"};
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args(robots, domain_for(vendor, 228), partition, 2, {"--watch", "--deadline-ms", "10000"}));
    FleetAgents agents(vendor, domain_for(vendor, 228), partition, robots, {true, true});
    ASSERT_EQ(drive_to_the_end(sim, {&agents}), 0) << sim.output();

    const std::string out = sim.output();
    expect_reference_summary(sim.summary(), robots, 2, out);
    EXPECT_EQ(sim.summary()["instructions"], 4u) << out;
    EXPECT_EQ(sim.summary()["stop_events"], 4u) << out;
    EXPECT_NE(out.find("instruction for 'r1': #2 \"dock\" from fleet-test, issued at step 0"), std::string::npos)
        << out;
    EXPECT_NE(out.find("stop event from 'r0': instruction #2 done at step"), std::string::npos) << out;
}

// An action for a stale step, for another episode or for an unknown robot is refused and counted;
// the right one, sent next on the same writer, is the one applied.
TEST_P(FleetSimDriven, RefusesActionsForAnotherStepOrEpisodeAndAppliesTheRightOne) {
    const std::string vendor = GetParam();
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args({"r0"}, domain_for(vendor, 222), partition, 1, {"--deadline-ms", "60000"}));
    FleetAgents agents(vendor, domain_for(vendor, 222), partition, {"r0"}, {});

    const auto first = agents.next_observation(20s);
    ASSERT_TRUE(first) << sim.output();
    ASSERT_EQ(first->step, 0u);
    agents.answer(*first);  // the positive path: step 0 answered, the simulator moves on
    const auto second = agents.next_observation(20s);
    ASSERT_TRUE(second) << sim.output();
    ASSERT_EQ(second->step, 1u);

    // A move that is free, and a different one for each refused action.
    const auto& f = second->features;
    std::int32_t free_move = fleet::Stay;
    for (std::int32_t m : {fleet::North, fleet::East, fleet::South, fleet::West})
        if (f[fleet::BlockedNorth + (m - fleet::North)] == 0.0f) free_move = m;
    ASSERT_NE(free_move, fleet::Stay);
    auto action = [&](const std::string& id, std::uint64_t episode, std::uint64_t step, std::int32_t move) {
        i2a::msg::Action a;
        a.agent_id = id;
        a.episode = episode;
        a.step = step;
        a.has_discrete = true;
        a.discrete = move;
        EXPECT_TRUE(static_cast<bool>(agents.actions().write(a)));
    };
    const std::int32_t other = free_move == fleet::North ? fleet::South : fleet::North;
    action("r0", 0, 0, other);  // stale
    ASSERT_TRUE(
        sim.wait_for_output("refused action from 'r0' for episode 0 step 0: the simulator is at episode 0 step 1"))
        << sim.output();
    action("r0", 1, 1, other);  // another episode
    ASSERT_TRUE(
        sim.wait_for_output("refused action from 'r0' for episode 1 step 1: the simulator is at episode 0 step 1"))
        << sim.output();
    action("ghost", 0, 1, other);
    ASSERT_TRUE(sim.wait_for_output("refused action from 'ghost' for episode 0 step 1: no such robot")) << sim.output();
    action("r0", 0, 1, free_move);

    const auto third = agents.next_observation(20s);
    ASSERT_TRUE(third) << sim.output();
    ASSERT_EQ(third->step, 2u);
    EXPECT_EQ(third->features[fleet::X], f[fleet::X] + static_cast<float>(fleet::dx(free_move)));
    EXPECT_EQ(third->features[fleet::Y], f[fleet::Y] + static_cast<float>(fleet::dy(free_move)));
    EXPECT_EQ(third->features[fleet::Bumped], 0.0f);

    agents.answer(*third);
    ASSERT_EQ(drive_to_the_end(sim, {&agents}), 0) << sim.output();
    const auto s = sim.summary();
    EXPECT_EQ(s["refused"], 3u) << sim.output();
    EXPECT_EQ(s["missed"], 0u) << sim.output();
    EXPECT_EQ(s["solved"], 1u) << sim.output();
}

// No action by the deadline: the robot gets the no-op and the step is counted missed; a robot whose
// agent falls silent for good ends the run instead of hanging it.
TEST_P(FleetSimDriven, AMissingActionIsANoOpAndSilenceEndsTheRun) {
    const std::string vendor = GetParam();
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args({"r0"}, domain_for(vendor, 224), partition, 1, {"--deadline-ms", "300", "--give-up", "3"}));
    FleetAgents agents(vendor, domain_for(vendor, 224), partition, {"r0"}, {});

    const auto first = agents.next_observation(20s);
    ASSERT_TRUE(first) << sim.output();
    agents.answer(*first);  // step 0 answered: the positive path
    const auto second = agents.next_observation(20s);
    ASSERT_TRUE(second) << sim.output();
    ASSERT_EQ(second->step, 1u);
    // Step 1 goes unanswered: step 2 shows the robot where it was.
    const auto third = agents.next_observation(20s);
    ASSERT_TRUE(third) << sim.output();
    ASSERT_EQ(third->step, 2u);
    EXPECT_EQ(third->features[fleet::X], second->features[fleet::X]);
    EXPECT_EQ(third->features[fleet::Y], second->features[fleet::Y]);

    const auto code = sim.exit_code(20s);
    ASSERT_TRUE(code) << sim.output();
    EXPECT_EQ(*code, 3) << sim.output();
    const auto s = sim.summary();
    EXPECT_TRUE(s["gave_up"].get<bool>()) << sim.output();
    EXPECT_EQ(s["missed"], 3u) << sim.output();
    EXPECT_EQ(s["steps"], 4u) << sim.output();
    EXPECT_NE(sim.output().find("no action from any robot for 3 steps in a row"), std::string::npos) << sim.output();
}

INSTANTIATE_TEST_SUITE_P(Vendors, FleetSimDriven, ::testing::ValuesIn(i2a::mw::compiled_vendors()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return p.param; });

// Half the fleet answered over Fast DDS, half over Cyclone DDS, in one lock-step run; the two
// participants made in either order.
class FleetSimBothVendors : public ::testing::TestWithParam<bool> {};

TEST_P(FleetSimBothVendors, DriveOneFleetTogether) {
    auto vendors = i2a::mw::compiled_vendors();
    ASSERT_EQ(vendors.size(), 2u) << "this test needs both vendors compiled in";
    if (GetParam()) std::swap(vendors[0], vendors[1]);
    const std::vector<std::string> robots = {"r0", "r1", "r2", "r3"};
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args(robots, 226, partition, 2, {"--controllers", "2", "--deadline-ms", "10000"}));
    // These create their action writers without first waiting to see the simulator's observation writer.
    FleetAgents a(vendors[0], 226, partition, {"r0", "r2"}, {false, false});
    FleetAgents b(vendors[1], 226, partition, {"r1", "r3"}, {false, false});
    ASSERT_EQ(drive_to_the_end(sim, {&a, &b}), 0) << sim.output();
    std::cout << "[" << vendors[0] << " then " << vendors[1] << "] " << sim.summary().dump() << ", observation latency "
              << a.mean_latency_us() << " us (" << vendors[0] << "), " << b.mean_latency_us() << " us (" << vendors[1]
              << ")\n";
    expect_reference_summary(sim.summary(), robots, 2, sim.output());
}

INSTANTIATE_TEST_SUITE_P(Order, FleetSimBothVendors, ::testing::Bool(), [](const ::testing::TestParamInfo<bool>& p) {
    return p.param ? std::string("SecondVendorFirst") : std::string("FirstVendorFirst");
});

// SIGTERM (or Ctrl-C) ends the run after the step in progress, with the summary of what ran.
TEST(FleetSim, ASignalEndsTheRunAfterTheCurrentStepWithItsSummary) {
    const std::string vendor = i2a::mw::compiled_vendors().front();
    const std::string partition = fleet_test::unique_name("p");
    SimProcess sim(sim_args({"r0"}, 227, partition, 3, {"--deadline-ms", "300"}));
    FleetAgents agents(vendor, 227, partition, {"r0"}, {});
    const auto first = agents.next_observation(20s);
    ASSERT_TRUE(first) << sim.output();
    agents.answer(*first);
    const auto second = agents.next_observation(20s);
    ASSERT_TRUE(second) << sim.output();
    ASSERT_EQ(second->step, 1u);
    EXPECT_EQ(sim.terminate(20s), 0) << sim.output();
    const auto s = sim.summary();
    EXPECT_TRUE(s["interrupted"].get<bool>()) << sim.output();
    EXPECT_EQ(s["episodes"], 1u) << sim.output();
    EXPECT_EQ(s["steps"], 2u) << sim.output();
    EXPECT_EQ(s["missed"], 1u) << sim.output();
}

// Without --json: one line per episode and a one-line summary, as a user reads them.
TEST(FleetSim, PrintsEachEpisodeAndAPlainSummary) {
    const std::string vendor = i2a::mw::compiled_vendors().front();
    const std::vector<std::string> robots = {"r0", "r1", "r2"};
    const std::string partition = fleet_test::unique_name("p");
    auto args = sim_args(robots, 227, partition, 5, {"--deadline-ms", "10000"});
    args.erase(std::find(args.begin(), args.end(), "--json"));
    SimProcess sim(args);
    FleetAgents agents(vendor, 227, partition, robots, {});
    ASSERT_EQ(drive_to_the_end(sim, {&agents}), 0) << sim.output();

    const std::string out = sim.output();
    std::cout << out;
    const auto ref = fleet_test::reference_run(robots, 5, horizon, seed);
    EXPECT_NE(out.find("fleet_sim: 3 robots (r0, r1, r2) on Cyclone DDS domain 227, partition '" + partition +
                       "'; waiting for 1 controller(s)\n"),
              std::string::npos)
        << out;
    EXPECT_NE(out.find("fleet_sim: started: 1 observation reader(s), 1 action writer(s)\n"), std::string::npos) << out;
    std::uint64_t steps = 0;
    for (std::size_t e = 0; e < ref.episode_steps.size(); ++e) {
        steps += ref.episode_steps[e];
        const std::string line = "fleet_sim: episode " + std::to_string(e) + ": " +
                                 std::to_string(ref.episode_steps[e] - 1) + " moves, solved, docked 3/3, score ";
        EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
    }
    const std::regex summary(
        "fleet_sim: 5 episodes \\(5 solved\\), " + std::to_string(steps) +
        " steps, [0-9]+\\.[0-9] steps/s, missed 0, refused 0, docked 15/15, score [0-9]+\\.[0-9]{2}\n$");
    EXPECT_TRUE(std::regex_search(out, summary)) << out;
}

TEST(FleetSim, BothVendorsAreCompiledIn) {
    // The point of the example is interop: each vendor on the i2a side drives the Cyclone-native
    // simulator. In CI both must be there.
    if (std::getenv("CI") == nullptr && i2a::mw::compiled_vendors().size() < 2) GTEST_SKIP() << "one vendor only";
    EXPECT_EQ(i2a::mw::compiled_vendors(), (std::vector<std::string>{"cyclonedds", "fastdds"}));
}

}  // namespace
