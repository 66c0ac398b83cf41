// coop_switches rules, pinned by short hand-written action sequences on small hand-made layouts,
// and the generated layouts' guarantees.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "i2a/coop_switches/environment.hpp"
#include "i2a/core/error.hpp"
#include "test_support.hpp"

namespace i2a::coop {
namespace {

using test::actions;
using test::figure;
using test::two_room_layout;

constexpr std::int32_t S = 0, U = 1, D = 2, L = 3, R = 4;

TEST(CoopSwitchesRules, DoorOpensOnlyWhenEverySwitchIsOccupiedAtTheEndOfOneStep) {
    // Switches at (0,0) and (0,2); agents start at (1,0) and (1,2); wall x = 3, door row 1.
    CoopSwitches env(test::config(2), two_room_layout());
    env.step(actions({L, S}));  // agent 0 on its switch, agent 1 not yet
    EXPECT_FALSE(env.door_open());
    env.step(actions({R, L}));  // agent 0 leaves as agent 1 arrives: one switch at a time
    EXPECT_EQ(env.positions()[0], (Cell{1, 0}));
    EXPECT_EQ(env.positions()[1], (Cell{0, 2}));
    EXPECT_FALSE(env.door_open());
    EXPECT_EQ(figure(env, "steps_to_open"), -1);
    env.step(actions({L, S}));  // both on at once
    EXPECT_TRUE(env.door_open());
    EXPECT_EQ(figure(env, "steps_to_open"), 3);
    env.step(actions({R, R}));  // both leave: the door stays open
    EXPECT_TRUE(env.door_open());
    EXPECT_EQ(figure(env, "steps_to_open"), 3);
}

TEST(CoopSwitchesRules, ClosedDoorAndWallAndGridEdgeStopMoves) {
    Layout l = two_room_layout();
    l.starts = {{2, 1}, {0, 1}};  // agent 0 faces the door cell (3,1)
    CoopSwitches env(test::config(2), l);
    env.step(actions({R, L}));  // into the closed door; off the grid
    EXPECT_EQ(env.positions()[0], (Cell{2, 1}));
    EXPECT_EQ(env.positions()[1], (Cell{0, 1}));
    EXPECT_EQ(figure(env, "blocked_by_wall"), 2);
    env.step(actions({U, S}));
    env.step(actions({R, S}));  // (3,0) is wall, not door
    EXPECT_EQ(env.positions()[0], (Cell{2, 0}));
    EXPECT_EQ(figure(env, "blocked_by_wall"), 3);
}

TEST(CoopSwitchesRules, AgentsBlockEachOtherInAgentOrder) {
    Layout l = test::open_layout(3);
    l.starts = {{0, 1}, {2, 1}, {1, 0}};
    CoopSwitches env(test::config(3), l);
    // Agents 0 and 1 both want (1,1): the lower index gets it; agent 2 moves into a free cell.
    env.step(actions({R, L, L}));
    EXPECT_EQ(env.positions()[0], (Cell{1, 1}));
    EXPECT_EQ(env.positions()[1], (Cell{2, 1}));
    EXPECT_EQ(env.positions()[2], (Cell{0, 0}));
    EXPECT_EQ(figure(env, "blocked_by_agent"), 1);
    // A swap fails for both.
    env.step(actions({R, L, S}));
    EXPECT_EQ(env.positions()[0], (Cell{1, 1}));
    EXPECT_EQ(env.positions()[1], (Cell{2, 1}));
    EXPECT_EQ(figure(env, "blocked_by_agent"), 3);
    // A move into a cell of an agent that stays fails.
    env.step(actions({S, S, D}));
    env.step(actions({S, S, R}));
    EXPECT_EQ(env.positions()[2], (Cell{0, 1}));
    EXPECT_EQ(figure(env, "blocked_by_agent"), 4);
}

TEST(CoopSwitchesRules, ALineOfAgentsMovesTogetherWhateverTheirOrder) {
    Layout l = test::open_layout(3);
    l.starts = {{0, 0}, {1, 0}, {2, 0}};  // agent 0 at the back, agent 2 leads
    CoopSwitches env(test::config(3), l);
    env.step(actions({R, R, R}));
    EXPECT_EQ(env.positions()[0], (Cell{1, 0}));
    EXPECT_EQ(env.positions()[1], (Cell{2, 0}));
    EXPECT_EQ(env.positions()[2], (Cell{3, 0}));
    EXPECT_EQ(figure(env, "blocked_by_agent"), 0);
    // A swap fails, and so does the move of everyone queued behind it.
    l.starts = {{0, 0}, {1, 0}, {1, 1}};
    CoopSwitches jam(test::config(3), l);
    jam.step(actions({R, D, U}));  // 1 and 2 swap; 0 follows 1
    EXPECT_EQ(jam.positions(), l.starts);
    EXPECT_EQ(figure(jam, "blocked_by_agent"), 3);
}

TEST(CoopSwitchesRules, SolvedWhenEveryAgentStandsInTheExitRoom) {
    Layout l = two_room_layout();
    l.starts = {{2, 1}, {1, 1}};
    l.switches = {{2, 1}, {1, 1}};  // both start on their switches
    CoopSwitches env(test::config(2), l);
    msg::Observation o;
    env.observe(0, o);
    EXPECT_FALSE(o.done);
    env.step(actions({S, S}));
    ASSERT_TRUE(env.door_open());
    env.step(actions({R, R}));  // agent 0 into the door cell, agent 1 follows
    env.step(actions({R, R}));  // agent 0 into the exit room, agent 1 in the door
    EXPECT_FALSE(env.solved());
    env.observe(0, o);
    EXPECT_EQ(o.reward, 0.0f);
    env.step(actions({R, R}));
    EXPECT_TRUE(env.solved());
    EXPECT_TRUE(env.done());
    for (std::size_t i = 0; i < 2; ++i) {
        env.observe(i, o);
        EXPECT_EQ(o.reward, 1.0f);
        EXPECT_TRUE(o.done);
    }
    EXPECT_EQ(figure(env, "score"), 1);
    EXPECT_EQ(figure(env, "solved"), 1);
    EXPECT_EQ(figure(env, "steps_to_open"), 1);
    EXPECT_EQ(figure(env, "steps_to_solve"), 4);
    EXPECT_EQ(figure(env, "agents_at_exit"), 2);
    EXPECT_THROW(env.step(actions({S, S})), Error);
    env.reset(1);  // the fixed layout again
    EXPECT_FALSE(env.done());
    EXPECT_EQ(env.positions(), l.starts);
    EXPECT_EQ(figure(env, "steps_to_solve"), -1);
}

TEST(CoopSwitchesRules, TheHorizonEndsAnUnsolvedEpisode) {
    CoopSwitchesConfig c = test::config(2);
    c.horizon = 3;
    CoopSwitches env(c, two_room_layout());
    for (int i = 0; i < 3; ++i) {
        EXPECT_FALSE(env.done());
        env.step(actions({S, S}));
    }
    EXPECT_TRUE(env.done());
    EXPECT_FALSE(env.solved());
    EXPECT_EQ(figure(env, "score"), 0);
    EXPECT_EQ(figure(env, "steps"), 3);
    EXPECT_EQ(env.info().horizon, 3u);
}

TEST(CoopSwitchesRules, BadActionsAreStaysAndBadCallsThrow) {
    CoopSwitches env(test::config(2), two_room_layout());
    std::vector<msg::Action> a = actions({L, L});
    a[0].has_discrete = false;
    a[1].discrete = 9;
    env.step(a);
    EXPECT_EQ(env.positions(), two_room_layout().starts);
    EXPECT_EQ(figure(env, "invalid_actions"), 2);
    a[1].discrete = -1;
    env.step(a);
    EXPECT_EQ(figure(env, "invalid_actions"), 4);
    try {
        env.step(actions({S}));
        FAIL() << "one action for two agents was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("1 actions for 2 agents"), std::string::npos) << e.what();
    }
    msg::Observation o;
    EXPECT_THROW(env.observe(2, o), Error);
}

TEST(CoopSwitchesRules, ConfigurationOutOfRangeIsRefusedByName) {
    auto message = [](const CoopSwitchesConfig& c) {
        try {
            CoopSwitches env(c);
        } catch (const ConfigError& e) {
            return e.key() + ": " + e.what();
        }
        return std::string("accepted");
    };
    CoopSwitchesConfig c;
    c.agents = 1;
    EXPECT_EQ(message(c).substr(0, 8), "agents: ");
    EXPECT_NE(message(c).find("between 2 and 32 (got 1)"), std::string::npos) << message(c);
    c.agents = 33;
    EXPECT_NE(message(c).find("(got 33)"), std::string::npos);
    c.agents = 3;
    c.agent_ids = {"a", "b"};
    EXPECT_NE(message(c).find("2 ids for 3 agents"), std::string::npos) << message(c);
    c.agent_ids = {"a", "b c", "d"};
    EXPECT_EQ(message(c).substr(0, 14), "agent_ids[1]: ");
    c.agent_ids = {"a", "b", "a"};
    EXPECT_NE(message(c).find("already agent_ids[0]"), std::string::npos) << message(c);
    c.agent_ids = {"a", "b", "c."};
    EXPECT_NE(message(c).find("ends with '.'"), std::string::npos) << message(c);
    c.agent_ids = {"chef_0", "chef.1", "chef-2"};
    EXPECT_EQ(message(c), "accepted");
    EXPECT_THROW(make_coop_switches(CoopSwitchesConfig{40, 1, 0, {}}), ConfigError);

    Layout l = two_room_layout();
    l.switches.push_back({0, 1});
    EXPECT_THROW(CoopSwitches(test::config(2), l), Error);
    l = two_room_layout();
    l.starts[1] = {3, 0};  // on the wall
    try {
        CoopSwitches env(test::config(2), l);
        FAIL() << "a start on the wall was accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("starts[1] (3,0)"), std::string::npos) << e.what();
    }
}

TEST(CoopSwitchesLayout, GeneratedLayoutsScaleAndKeepTheirPromises) {
    for (std::size_t n = min_agents; n <= max_agents; ++n) {
        for (std::uint64_t seed : {1ull, 2ull, 99ull}) {
            const Layout l = make_layout(n, seed);
            SCOPED_TRACE("agents " + std::to_string(n) + " seed " + std::to_string(seed));
            ASSERT_NO_THROW(check_layout(l, n));
            EXPECT_EQ(l.height, l.wall_x);  // a square start room
            EXPECT_EQ(l.door_y1 - l.door_y0 + 1, static_cast<int>(1 + (n - 1) / 8));
            for (std::size_t k = 0; k < n; ++k) {
                const Cell s = l.switches[k];
                EXPECT_TRUE(l.in_start_room(s));
                EXPECT_TRUE(s.x % 2 == 0 && s.y % 2 == 0);  // never side by side, odd rows free
                EXPECT_TRUE(l.in_start_room(l.starts[k]));
                EXPECT_LT(l.switch_at(l.starts[k]), 0);
            }
            // The exit room holds everyone at least two steps from the door, with room to spare.
            const int far_cells = (l.width - l.wall_x - 1) * l.height - (l.door_y1 - l.door_y0 + 1);
            EXPECT_GE(far_cells, static_cast<int>(n + n / 2));
        }
        if (n > min_agents) {
            EXPECT_GE(layout_geometry(n).cells(), layout_geometry(n - 1).cells());
        }
    }
    EXPECT_EQ(make_layout(8, 5).switches, make_layout(8, 5).switches);
    EXPECT_EQ(make_layout(8, 5).starts, make_layout(8, 5).starts);
    EXPECT_NE(make_layout(8, 5).starts, make_layout(8, 6).starts);
    EXPECT_THROW(make_layout(33, 1), ConfigError);
    EXPECT_EQ(default_horizon(2), 72u);
    EXPECT_EQ(default_horizon(32), 252u);
}

TEST(CoopSwitchesLayout, ResetDrawsTheLayoutOfTheSeed) {
    CoopSwitches env(test::config(4));
    EXPECT_EQ(env.layout().starts, make_layout(4, 1).starts);
    env.reset(12);
    EXPECT_EQ(env.layout().switches, make_layout(4, 12).switches);
    EXPECT_EQ(env.positions(), make_layout(4, 12).starts);
}

}  // namespace
}  // namespace i2a::coop
