// The gateway over real DDS (run once per compiled-in vendor): replay and scripted planners drive
// instructions from observations and stop events, chat goes through partitions, and
// `i2a planner` runs a scenario until told to stop.
#include <gtest/gtest.h>
#include <unistd.h>

#include <dirent.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <set>
#include <future>
#include <optional>
#include <sstream>
#include <thread>

#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "child_process.hpp"
#include "i2a/core/error.hpp"
#include "i2a/msg/instruction_order.hpp"
#include "i2a/planner_gateway/gateway.hpp"
#include "i2a_test/cli_process.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using namespace std::chrono_literals;

std::string vendor() {
    if (const char* v = std::getenv("I2A_TEST_VENDOR"); v != nullptr && *v != '\0') return v;
    const auto vendors = mw::compiled_vendors();
    return vendors.empty() ? std::string("none") : vendors.front();
}

// A domain and agent ids of this test alone, so test processes running in parallel never meet.
std::int32_t test_domain() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = std::string("planner_gateway.") + info->name() + vendor() + std::to_string(::getpid());
    return static_cast<std::int32_t>(20 + std::hash<std::string>{}(name) % 200);
}

std::string unique(const std::string& id) { return id + "_" + std::to_string(::getpid()); }

mw::TransportConfig transport(const std::string& name) {
    mw::TransportConfig t;
    t.vendor = vendor();
    t.domain_id = test_domain();
    t.participant_name = name;
    return t;
}

// Stands in for the environment and the controller: publishes observations and stop events,
// reads instructions.
struct World {
    World()
        : participant(transport("world")),
          qos(mw::QosSet::defaults()),
          observations(participant.create_writer<msg::Observation>(qos.for_topic(mw::MessageKind::Observation))),
          stops(participant.create_writer<msg::StopEvent>(qos.for_topic(mw::MessageKind::StopEvent))),
          instructions(participant.create_reader<msg::Instruction>(qos.for_topic(mw::MessageKind::Instruction))) {}

    void observe(const std::string& agent, std::uint64_t step, const std::string& text = "") {
        msg::Observation o = *testing::observation(agent, step, text);
        ASSERT_TRUE(observations.write(o));
    }
    void stop(const std::string& agent, std::uint64_t epoch, std::uint64_t id, std::uint64_t step) {
        msg::StopEvent s;
        s.agent_id = agent;
        s.epoch = epoch;
        s.instruction_id = id;
        s.step = step;
        s.p_stop = 0.95f;
        ASSERT_TRUE(stops.write(s));
    }
    // The next instruction for one of this test's agents; another process's test that happens to
    // share the domain publishes on the same topic, and is skipped.
    std::optional<msg::Instruction> next_instruction(std::chrono::milliseconds timeout = 20s) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        const std::string mine = "_" + std::to_string(::getpid());
        while (std::chrono::steady_clock::now() < deadline) {
            while (auto i = instructions.take_one()) {
                const auto& id = i->agent_id;
                if (id.size() >= mine.size() && id.compare(id.size() - mine.size(), mine.size(), mine) == 0) return i;
            }
            (void)instructions.wait_for_data(100ms);
        }
        return std::nullopt;
    }

    mw::Participant participant;
    mw::QosSet qos;
    mw::Writer<msg::Observation> observations;
    mw::Writer<msg::StopEvent> stops;
    mw::Reader<msg::Instruction> instructions;
};

GatewayConfig replay_gateway(const std::string& agent, std::vector<std::string> texts) {
    GatewayConfig g;
    g.planner.agent_id = agent;
    g.planner.kind = PlannerKind::Replay;
    for (auto& t : texts) g.planner.replay.entries.push_back({std::move(t), std::nullopt, std::nullopt, ""});
    g.agents = {agent};
    return g;
}

// Matches are counted on the reader side of each pair (see Writer::wait_for_matched).
void wait_connected(World& world, const Gateway&) {
    ASSERT_TRUE(world.observations.wait_for_matched(1, 20s));
    ASSERT_TRUE(world.stops.wait_for_matched(1, 20s));
    ASSERT_TRUE(world.instructions.wait_for_matched(1, 20s));
}

TEST(GatewayDds, ReplayPlannerIssuesOnTheFirstObservationAndOnEachStopEvent) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    const std::string me = unique("chef_0");
    World world;
    mw::Participant participant(transport("gateway"));
    GatewayConfig cfg = replay_gateway(me, {"Walk to the onions", "Pick up an onion", "Put it in the pot"});
    Gateway gateway(participant, mw::QosSet::defaults(), cfg, std::make_unique<ReplayPlanner>(cfg.planner));
    gateway.start();
    wait_connected(world, gateway);

    world.observe(unique("someone_else"), 0);
    world.observe(me, 0);
    auto first = world.next_instruction();
    ASSERT_TRUE(first);
    EXPECT_EQ(first->agent_id, me);
    EXPECT_EQ(first->instruction_id, 1u);
    EXPECT_EQ(first->text, "Walk to the onions");
    EXPECT_EQ(first->issued_step, 0u);
    EXPECT_EQ(first->planner, "replay:" + me);
    EXPECT_EQ(first->epoch, gateway.engine().epoch());

    world.observe(me, 12);
    world.stop(me, first->epoch, 1, 12);
    auto second = world.next_instruction();
    ASSERT_TRUE(second);
    EXPECT_EQ(second->instruction_id, 2u);
    EXPECT_EQ(second->text, "Pick up an onion");

    world.stop(me, first->epoch, 1, 13);  // a late stop for the replaced instruction changes nothing
    world.observe(me, 20);
    world.stop(me, first->epoch, 2, 20);
    auto third = world.next_instruction();
    ASSERT_TRUE(third);
    EXPECT_EQ(third->instruction_id, 3u);
    EXPECT_EQ(third->text, "Put it in the pot");
    EXPECT_EQ(third->issued_step, 20u);
    gateway.stop();
    const GatewayMetrics m = gateway.metrics();
    EXPECT_EQ(m.instructions_issued, 3u);
    EXPECT_GE(m.observations_ignored, 1u);
    EXPECT_EQ(m.stale_stop_events, 1u);
    EXPECT_EQ(m.publish_failures, 0u);
}

TEST(GatewayDds, ALateControllerGetsTheInstructionInForce) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    const std::string me = unique("chef_0");
    auto world = std::make_unique<World>();
    mw::Participant participant(transport("gateway"));
    GatewayConfig cfg = replay_gateway(me, {"Walk to the onions"});
    Gateway gateway(participant, mw::QosSet::defaults(), cfg, std::make_unique<ReplayPlanner>(cfg.planner));
    gateway.start();
    wait_connected(*world, gateway);
    world->observe(me, 0);
    ASSERT_TRUE(world->next_instruction());
    // A controller that joins now still receives it (transient-local).
    mw::Participant late(transport("late"));
    auto reader = late.create_reader<msg::Instruction>(mw::QosSet::defaults().for_topic(mw::MessageKind::Instruction));
    ASSERT_TRUE(reader.wait_for_matched(1, 20s));
    std::optional<msg::Instruction> got;
    ASSERT_TRUE(testing::eventually([&] {
        while (auto i = reader.take_one()) {
            if (i->agent_id == me) got = i;
        }
        return got.has_value();
    }));
    EXPECT_EQ(got->text, "Walk to the onions");
}

TEST(GatewayDds, ScriptedPlannersTalkThroughChatPartitions) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    const std::string a = unique("a");
    const std::string b = unique("b");
    World world;
    mw::Participant pa(transport("gateway-a"));
    mw::Participant pb(transport("gateway-b"));
    ChatConfig chat;
    chat.mode = ChatConfig::Mode::Decentralised;
    chat.room = "kitchen" + std::to_string(::getpid());

    GatewayConfig ga;
    ga.agents = {a, b};
    ga.chat = chat;
    ga.planner.agent_id = a;
    ga.planner.kind = PlannerKind::Scripted;
    ScriptedRule onion;
    onion.text_contains = "holding onion";
    onion.say = "Put the onion in the pot";
    onion.message_to = b;
    onion.message_text = "onion goes in, you fetch a plate";
    ScriptedRule idle;
    idle.say = "Walk to the onions";
    ga.planner.scripted.rules = {onion, idle};

    GatewayConfig gb = ga;
    gb.planner.agent_id = b;
    ScriptedRule told;
    told.inbox_contains = "plate";
    told.say = "Fetch a plate";
    ScriptedRule wait;
    wait.say = "Wait by the counter";
    gb.planner.scripted.rules = {told, wait};

    Gateway gateway_a(pa, mw::QosSet::defaults(), ga, std::make_unique<ScriptedPlanner>(ga.planner));
    Gateway gateway_b(pb, mw::QosSet::defaults(), gb, std::make_unique<ScriptedPlanner>(gb.planner));
    gateway_a.start();
    gateway_b.start();
    ASSERT_TRUE(world.observations.wait_for_matched(2, 20s));
    ASSERT_TRUE(world.stops.wait_for_matched(2, 20s));
    ASSERT_TRUE(world.instructions.wait_for_matched(2, 20s));
    EXPECT_EQ(gateway_a.routes().write_partitions.at(b), chat.room + "/to/" + b);

    world.observe(a, 0, "empty hands");
    world.observe(b, 0, "empty hands");
    std::map<std::string, std::vector<std::string>> got;
    for (int i = 0; i < 2; ++i) {
        auto ins = world.next_instruction();
        ASSERT_TRUE(ins);
        got[ins->agent_id].push_back(ins->text);
    }
    EXPECT_EQ(got[a], std::vector<std::string>{"Walk to the onions"});
    EXPECT_EQ(got[b], std::vector<std::string>{"Wait by the counter"});

    // a finishes and now holds an onion: its next instruction comes with a message to b.
    world.observe(a, 5, "holding onion");
    world.stop(a, gateway_a.engine().epoch(), 1, 5);
    auto ins = world.next_instruction();
    ASSERT_TRUE(ins);
    EXPECT_EQ(ins->agent_id, a);
    EXPECT_EQ(ins->text, "Put the onion in the pot");
    // b hears it only once its step passes the message's round (5), then follows it on its stop.
    ASSERT_TRUE(testing::eventually([&] { return gateway_b.metrics().chat_received == 1; }));
    world.observe(b, 6, "empty hands");
    world.stop(b, gateway_b.engine().epoch(), 1, 6);
    ins = world.next_instruction();
    ASSERT_TRUE(ins);
    EXPECT_EQ(ins->agent_id, b);
    EXPECT_EQ(ins->text, "Fetch a plate");
    EXPECT_EQ(gateway_a.metrics().chat_sent, 1u);
}

// The threads of this process, counted from /proc.
std::size_t thread_count() {
    std::size_t n = 0;
    if (DIR* d = ::opendir("/proc/self/task")) {
        while (const dirent* e = ::readdir(d)) n += e->d_name[0] != '.';
        ::closedir(d);
    }
    return n;
}

TEST(GatewayDds, ServesManyAgentsFromOneWaitingThread) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    constexpr std::size_t agents = 8;
    World world;
    mw::Participant participant(transport("gateway"));
    std::vector<GatewayAgent> served;
    std::vector<std::string> ids;
    for (std::size_t i = 0; i < agents; ++i) ids.push_back(unique("agent" + std::to_string(i)));
    for (const std::string& id : ids) {
        GatewayConfig cfg = replay_gateway(id, {"Go, " + id});
        cfg.agents = ids;
        auto planner = std::make_unique<ReplayPlanner>(cfg.planner);
        served.push_back(GatewayAgent{cfg, std::move(planner), 0});
    }
    Gateway gateway(participant, mw::QosSet::defaults(), std::move(served));
    EXPECT_EQ(gateway.agents(), ids);
    const std::size_t before = thread_count();
    gateway.start();
    // One waiting thread for every topic of every agent, plus each planner's advance and emit threads.
    EXPECT_EQ(thread_count() - before, 1 + 2 * agents);
    wait_connected(world, gateway);
    for (const std::string& id : ids) world.observe(id, 0);
    world.observe(unique("not_served"), 0);
    std::set<std::string> got;
    while (got.size() < agents) {
        auto ins = world.next_instruction();
        ASSERT_TRUE(ins) << "instructions for " << got.size() << " of " << agents << " agents";
        EXPECT_EQ(ins->text, "Go, " + ins->agent_id);
        got.insert(ins->agent_id);
    }
    ASSERT_TRUE(testing::eventually([&] { return gateway.foreign_samples() >= 1; }));
    for (const std::string& id : ids) EXPECT_EQ(gateway.metrics(id).observations, 1u) << id;
    EXPECT_THROW(gateway.metrics("nobody"), Error);
}

TEST(GatewayDds, ARestartedGatewaysInstructionsReplaceTheOldOnes) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    const std::string me = unique("chef_0");
    World world;
    msg::InstructionRef in_force;
    std::vector<std::string> taken;
    auto take = [&](const std::optional<msg::Instruction>& i) {
        ASSERT_TRUE(i);
        if (msg::supersedes(msg::ref(*i), in_force)) {
            in_force = msg::ref(*i);
            taken.push_back(i->text);
        }
    };
    std::uint64_t first_epoch = 0;
    {
        mw::Participant participant(transport("gateway-1"));
        GatewayConfig cfg = replay_gateway(me, {"first run, one", "first run, two"});
        Gateway gateway(participant, mw::QosSet::defaults(), cfg, std::make_unique<ReplayPlanner>(cfg.planner));
        gateway.start();
        wait_connected(world, gateway);
        first_epoch = gateway.engine().epoch();
        world.observe(me, 0);
        take(world.next_instruction());
        world.observe(me, 3);
        world.stop(me, first_epoch, 1, 3);
        take(world.next_instruction());
        EXPECT_EQ(in_force, (msg::InstructionRef{first_epoch, 2}));
    }  // the first gateway goes
    mw::Participant participant(transport("gateway-2"));
    GatewayConfig cfg = replay_gateway(me, {"second run, one"});
    Gateway gateway(participant, mw::QosSet::defaults(), cfg, std::make_unique<ReplayPlanner>(cfg.planner));
    gateway.start();
    ASSERT_GT(gateway.engine().epoch(), first_epoch);
    wait_connected(world, gateway);
    world.stop(me, first_epoch, 2, 4);  // the controller finished the old run's instruction: stale here
    world.observe(me, 5);
    take(world.next_instruction());  // id 1 again, but of a newer epoch: it is taken
    EXPECT_EQ(taken, (std::vector<std::string>{"first run, one", "first run, two", "second run, one"}));
    EXPECT_EQ(in_force, (msg::InstructionRef{gateway.engine().epoch(), 1}));
    ASSERT_TRUE(testing::eventually([&] { return gateway.metrics().stale_stop_events == 1; }));
}

// `i2a planner` as its own process, as a user runs it.
struct PlannerProcess {
    PlannerProcess(const std::string& scenario, const std::string& agent, const std::filesystem::path& folder,
                   const std::string& stem)
        : process(I2A_CLI,
                  "planner " + scenario + " --agent " + agent + " --vendor " + vendor() + " --domain " +
                      std::to_string(test_domain()),
                  folder, stem) {}
    test_support::CliProcess process;
};

TEST(GatewayDds, PlannerCommandRunsAScenarioUntilStoppedAndARestartTakesOver) {
    if (!mw::has_vendor(vendor())) GTEST_SKIP() << "no DDS backend compiled in";
    const std::string me = unique("chef_0");
    testing::TempDir dir;
    dir.write("replay.yaml", "instructions: [Walk to the onions, Pick up an onion]\n");
    // The file names another domain; the command's overrides (--vendor --domain) win.
    const std::string scenario = dir.write(
        "scenario.yaml", "transport: {domain: " + std::to_string(test_domain() == 0 ? 1 : 0) + "}\nagents:\n  - id: " +
                             me + "\n    controller: {weights: w.safetensors}\n"
                                  "    planner: {kind: replay, file: replay.yaml}\n");
    World world;
    // Observations are volatile and a killed process stays matched until its lease runs out, so the
    // observation is repeated until the (new) planner answers it.
    auto instruct = [&](std::uint64_t step) {
        for (int i = 0; i < 100; ++i) {
            world.observe(me, step);
            if (auto ins = world.next_instruction(200ms)) return ins;
        }
        return std::optional<msg::Instruction>();
    };
    msg::InstructionRef in_force;
    {
        PlannerProcess killed(scenario, me, dir.path(), "killed");
        auto ins = instruct(0);
        ASSERT_TRUE(ins);
        EXPECT_EQ(ins->text, "Walk to the onions");
        in_force = msg::ref(*ins);
        ::kill(killed.process.pid(), SIGKILL);  // no clean shutdown: the transient-local sample dies with it
        EXPECT_EQ(killed.process.wait(20s), 128 + SIGKILL);
    }
    PlannerProcess planner(scenario, me, dir.path(), "planner");
    auto ins = instruct(7);
    ASSERT_TRUE(ins);
    EXPECT_EQ(ins->text, "Walk to the onions");  // the new run starts its replay from the top
    EXPECT_EQ(ins->instruction_id, 1u);
    EXPECT_TRUE(msg::supersedes(msg::ref(*ins), in_force)) << "the restarted gateway's first instruction replaces";
    EXPECT_EQ(planner.process.terminate(20s), 0);
    const std::string text = planner.process.log();
    EXPECT_NE(text.find("replay planner for agent '" + me + "' on " + vendor()), std::string::npos) << text;
    EXPECT_NE(text.find("instruction #1 at step 7 (first): Walk to the onions"), std::string::npos) << text;
    EXPECT_NE(text.find("\"instructions_issued\":1"), std::string::npos) << text;
}

TEST(GatewayDds, PlannerCommandReportsConfigurationErrors) {
    testing::TempDir dir;
    const std::string scenario = dir.write("scenario.yaml", "agents:\n  - id: a\n    planner: {kind: replay}\n");
    const std::string cli = std::string(I2A_CLI) + " planner " + scenario + " --agent a";
    auto run = bench::run_captured(cli);
    EXPECT_EQ(run.code, 2) << run.out;
    EXPECT_NE(run.out.find("scenario.yaml:3: 'agents[0].planner.file': missing"), std::string::npos) << run.out;
    run = bench::run_captured(cli + " --vendor opendds");
    EXPECT_EQ(run.code, 2) << run.out;
    EXPECT_NE(run.out.find("'--vendor': unknown DDS vendor 'opendds'"), std::string::npos) << run.out;
    run = bench::run_captured(cli + " --domain 233");
    EXPECT_NE(run.code, 0) << run.out;
    EXPECT_NE(run.out.find("--domain"), std::string::npos) << run.out;
    const std::string typo = dir.write("typo.yaml", "transprot: {vendor: fastdds}\nagents:\n  - id: a\n    planner: {kind: human}\n");
    run = bench::run_captured(std::string(I2A_CLI) + " planner " + typo + " --agent a");
    EXPECT_EQ(run.code, 2) << run.out;
    EXPECT_NE(run.out.find("typo.yaml:1: 'transprot': unknown section"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace i2a::planner
