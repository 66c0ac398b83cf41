// The agent runtime over real DDS, once per vendor: online and offline planning, step boundaries,
// chat in both modes, a late-joining agent, and what the environment refuses.
#include <gtest/gtest.h>

#include <condition_variable>
#include <map>
#include <mutex>
#include <set>

#include "i2a/agent/agent.hpp"
#include "i2a/agent/environment_node.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/basic_planners.hpp"
#include "i2a/planner_gateway/gateway.hpp"
#include "test_support.hpp"

namespace i2a::agent::testing {
namespace {

mw::TransportConfig transport(const std::string& name) {
    mw::TransportConfig t;
    t.vendor = vendor();
    t.domain_id = test_domain();
    t.participant_name = name;
    return t;
}

RunReport run(const std::string& yaml, const EnvironmentRegistry& registry = EnvironmentRegistry::builtin()) {
    TempDir dir;
    dir.write("replay.yaml", "loop: true\ninstructions: [go right, go left]\n");
    dir.write("slow.yaml", "loop: true\nadvance_latency: 400ms\nemit_latency: 400ms\ninstructions: [go right, go left]\n");
    const Scenario s = load_scenario(dir.write("scenario.yaml", transport_yaml() + yaml), registry);
    RunOptions o;
    o.timeout = 120s;
    return run_scenario(s, registry, o);
}

// ---- online and offline planning (the paper's algorithms 1 and 2) ----

TEST(Runtime, OnlineNeverBlocksAndOfflineWaitsForEveryInstruction) {
    I2A_REQUIRE_VENDOR();
    // The planner takes 800 ms per instruction (advance 400 ms, then emit 400 ms); the lock-step
    // deadline is 300 ms (far above a step's own time, also under a sanitizer), so an agent that
    // waits past it must say so to be held rather than missed.
    const std::string agent = "agents:\n  - id: a0\n    controller: {kind: scripted}\n    planner: {kind: replay, file: slow.yaml}\n";
    const std::string lockstep = "environment: {kind: point, params: {horizon: 40}}\nrun: {mode: lockstep, deadline: 300ms}\n" + agent;

    // Online, in real time for 2.5 s: instructions arrive while the agent keeps stepping.
    const RunReport realtime =
        run("environment: {kind: point, params: {horizon: 250}}\nrun: {mode: realtime, control_period: 10ms}\n" + agent);
    ASSERT_TRUE(realtime.ok()) << realtime.error;
    ASSERT_EQ(realtime.agents.size(), 1u);
    EXPECT_GE(realtime.agents[0].instructions, 2u);
    EXPECT_EQ(realtime.agents[0].blocking_steps, 0u);

    // Online in lock-step: the agent answers every step at once, so the environment never holds.
    const RunReport online = run(lockstep);
    ASSERT_TRUE(online.ok()) << online.error;
    EXPECT_EQ(online.env.steps, 40u);
    EXPECT_EQ(online.agents[0].blocking_steps, 0u);
    EXPECT_EQ(online.env.holds, 0u);
    EXPECT_EQ(online.env.missed_steps[0], 0u);

    // Offline: every instruction is waited for (the first may already be there when the first
    // observation comes), and the environment holds the step past its deadline instead of missing it.
    const RunReport offline = run(lockstep + "    planning: offline\n");
    ASSERT_TRUE(offline.ok()) << offline.error;
    const AgentMetrics& off = offline.agents[0];
    EXPECT_EQ(offline.env.steps, 40u);
    ASSERT_GE(off.instructions, 2u);
    EXPECT_GE(off.blocking_steps + 1, off.instructions);
    EXPECT_LE(off.blocking_steps, off.instructions + 1);
    EXPECT_GE(off.blocking_ms, 600.0 * static_cast<double>(off.blocking_steps - 1));
    EXPECT_GE(offline.env.holds, 1u);
    EXPECT_EQ(offline.env.missed_steps[0], 0u) << "a waiting agent holds the step instead of missing it";
}

// ---- instructions are consumed only at step boundaries ----

// Records, per step, the instruction it acted under; can be told to block inside a step.
class Recorder final : public ScriptedController {
public:
    std::string set_instruction(const std::string& text) override {
        text_ = text;
        return "";
    }
    void clear_instruction() override { text_.clear(); }
    void reset() override {}
    Decision step(const msg::Observation& o) override {
        std::unique_lock<std::mutex> lock(mutex);
        seen.emplace_back(o.step, text_);
        in_step = o.step;
        cv.notify_all();
        cv.wait(lock, [&] { return block_at != o.step; });
        in_step = ~0ull;
        Decision d;
        d.discrete = 0;
        return d;
    }
    std::mutex mutex;
    std::condition_variable cv;
    std::vector<std::pair<std::uint64_t, std::string>> seen;
    std::uint64_t block_at = ~0ull;
    std::uint64_t in_step = ~0ull;

private:
    std::string text_;
};

TEST(Runtime, AnInstructionThatArrivesMidStepIsTakenAtTheNextStep) {
    I2A_REQUIRE_VENDOR();
    auto recorder = std::make_unique<Recorder>();
    Recorder* rec = recorder.get();
    AgentConfig c;
    c.id = "boundary";
    c.transport = transport("agent");
    c.controller.kind = ControllerSpec::Kind::Scripted;
    auto holder = std::make_shared<std::unique_ptr<ScriptedController>>(std::move(recorder));
    c.controller.make_scripted = [holder] { return std::move(*holder); };
    Agent agent(std::move(c));
    agent.start();

    mw::Participant world(transport("world"));
    const mw::QosSet qos = mw::QosSet::defaults();
    auto obs = world.create_writer<msg::Observation>(qos.for_topic(mw::MessageKind::Observation));
    auto act = world.create_reader<msg::Action>(qos.for_topic(mw::MessageKind::Action));
    auto ins = world.create_writer<msg::Instruction>(qos.for_topic(mw::MessageKind::Instruction));
    ASSERT_TRUE(act.wait_for_matched(1, 20s));
    ASSERT_TRUE(obs.wait_for_matched(1, 20s));
    ASSERT_TRUE(ins.wait_for_matched(1, 20s));
    auto action_for_within = [&](std::uint64_t step, std::chrono::milliseconds timeout) -> std::optional<msg::Action> {
        std::optional<msg::Action> got;
        eventually(
            [&] {
                while (auto a = act.take_one()) {
                    if (a->step == step) got = a;
                }
                return got.has_value();
            },
            timeout);
        return got;
    };
    auto action_for = [&](std::uint64_t step) { return action_for_within(step, 20s); };
    auto instruct = [&](std::uint64_t id, const std::string& text) {
        msg::Instruction i;
        i.agent_id = "boundary";
        i.epoch = 100;
        i.instruction_id = id;
        i.text = text;
        ASSERT_TRUE(ins.write(i));
    };
    auto observe = [&](std::uint64_t step) {
        msg::Observation o;
        o.agent_id = "boundary";
        o.step = step;
        o.features = {0, 0, 0.5f, 0};
        ASSERT_TRUE(obs.write(o));
    };

    // Warm-up steps until one is answered: each side learns of the other's endpoint on its own,
    // so a volatile sample written just after one side matched can be dropped by the other
    // (Fast DDS, under load). From `t` on, every sample is known to get through.
    std::uint64_t t = 0;
    std::optional<msg::Action> warm;
    for (; t < 20 && !warm; ++t) {
        observe(t);
        warm = action_for_within(t, 1s);
    }
    ASSERT_TRUE(warm) << "no warm-up step was answered; the agent wrote " << agent.metrics().steps << " actions";

    instruct(1, "first");
    ASSERT_TRUE(eventually([&] { return agent.metrics().instructions_received == 1; }));
    observe(t);
    auto a0 = action_for(t);
    ASSERT_TRUE(a0);
    EXPECT_EQ(a0->instruction_id, 1u);

    {
        std::lock_guard<std::mutex> lock(rec->mutex);
        rec->block_at = t + 1;
    }
    observe(t + 1);
    {
        std::unique_lock<std::mutex> lock(rec->mutex);
        ASSERT_TRUE(rec->cv.wait_for(lock, 20s, [&] { return rec->in_step == t + 1; }));
    }
    instruct(2, "second");  // arrives while step t + 1 runs
    ASSERT_TRUE(eventually([&] { return agent.metrics().instructions_received == 2; }));
    {
        std::lock_guard<std::mutex> lock(rec->mutex);
        rec->block_at = ~0ull;
        rec->cv.notify_all();
    }
    auto a1 = action_for(t + 1);
    ASSERT_TRUE(a1);
    EXPECT_EQ(a1->instruction_id, 1u) << "the step that was running keeps the instruction it started with";
    observe(t + 2);
    auto a2 = action_for(t + 2);
    ASSERT_TRUE(a2);
    EXPECT_EQ(a2->instruction_id, 2u) << "the next step takes the new one";
    agent.stop();
    std::lock_guard<std::mutex> lock(rec->mutex);
    std::vector<std::pair<std::uint64_t, std::string>> seen;
    for (const auto& s : rec->seen) {
        if (s.first >= t) seen.push_back(s);
    }
    const std::vector<std::pair<std::uint64_t, std::string>> expected = {{t, "first"}, {t + 1, "first"}, {t + 2, "second"}};
    EXPECT_EQ(seen, expected);
}

// ---- a late-joining agent gets the instruction in force ----

TEST(Runtime, ALateJoiningAgentGetsTheInstructionInForce) {
    I2A_REQUIRE_VENDOR();
    mw::Participant gateway_participant(transport("gateway"));
    planner::GatewayConfig gc;
    gc.planner.agent_id = "late";
    gc.planner.kind = planner::PlannerKind::Replay;
    gc.planner.replay.entries = {{"go to the goal", std::nullopt, std::nullopt, ""}};
    gc.agents = {"late"};
    planner::Gateway gateway(gateway_participant, mw::QosSet::defaults(), gc,
                             std::make_unique<planner::ReplayPlanner>(gc.planner));
    gateway.start();
    mw::Participant world(transport("world"));
    const mw::QosSet qos = mw::QosSet::defaults();
    auto obs = world.create_writer<msg::Observation>(qos.for_topic(mw::MessageKind::Observation));
    auto act = world.create_reader<msg::Action>(qos.for_topic(mw::MessageKind::Action));
    ASSERT_TRUE(obs.wait_for_matched(1, 20s));
    msg::Observation o;
    o.agent_id = "late";
    o.features = {0, 0, 0.5f, 0};
    ASSERT_TRUE(obs.write(o));
    ASSERT_TRUE(gateway.engine().wait_for_instructions(1, 20s));

    // Only now does the agent start: its instruction reader is transient-local.
    AgentConfig c;
    c.id = "late";
    c.transport = transport("agent");
    c.controller.kind = ControllerSpec::Kind::Scripted;
    c.controller.make_scripted = [] { return point_world_kind().make_controller({}, 0); };
    Agent agent(std::move(c));
    agent.start();
    ASSERT_TRUE(eventually([&] { return agent.metrics().instructions_received == 1; }));
    ASSERT_TRUE(act.wait_for_matched(1, 20s));
    ASSERT_TRUE(eventually([&] { return obs.counters().matched >= 2; }));
    // A new step on every try: the agent acts once per step, and its first action may go out before
    // its action writer has matched this reader (matched above from the reader's side only).
    std::optional<msg::Action> got;
    ASSERT_TRUE(eventually([&] {
        ++o.step;
        (void)obs.write(o);
        while (auto a = act.take_one()) {
            if (a->agent_id == "late") got = a;
        }
        return got.has_value();
    }));
    EXPECT_EQ(got->instruction_id, 1u);
    EXPECT_EQ(got->discrete, 1) << "the point controller heads for the goal on the instruction it got late";
    EXPECT_EQ(agent.metrics().instructions, 1u);
}

// ---- chat: decentralised (once, at the next round) and centralised (no spoke reaches a spoke) ----

// A planner that says one thing per advance and records what it hears, with the step it heard it at.
class ChattyPlanner final : public planner::Planner {
public:
    explicit ChattyPlanner(std::string self) : self_(std::move(self)) {}
    std::string_view kind() const noexcept override { return "chatty"; }
    planner::AdvanceResult advance(const planner::PlannerContext& c) override {
        hear(c, false);
        planner::AdvanceResult r;
        if (!c.peers.empty()) r.message = planner::ChatOut{c.may_broadcast ? "@all" : c.peers.front(), "from " + self_};
        return r;
    }
    planner::EmitResult emit(const planner::PlannerContext& c) override {
        hear(c, true);
        planner::EmitResult r;
        r.instruction = "go to the goal";
        return r;
    }
    planner::PlannerMetrics metrics() const override { return {}; }
    planner::PlannerState state() const override { return {}; }

    struct Heard {
        std::string sender;
        std::uint64_t sequence, round, step;
        bool emit;
    };
    static std::mutex mutex;
    static std::map<std::string, std::vector<Heard>> heard;

private:
    void hear(const planner::PlannerContext& c, bool in_emit) {
        std::lock_guard<std::mutex> lock(mutex);
        for (const auto& m : c.inbox) heard[self_].push_back({m.sender, m.sequence_number, m.round, c.step, in_emit});
    }
    std::string self_;
};
std::mutex ChattyPlanner::mutex;
std::map<std::string, std::vector<ChattyPlanner::Heard>> ChattyPlanner::heard;

EnvironmentRegistry chatty_registry() {
    EnvironmentRegistry r;
    EnvironmentKind k = point_world_kind();
    k.make_planner = [](const EnvironmentSetup& s, std::size_t i, const planner::GatewayConfig&) {
        return std::make_unique<ChattyPlanner>(s.agents[i]);
    };
    r.add(k);
    return r;
}

std::string chat_scenario(const std::string& chat) {
    return "environment: {kind: point, params: {horizon: 300}}\n"
           "run: {mode: lockstep, control_period: 2ms}\n"
           "agents:\n"
           "  - {id: c0, controller: {kind: scripted}, planner: {kind: environment}}\n"
           "  - {id: c1, controller: {kind: scripted}, planner: {kind: environment}}\n"
           "  - {id: c2, controller: {kind: scripted}, planner: {kind: environment}}\n" +
           chat;
}

TEST(Runtime, DecentralisedChatDeliversEachMessageOnceAfterItsRound) {
    I2A_REQUIRE_VENDOR();
    {
        std::lock_guard<std::mutex> lock(ChattyPlanner::mutex);
        ChattyPlanner::heard.clear();
    }
    const RunReport r = run(chat_scenario("chat: {mode: decentralised, room: r" + std::to_string(::getpid()) + "}\n"),
                            chatty_registry());
    ASSERT_TRUE(r.ok()) << r.error;
    std::lock_guard<std::mutex> lock(ChattyPlanner::mutex);
    for (const char* me : {"c0", "c1", "c2"}) {
        const auto& heard = ChattyPlanner::heard[me];
        std::set<std::tuple<std::string, std::uint64_t, bool>> once;
        std::size_t from_others = 0;
        for (const auto& h : heard) {
            EXPECT_NE(h.sender, me) << "its own broadcast is not handed back";
            EXPECT_LT(h.round, h.step) << "a message is seen only after its round";
            EXPECT_TRUE(once.insert({h.sender, h.sequence, h.emit}).second)
                << me << " heard " << h.sender << " #" << h.sequence << " twice in one call kind";
            ++from_others;
        }
        EXPECT_GE(from_others, 10u) << me << " heard too little to prove anything";
    }
    for (const AgentMetrics& a : r.agents) {
        ASSERT_TRUE(a.planner);
        EXPECT_GE(a.planner->chat_sent, 10u) << a.id;
        EXPECT_EQ(a.planner->chat_rejected, 0u) << a.id;
    }
}

TEST(Runtime, InHubModeASpokesMessageNeverReachesAnotherSpoke) {
    I2A_REQUIRE_VENDOR();
    {
        std::lock_guard<std::mutex> lock(ChattyPlanner::mutex);
        ChattyPlanner::heard.clear();
    }
    const std::string room = "hub" + std::to_string(::getpid());
    // Replies on: each spoke has one writer, to the hub, and its planner addresses only the hub.
    const RunReport r =
        run(chat_scenario("chat: {mode: centralised, room: " + room + ", hub: c0, replies: true}\n"), chatty_registry());
    ASSERT_TRUE(r.ok()) << r.error;
    std::lock_guard<std::mutex> lock(ChattyPlanner::mutex);
    std::size_t hub_heard_spokes = 0;
    for (const auto& h : ChattyPlanner::heard["c0"]) hub_heard_spokes += h.sender != "c0";
    EXPECT_GE(hub_heard_spokes, 10u) << "the spokes' replies reach the hub (the positive path)";
    for (const char* spoke : {"c1", "c2"}) {
        std::size_t from_hub = 0;
        for (const auto& h : ChattyPlanner::heard[spoke]) {
            EXPECT_EQ(h.sender, "c0") << spoke << " heard another spoke";
            from_hub += h.sender == "c0";
        }
        EXPECT_GE(from_hub, 10u) << spoke << " hears the hub";
    }
}

// ---- what the environment refuses ----

TEST(Runtime, TheEnvironmentCountsAndNeverAppliesForeignStaleOrOtherEpisodeActions) {
    I2A_REQUIRE_VENDOR();
    EnvironmentNodeOptions n;
    n.transport = transport("environment");
    n.agents = {"solo"};
    n.deadline = 30s;
    n.resend = 30s;
    n.start_timeout = 30s;
    EnvironmentSetup setup;
    setup.agents = n.agents;
    setup.horizon = 3;
    EnvironmentNode node(point_world_kind().make(setup), n);
    node.start();
    // The test is the agent: a heartbeat, then actions by hand.
    mw::Participant me(transport("solo"));
    const mw::QosSet qos = mw::QosSet::defaults();
    auto obs = me.create_reader<msg::Observation>(qos.for_topic(mw::MessageKind::Observation));
    auto act = me.create_writer<msg::Action>(qos.for_topic(mw::MessageKind::Action));
    auto status = me.create_writer<msg::AgentStatus>(qos.for_topic(mw::MessageKind::Status));
    ASSERT_TRUE(act.wait_for_matched(1, 20s));
    ASSERT_TRUE(status.wait_for_matched(1, 20s));
    msg::AgentStatus hb;
    hb.agent_id = "solo";
    hb.state = msg::AgentState::Running;
    std::optional<msg::Observation> first;
    ASSERT_TRUE(eventually([&] {
        (void)status.write(hb);
        while (auto o = obs.take_one()) first = o;
        return first.has_value();
    }));
    ASSERT_EQ(first->step, 0u);
    ASSERT_EQ(first->episode, 0u);
    auto action = [&](const std::string& id, std::uint64_t episode, std::uint64_t step, int discrete) {
        msg::Action a;
        a.agent_id = id;
        a.episode = episode;
        a.step = step;
        a.has_discrete = true;
        a.discrete = discrete;
        ASSERT_TRUE(act.write(a));
    };
    // One at a time: the action topic keeps only the newest sample of each agent.
    action("intruder", 0, 0, 3);  // +y
    ASSERT_TRUE(eventually([&] { return node.metrics().refused_unknown_agent == 1; }));
    action("solo", 7, 0, 3);  // another episode
    ASSERT_TRUE(eventually([&] { return node.metrics().refused_other_episode == 1; }));
    action("solo", 0, 5, 3);  // another step
    ASSERT_TRUE(eventually([&] { return node.metrics().refused_stale_step == 1; }));
    EXPECT_EQ(node.metrics().steps, 0u) << "none of them moved the environment";
    action("solo", 0, 0, 1);  // the right one: +x
    std::optional<msg::Observation> next;
    ASSERT_TRUE(eventually([&] {
        while (auto o = obs.take_one()) {
            if (o->step == 1) next = o;
        }
        return next.has_value();
    }));
    EXPECT_FLOAT_EQ(next->features[0], 0.05f) << "the right action moved the point along x";
    EXPECT_FLOAT_EQ(next->features[1], 0.0f) << "no refused action moved it along y";
    node.stop();
    EXPECT_EQ(node.metrics().steps, 1u);
}

// ---- agents sharing weights step in one batched pass ----

TEST(Runtime, AgentsWithTheSameWeightsShareOneControllerPass) {
    I2A_REQUIRE_VENDOR();
    std::vector<AgentConfig> configs;
    controller::ControllerConfig learned;
    learned.hparams.obs_dim = 4;
    learned.hparams.discrete_actions = 5;
    for (const char* id : {"w0", "w1", "w2"}) {
        AgentConfig c;
        c.id = id;
        c.transport = transport(id);
        c.controller.learned = learned;
        configs.push_back(std::move(c));
    }
    configs[2].controller.learned.init_seed = 99;  // other weights: a pass of its own
    AgentGroup group(std::move(configs));
    EXPECT_EQ(group.controller_groups(), 2u);
}

}  // namespace
}  // namespace i2a::agent::testing
