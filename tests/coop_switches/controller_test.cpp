// The scripted controller: each instruction's behaviour and completion, refusals, bad input, and
// agents that must get past each other.
#include "i2a/coop_switches/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <optional>

#include "i2a/coop_switches/environment.hpp"
#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::coop {
namespace {

// Steps the environment with a controller per agent (none: the agent stays) until every
// controller has stopped or `limit` steps passed. Returns the step at which each one stopped.
struct Drive {
    std::vector<std::optional<std::uint64_t>> stopped_at;
    std::vector<std::vector<Cell>> path;  // each agent's cell at every observation
};

Drive drive(CoopSwitches& env, const std::vector<CoopController*>& controllers, std::uint64_t limit) {
    Drive out;
    out.stopped_at.resize(controllers.size());
    out.path.resize(controllers.size());
    for (std::uint64_t t = 0; t < limit && !env.done(); ++t) {
        std::vector<msg::Action> actions(controllers.size());
        bool running = false;
        for (std::size_t i = 0; i < controllers.size(); ++i) {
            msg::Observation o;
            env.observe(i, o);
            o.step = t;
            out.path[i].push_back(env.positions()[i]);
            actions[i].has_discrete = true;
            if (!controllers[i] || out.stopped_at[i]) continue;
            const auto d = controllers[i]->step(o);
            actions[i].discrete = d.discrete;
            if (d.stopped) {
                out.stopped_at[i] = t;
                EXPECT_EQ(d.p_stop, 1.0f);
                EXPECT_EQ(d.discrete, 0) << "a stopping step stays";
            } else {
                EXPECT_EQ(d.p_stop, 0.0f);
                running = true;
            }
        }
        if (!running) break;
        env.step(actions);
    }
    return out;
}

// Agent 1 stands on its switch with `instruction`; agent 0 walks onto its own, which opens the door
// at the end of step 1.
Drive door_opens_while(const std::string& instruction) {
    CoopSwitches env(test::config(2), test::one_switch_to_go());
    CoopController walker, other;
    EXPECT_EQ(walker.set_instruction("go to switch 0"), "");
    EXPECT_EQ(other.set_instruction(instruction), "");
    Drive d = drive(env, {&walker, &other}, 20);
    EXPECT_EQ(d.stopped_at[0], 1u);
    EXPECT_TRUE(env.door_open());
    return d;
}

CoopSwitches generated(std::size_t n, std::uint64_t seed) {
    CoopSwitchesConfig c = test::config(n);
    c.seed = seed;
    return CoopSwitches(c);
}

TEST(CoopSwitchesController, GoesToSwitchKByAShortestPathAndStopsOnIt) {
    CoopSwitches env = generated(4, 3);  // agent 3 at (1,6); switch 2 at (2,4)
    ASSERT_EQ(env.positions()[3], (Cell{1, 6}));
    ASSERT_EQ(env.layout().switches[2], (Cell{2, 4}));
    CoopController c;
    EXPECT_EQ(c.set_instruction("go to switch 2"), "");
    const Drive d = drive(env, {nullptr, nullptr, nullptr, &c}, 50);
    ASSERT_TRUE(d.stopped_at[3]);
    EXPECT_EQ(*d.stopped_at[3], 3u);  // three moves, reported on the observation that shows it there
    EXPECT_EQ(d.path[3].back(), (Cell{2, 4}));
    for (std::size_t t = 1; t < d.path[3].size(); ++t) {
        EXPECT_EQ(manhattan(d.path[3][t], Cell{2, 4}), manhattan(d.path[3][t - 1], Cell{2, 4}) - 1);
    }
    // The instruction is dropped: the controller now stays and reports nothing.
    EXPECT_FALSE(c.instruction());
    msg::Observation o;
    env.observe(3, o);
    const auto after = c.step(o);
    EXPECT_FALSE(after.stopped);
    EXPECT_EQ(after.discrete, 0);
}

TEST(CoopSwitchesController, RefusesWhatItCannotDoWithAReason) {
    CoopSwitches env = generated(4, 3);
    msg::Observation o;
    env.observe(0, o);
    CoopController c;
    // Before any observation a switch number cannot be checked: accepted, then stopped at once.
    EXPECT_EQ(c.set_instruction("go to switch 7"), "");
    EXPECT_TRUE(c.step(o).stopped);
    EXPECT_EQ(c.set_instruction("go to switch 7"), "switch 7 does not exist: this puzzle has switches 0 to 3");
    EXPECT_FALSE(c.instruction());
    const std::string unknown = c.set_instruction("dance");
    EXPECT_NE(unknown.find("not an instruction of this puzzle"), std::string::npos) << unknown;
    EXPECT_FALSE(c.instruction());
    const auto d = c.step(o);  // no instruction: stays, nothing to report
    EXPECT_FALSE(d.stopped);
    EXPECT_EQ(d.discrete, 0);
    EXPECT_NE(c.set_instruction("").find("empty instruction"), std::string::npos);
    // A refusal replaces the instruction in force: nothing is left running.
    EXPECT_EQ(c.set_instruction("go to switch 1"), "");
    EXPECT_NE(c.set_instruction("fly"), "");
    EXPECT_FALSE(c.instruction());
}

TEST(CoopSwitchesController, AnObservationWithoutItsTextStateGivesAStay) {
    CoopController c;
    ASSERT_EQ(c.set_instruction("go to switch 0"), "");
    msg::Observation o;
    o.text_state = "not a coop_switches state";
    const auto d = c.step(o);
    EXPECT_FALSE(d.stopped);
    EXPECT_EQ(d.discrete, 0);
    EXPECT_EQ(c.bad_observations(), 1u);
    EXPECT_NE(c.last_error().find("text state"), std::string::npos);
    EXPECT_TRUE(c.instruction());  // still in force for the next good observation
    EXPECT_THROW(CoopController(CoopControllerConfig{0, 0, 40, 3}), ConfigError);
    EXPECT_THROW(make_coop_controller(CoopControllerConfig{4, 0, 40, 0}), ConfigError);
}

TEST(CoopSwitchesController, WaitLastsItsStepsOrUntilTheDoorOpens) {
    CoopSwitches env(test::config(2), test::two_room_layout());
    CoopControllerConfig cfg;
    cfg.wait_steps = 2;
    CoopController plain(cfg), counted(cfg);
    ASSERT_EQ(plain.set_instruction("wait"), "");
    ASSERT_EQ(counted.set_instruction("wait 5 steps"), "");
    const Drive d = drive(env, {&plain, &counted}, 20);
    EXPECT_EQ(d.stopped_at[0], 1u);  // the step it is set counts as the first
    EXPECT_EQ(d.stopped_at[1], 4u);
    EXPECT_EQ(env.positions(), test::two_room_layout().starts);

    // A long wait ends when the door opens.
    const Drive e = door_opens_while("wait 100 steps");
    EXPECT_EQ(e.stopped_at[1], 1u);  // the first observation with the door open
}

TEST(CoopSwitchesController, HoldingASwitchEndsWhenTheDoorOpens) {
    const Layout l = test::one_switch_to_go();
    const Drive d = door_opens_while("wait on your switch");
    EXPECT_EQ(d.stopped_at[1], 1u);  // the door opened at the end of step 1
    for (const Cell c : d.path[1]) EXPECT_EQ(c, l.switches[1]);

    CoopControllerConfig cfg;
    cfg.hold_steps = 3;
    CoopSwitches closed(test::config(2), l);
    CoopController bounded(cfg);
    ASSERT_EQ(bounded.set_instruction("hold your switch"), "");
    const Drive e = drive(closed, {nullptr, &bounded}, 20);
    EXPECT_EQ(e.stopped_at[1], 2u);
    EXPECT_FALSE(closed.door_open());
}

TEST(CoopSwitchesController, AgentsGoToTheDeepestFreeCellsOfTheExitRoom) {
    // Everyone starts on a switch, so the door opens after the first step; agent 2 stays behind
    // (the episode must not end when the other two are through).
    CoopSwitches env(test::config(3), test::everyone_on_a_switch());
    env.step(test::actions({0, 0, 0}));
    ASSERT_TRUE(env.door_open());
    CoopController first, second;
    ASSERT_EQ(first.set_instruction("go to the exit"), "");
    ASSERT_EQ(second.set_instruction("exit"), "");
    const Drive d = drive(env, {&first, &second, nullptr}, 30);
    ASSERT_TRUE(d.stopped_at[0] && d.stopped_at[1]);
    EXPECT_FALSE(env.solved());
    // The exit room is x 6..8; its deepest cells, four steps from the door (5,1), are (8,0) and (8,2).
    std::vector<Cell> end = {env.positions()[0], env.positions()[1]};
    std::sort(end.begin(), end.end(), [](Cell a, Cell b) { return a.y < b.y; });
    EXPECT_EQ(end, (std::vector<Cell>{{8, 0}, {8, 2}}));
}

TEST(CoopSwitchesController, GivesUpAfterItsPatienceWhenTheGoalCannotBeReached) {
    CoopSwitches env(test::config(2), test::two_room_layout());  // the door is closed
    CoopControllerConfig cfg;
    cfg.patience = 5;
    CoopController c(cfg);
    ASSERT_EQ(c.set_instruction("go to the exit"), "");
    const Drive d = drive(env, {&c, nullptr}, 30);
    EXPECT_EQ(d.stopped_at[0], 5u);
    EXPECT_EQ(c.gave_up(), 1u);
}

TEST(CoopSwitchesController, AgentsMeetingHeadOnGetPastEachOther) {
    // A corridor two cells high: each agent's switch is where the other one starts.
    CoopSwitches env(test::config(2), test::layout(9, 2, 5, 0, {{4, 0}, {0, 0}}, {{0, 0}, {4, 0}}));
    CoopController a, b;
    ASSERT_EQ(a.set_instruction("go to switch 0"), "");
    ASSERT_EQ(b.set_instruction("go to switch 1"), "");
    const Drive d = drive(env, {&a, &b}, 40);
    ASSERT_TRUE(d.stopped_at[0] && d.stopped_at[1]);
    EXPECT_EQ(env.positions(), (std::vector<Cell>{{4, 0}, {0, 0}}));
    EXPECT_LE(*d.stopped_at[0], 8u);
    EXPECT_LE(*d.stopped_at[1], 8u);
    EXPECT_EQ(a.gave_up() + b.gave_up(), 0u);
}

TEST(CoopSwitchesController, AnAgentOnItsSwitchIsWalkedAround) {
    Layout l = test::open_layout(3);
    l.starts = {{0, 1}, {2, 1}, {0, 2}};
    l.switches = {{4, 1}, {2, 1}, {4, 2}};  // agent 1 stands on switch 1, in agent 0's straight way
    CoopSwitches env(test::config(3), l);
    CoopController c;
    ASSERT_EQ(c.set_instruction("go to switch 0"), "");
    const Drive d = drive(env, {&c, nullptr, nullptr}, 30);
    ASSERT_TRUE(d.stopped_at[0]);
    EXPECT_EQ(*d.stopped_at[0], 6u);  // four steps straight through (2,1) would be the way without agent 1
    EXPECT_EQ(env.positions()[1], (Cell{2, 1}));
}

}  // namespace
}  // namespace i2a::coop
