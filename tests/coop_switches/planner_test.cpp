// The scripted planner on hand-built contexts: claims and their conflicts, the hub's assignment,
// the exit, and bad input.
#include "i2a/coop_switches/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>

#include "i2a/coop_switches/environment.hpp"
#include "i2a/coop_switches/vocabulary.hpp"
#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::coop {
namespace {

using Mode = planner::ChatConfig::Mode;

std::vector<std::string> ids(std::size_t n) {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < n; ++i) out.push_back("agent_" + std::to_string(i));
    return out;
}

CoopPlanner make(std::size_t n, std::size_t index, Mode mode, std::size_t max_chars = 500) {
    CoopPlannerConfig c;
    c.agents = ids(n);
    c.agent_index = index;
    c.agent_id = c.agents[index];
    c.chat = mode;
    c.max_message_chars = max_chars;
    return CoopPlanner(c);
}

msg::ChatMessage chat(const std::string& from, std::uint64_t round, const std::string& text) {
    msg::ChatMessage m;
    m.room = "coop";
    m.sender = from;
    m.recipient = "@all";
    m.round = round;
    m.sequence_number = round + 1;
    m.text = text;
    return m;
}

planner::PlannerContext context(const CoopSwitches& env, std::size_t i, std::vector<msg::ChatMessage> inbox = {},
                                bool may_broadcast = true) {
    auto o = std::make_shared<msg::Observation>();
    env.observe(i, *o);
    o->agent_id = env.names()[i];
    o->step = env.steps();
    planner::PlannerContext c;
    c.agent_id = o->agent_id;
    c.step = o->step;
    c.observation = o;
    c.inbox = std::move(inbox);
    c.may_broadcast = may_broadcast;
    c.multi_agent = true;
    return c;
}

// The switch nearest (by Manhattan distance, which equals the path length in the open start room)
// to agent i; ties to the lower index.
int nearest(const CoopSwitches& env, std::size_t i, const std::set<int>& except = {}) {
    int best = -1;
    for (std::size_t k = 0; k < env.layout().switches.size(); ++k) {
        if (except.count(static_cast<int>(k))) continue;
        const int d = manhattan(env.positions()[i], env.layout().switches[k]);
        if (best < 0 || d < manhattan(env.positions()[i], env.layout().switches[static_cast<std::size_t>(best)])) {
            best = static_cast<int>(k);
        }
    }
    return best;
}

std::string instruction(CoopPlanner& p, const planner::PlannerContext& c) {
    const planner::EmitResult r = p.emit(c);
    EXPECT_FALSE(r.message) << "emit never speaks";
    return r.instruction.value_or("<none>");
}

TEST(CoopSwitchesPlannerDecentralised, ClaimsTheNearestSwitchAndAgentZeroGoesAtOnce) {
    CoopSwitches env(test::config(4));
    CoopPlanner p0 = make(4, 0, Mode::Decentralised);
    const int k0 = nearest(env, 0);
    const planner::AdvanceResult a = p0.advance(context(env, 0));
    ASSERT_TRUE(a.message);
    EXPECT_EQ(a.message->to, "@all");
    EXPECT_EQ(a.message->text, "claim switch " + std::to_string(k0));
    EXPECT_EQ(instruction(p0, context(env, 0)), "go to switch " + std::to_string(k0));
    EXPECT_FALSE(p0.advance(context(env, 0)).message) << "a claim is announced once";
    EXPECT_EQ(p0.target_switch(), k0);

    // Agent 1 knows nothing of agent 0 yet: it claims, but waits.
    CoopPlanner p1 = make(4, 1, Mode::Decentralised);
    EXPECT_EQ(instruction(p1, context(env, 1)), "wait 2 steps");
    EXPECT_TRUE(p1.advance(context(env, 1)).message);
    // A planner that may not broadcast does not speak at all.
    CoopPlanner quiet = make(4, 2, Mode::Decentralised);
    EXPECT_FALSE(quiet.advance(context(env, 2, {}, false)).message);
}

TEST(CoopSwitchesPlannerDecentralised, TheLowerIndexKeepsAContestedSwitch) {
    CoopSwitches env(test::config(4));
    const int k1 = nearest(env, 1);
    CoopPlanner p1 = make(4, 1, Mode::Decentralised);
    ASSERT_EQ(p1.advance(context(env, 1)).message->text, "claim switch " + std::to_string(k1));
    env.step(test::actions({0, 0, 0, 0}));  // messages of round 0 are read at step 1
    // Agent 2 (higher) claims the same switch: agent 1 keeps it, but agent 0 is still unknown.
    const auto c1 = context(env, 1, {chat("agent_2", 0, "claim switch " + std::to_string(k1))});
    EXPECT_FALSE(p1.advance(c1).message);
    EXPECT_EQ(instruction(p1, c1), "wait 2 steps");
    // Agent 0 claims it too: agent 1 moves to the nearest switch nobody claims, says so, and goes.
    env.step(test::actions({0, 0, 0, 0}));
    const auto c2 = context(env, 1, {chat("agent_0", 0, "claim switch " + std::to_string(k1) + ".")});
    const planner::AdvanceResult a = p1.advance(c2);
    const int next = nearest(env, 1, {k1});
    ASSERT_TRUE(a.message);
    EXPECT_EQ(a.message->text, "claim switch " + std::to_string(next));
    EXPECT_EQ(instruction(p1, c2), "go to switch " + std::to_string(next));
    const planner::PlannerState s = p1.state();
    EXPECT_EQ(s.draft_instruction, "go to switch " + std::to_string(next));
    EXPECT_NE(std::find(s.memory.begin(), s.memory.end(), "agent_0 claims switch " + std::to_string(k1)),
              s.memory.end());
}

TEST(CoopSwitchesPlannerDecentralised, AClaimIsFinalOnlyOnceEveryLowerClaimIsKnownAndFinal) {
    CoopSwitches env(test::config(4));
    CoopPlanner p2 = make(4, 2, Mode::Decentralised);
    const int k2 = nearest(env, 2);
    p2.advance(context(env, 2));
    env.step(test::actions({0, 0, 0, 0}));
    // Only agent 0's claim is known: agent 1 might still take agent 2's switch.
    const int other = (k2 + 1) % 4;
    EXPECT_EQ(instruction(p2, context(env, 2, {chat("agent_0", 0, "claim switch " + std::to_string(other))})),
              "wait 2 steps");
    env.step(test::actions({0, 0, 0, 0}));
    // Agents 0 and 1 both claim `other`: agent 1 is not final, so neither is agent 2.
    EXPECT_EQ(instruction(p2, context(env, 2, {chat("agent_1", 1, "claim switch " + std::to_string(other))})),
              "wait 2 steps");
    env.step(test::actions({0, 0, 0, 0}));
    const int third = (k2 + 2) % 4;
    EXPECT_EQ(instruction(p2, context(env, 2, {chat("agent_1", 2, "claim switch " + std::to_string(third))})),
              "go to switch " + std::to_string(k2));
    // An older claim of agent 1 arriving late changes nothing.
    EXPECT_EQ(instruction(p2, context(env, 2, {chat("agent_1", 0, "claim switch " + std::to_string(other))})),
              "go to switch " + std::to_string(k2));
}

TEST(CoopSwitchesPlannerCentralised, TheHubAssignsEveryoneAndSpokesFollow) {
    CoopSwitches env(test::config(4));
    CoopPlanner hub = make(4, 0, Mode::Centralised);
    const planner::AdvanceResult a = hub.advance(context(env, 0));
    ASSERT_TRUE(a.message);
    EXPECT_EQ(a.message->to, "@all");
    const std::string text = a.message->text;
    ASSERT_EQ(text.rfind("assign switch: ", 0), 0u) << text;
    std::set<int> assigned;
    for (std::size_t i = 0; i < 4; ++i) {
        const auto at = text.find("agent_" + std::to_string(i) + "=");
        ASSERT_NE(at, std::string::npos) << text;
        assigned.insert(std::stoi(text.substr(at + 8)));
    }
    EXPECT_EQ(assigned, (std::set<int>{0, 1, 2, 3}));
    EXPECT_FALSE(hub.advance(context(env, 0)).message) << "the assignment is sent once";
    EXPECT_EQ(instruction(hub, context(env, 0)), "go to switch " + std::to_string(*hub.target_switch()));

    CoopPlanner spoke = make(4, 2, Mode::Centralised);
    EXPECT_FALSE(spoke.advance(context(env, 2, {}, false)).message);
    EXPECT_EQ(instruction(spoke, context(env, 2)), "wait 2 steps");
    // An assignment from anyone but the hub is ignored.
    EXPECT_EQ(instruction(spoke, context(env, 2, {chat("agent_1", 0, text)})), "wait 2 steps");
    EXPECT_EQ(spoke.messages_ignored(), 1u);
    env.step(test::actions({0, 0, 0, 0}));
    const std::string said = instruction(spoke, context(env, 2, {chat("agent_0", 0, text)}));
    const auto at = text.find("agent_2=");
    EXPECT_EQ(said, "go to switch " + text.substr(at + 8, text.find_first_of(",", at) - at - 8));
}

TEST(CoopSwitchesPlannerCentralised, ALongAssignmentGoesOutInSeveralRounds) {
    CoopSwitches env(test::config(32));
    CoopPlanner hub = make(32, 0, Mode::Centralised, 64);
    std::vector<std::string> sent;
    for (int round = 0; round < 40; ++round) {
        const planner::AdvanceResult a = hub.advance(context(env, 0));
        if (!a.message) break;
        EXPECT_LE(a.message->text.size(), 64u);
        sent.push_back(a.message->text);
    }
    EXPECT_GT(sent.size(), 5u);
    // Every spoke learns its switch from the messages, and no two share one.
    std::set<int> switches;
    for (std::size_t i = 1; i < 32; ++i) {
        CoopPlanner spoke = make(32, i, Mode::Centralised);
        std::vector<msg::ChatMessage> inbox;
        for (std::size_t r = 0; r < sent.size(); ++r) inbox.push_back(chat("agent_0", r, sent[r]));
        const std::string said = instruction(spoke, context(env, i, inbox));
        ASSERT_EQ(said.rfind("go to switch ", 0), 0u) << said;
        switches.insert(*spoke.target_switch());
    }
    switches.insert(*hub.target_switch());
    EXPECT_EQ(switches.size(), 32u);
}

TEST(CoopSwitchesPlannerOff, EveryPlannerComputesTheHubsAssignmentWithoutMessages) {
    CoopSwitches env(test::config(8));
    CoopPlanner hub = make(8, 0, Mode::Centralised);
    const std::string text = hub.advance(context(env, 0)).message.value().text;
    std::set<int> seen;
    for (std::size_t i = 0; i < 8; ++i) {
        CoopPlanner p = make(8, i, Mode::Off);
        EXPECT_FALSE(p.advance(context(env, i)).message);
        ASSERT_TRUE(p.target_switch());
        seen.insert(*p.target_switch());
        const std::string item = "agent_" + std::to_string(i) + "=" + std::to_string(*p.target_switch());
        EXPECT_NE(text.find(item), std::string::npos) << item << " not in " << text;
        EXPECT_EQ(instruction(p, context(env, i)), "go to switch " + std::to_string(*p.target_switch()));
    }
    EXPECT_EQ(seen.size(), 8u);
}

TEST(CoopSwitchesPlanner, OnceTheDoorIsOpenEveryoneGoesToTheExitAndThenWaits) {
    CoopSwitches env(test::config(3), test::everyone_on_a_switch());
    env.step(test::actions({0, 0, 0}));
    ASSERT_TRUE(env.door_open());
    for (const Mode mode : {Mode::Decentralised, Mode::Centralised, Mode::Off}) {
        CoopPlanner p = make(3, 0, mode);
        EXPECT_EQ(instruction(p, context(env, 0)), "go to the exit");
    }
    // Walk agent 0 to the far corner of the exit room: parked, it waits.
    for (const std::int32_t m : {4, 4, 4, 4, 1}) env.step(test::actions({m, 0, 0}));
    ASSERT_EQ(env.positions()[0], (Cell{8, 0}));
    CoopPlanner p = make(3, 0, Mode::Decentralised);
    EXPECT_EQ(instruction(p, context(env, 0)), "wait");
}

TEST(CoopSwitchesPlanner, BadInputIsCountedNotThrown) {
    CoopPlanner p = make(2, 1, Mode::Decentralised);
    planner::PlannerContext c;
    c.agent_id = "agent_1";
    EXPECT_FALSE(p.advance(c).updated);  // no observation yet
    EXPECT_EQ(instruction(p, c), "wait 2 steps");
    auto o = std::make_shared<msg::Observation>();
    o->text_state = "the kitchen is on fire";
    c.observation = o;
    EXPECT_EQ(instruction(p, c), "wait 2 steps");
    EXPECT_EQ(p.metrics().failure(planner::FailureKind::MissingField), 1u);
    EXPECT_NE(p.last_failure().find("no coop_switches text state"), std::string::npos) << p.last_failure();
    // The text state of another agent, or of a puzzle of another size, is refused too.
    CoopSwitches env(test::config(2));
    EXPECT_EQ(instruction(p, context(env, 0)), "wait 2 steps");
    EXPECT_NE(p.last_failure().find("shows agent 0 of 2, this planner is agent 1 of 2"), std::string::npos)
        << p.last_failure();
    // Chat it cannot read is ignored and counted.
    p.advance(context(env, 1, {chat("stranger", 0, "claim switch 0"), chat("agent_0", 0, "hello")}));
    EXPECT_EQ(p.messages_ignored(), 2u);
    EXPECT_EQ(p.metrics().advance_calls, 2u);
    EXPECT_EQ(p.kind(), "coop_switches");
}

TEST(CoopSwitchesPlanner, ANewEpisodeForgetsTheClaims) {
    CoopSwitches env(test::config(2));
    CoopPlanner p = make(2, 1, Mode::Decentralised);
    const int k = nearest(env, 1);
    p.advance(context(env, 1, {chat("agent_0", 0, "claim switch " + std::to_string(k))}));
    EXPECT_NE(p.target_switch(), k);
    auto c = context(env, 1);
    auto o = std::make_shared<msg::Observation>(*c.observation);
    o->episode = 1;
    c.observation = o;
    p.advance(c);
    EXPECT_EQ(p.target_switch(), k);
}

TEST(CoopSwitchesPlanner, ConfigurationErrorsNameTheField) {
    auto key_of = [](const CoopPlannerConfig& c) {
        try {
            CoopPlanner p(c);
        } catch (const ConfigError& e) {
            return e.key();
        }
        return std::string("accepted");
    };
    CoopPlannerConfig c;
    c.agents = ids(3);
    c.agent_id = "agent_1";
    c.agent_index = 1;
    EXPECT_EQ(key_of(c), "accepted");
    c.agent_index = 3;
    EXPECT_EQ(key_of(c), "agent_index");
    c.agent_index = 2;
    EXPECT_EQ(key_of(c), "agent_id");
    c.agent_index = 1;
    c.chat = Mode::Centralised;
    c.hub = "boss";
    EXPECT_EQ(key_of(c), "hub");
    c.hub.clear();
    c.wait_steps = 0;
    EXPECT_EQ(key_of(c), "wait_steps");
    c.wait_steps = 2;
    c.agents = {"agent_0"};
    c.agent_index = 0;
    c.agent_id = "agent_0";
    EXPECT_EQ(key_of(c), "agents");
    c.agents = {"agent_0", "agent_0"};
    EXPECT_EQ(key_of(c), "agents[1]");
    EXPECT_THROW(make_coop_planner(c), ConfigError);
}

}  // namespace
}  // namespace i2a::coop
