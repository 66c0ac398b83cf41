// What an agent observes: the environment's info, the text state (format and parsing) and the
// feature vector.
#include <gtest/gtest.h>

#include "i2a/coop_switches/environment.hpp"
#include "i2a/coop_switches/view.hpp"
#include "test_support.hpp"

namespace i2a::coop {
namespace {

using test::actions;

TEST(CoopSwitchesObservation, InfoDescribesTheActionsAndFeatures) {
    CoopSwitches env(test::config(5));
    const agent::EnvironmentInfo i = env.info();
    EXPECT_EQ(env.kind(), "coop_switches");
    EXPECT_EQ(i.agents, 5u);
    EXPECT_EQ(i.feature_dim, feature::count);
    EXPECT_EQ(feature::count, 39u);
    EXPECT_EQ(i.actions.discrete, 5);
    EXPECT_EQ(i.actions.noop, 0);
    EXPECT_EQ(i.actions.names, (std::vector<std::string>{"stay", "up", "down", "left", "right"}));
    EXPECT_EQ(i.image_width, 0u);
    EXPECT_EQ(i.horizon, default_horizon(5));
}

TEST(CoopSwitchesObservation, TheTextStateSaysWhereEverythingIs) {
    CoopSwitchesConfig c = test::config(2);
    c.agent_ids = {"ann", "bob"};
    CoopSwitches env(c, test::two_room_layout());
    env.step(actions({3, 0}));  // ann onto switch 0
    msg::Observation o;
    env.observe(0, o);
    EXPECT_EQ(o.text_state,
              "step 1 of 72. you are ann (agent 0 of 2) at (0,0) in the start room, on switch 0.\n"
              "door: closed, cells (3,1) to (3,1). switches occupied: 1 of 2. agents at the exit: 0 of 2.\n"
              "switches: 0 at (0,0) ann; 1 at (0,2) free.\n"
              "exit: the exit room, x 4 to 6, y 0 to 2, east of the door.\n"
              "agents: ann at (0,0); bob at (1,2).\n"
              "grid: 7 by 3 cells, wall at x 3 except the door; up is y-1, down y+1, left x-1, right x+1.");
    env.observe(1, o);
    EXPECT_NE(o.text_state.find("you are bob (agent 1 of 2) at (1,2) in the start room, not on a switch."),
              std::string::npos);
}

TEST(CoopSwitchesObservation, EveryTextStateParsesBackToTheView) {
    for (std::size_t n : {2u, 9u, 32u}) {
        CoopSwitchesConfig c = test::config(n);
        c.seed = 40 + n;
        CoopSwitches env(c);
        std::vector<std::int32_t> moves(n, 2);
        env.step(actions(moves));
        for (std::size_t i = 0; i < n; ++i) {
            msg::Observation o;
            env.observe(i, o);
            const ParsedView p = parse_text_state(o.text_state);
            ASSERT_TRUE(p.view) << p.error;
            const CoopView want = env.view(i);
            EXPECT_EQ(p.view->step, 1u);
            EXPECT_EQ(p.view->horizon, want.horizon);
            EXPECT_EQ(p.view->self, i);
            EXPECT_EQ(p.view->names, want.names);
            EXPECT_EQ(p.view->agents, want.agents);
            EXPECT_EQ(p.view->layout.switches, want.layout.switches);
            EXPECT_EQ(p.view->layout.width, want.layout.width);
            EXPECT_EQ(p.view->layout.height, want.layout.height);
            EXPECT_EQ(p.view->layout.wall_x, want.layout.wall_x);
            EXPECT_EQ(p.view->layout.door_y0, want.layout.door_y0);
            EXPECT_EQ(p.view->layout.door_y1, want.layout.door_y1);
            EXPECT_EQ(p.view->door_open, want.door_open);
        }
    }
}

TEST(CoopSwitchesObservation, BadTextStatesAreRefusedWithTheLineAtFault) {
    CoopSwitches env(test::config(2), test::two_room_layout());
    msg::Observation o;
    env.observe(0, o);
    ASSERT_TRUE(parse_text_state(o.text_state).view);
    auto error_of = [](const std::string& text) {
        const ParsedView p = parse_text_state(text);
        return p.view ? std::string("parsed") : p.error;
    };
    EXPECT_NE(error_of("").find("'step"), std::string::npos);
    EXPECT_NE(error_of("hello world").find("'step"), std::string::npos);
    std::string t = o.text_state;
    std::string no_switches = t;
    const auto line = no_switches.find("switches:");
    no_switches.erase(line, no_switches.find('\n', line) - line + 1);
    EXPECT_NE(error_of(no_switches).find("'switches:' line is missing"), std::string::npos) << error_of(no_switches);
    EXPECT_NE(error_of(t.substr(0, t.find("grid:"))).find("'grid: W by H"), std::string::npos);
    std::string cut = t;
    cut.replace(cut.find("1 at (0,2) free"), 15, "1 at (0,2");
    EXPECT_NE(error_of(cut).find("switch 1 of 2"), std::string::npos) << error_of(cut);
    std::string liar = t;
    liar.replace(liar.find("agent_0 at (1,0)"), 16, "agent_0 at (2,0)");
    EXPECT_NE(error_of(liar).find("disagree"), std::string::npos) << error_of(liar);
    std::string off = t;
    off.replace(off.find("agent_1 at (1,2)"), 16, "agent_1 at (3,2)");  // on the wall
    EXPECT_NE(error_of(off).find("off the floor"), std::string::npos) << error_of(off);
    std::string huge = t;
    huge.replace(huge.find("grid: 7"), 7, "grid: 7000000000000");
    EXPECT_NE(error_of(huge), "parsed");
}

TEST(CoopSwitchesObservation, FeaturesAreFixedSizeAndInRange) {
    for (std::size_t n : {2u, 32u}) {
        CoopSwitches env(test::config(n));
        for (std::size_t i = 0; i < n; ++i) {
            msg::Observation o;
            env.observe(i, o);
            ASSERT_EQ(o.features.size(), feature::count);
            for (float f : o.features) {
                EXPECT_GE(f, -1.0f);
                EXPECT_LE(f, 1.0f);
            }
        }
    }
    CoopSwitches env(test::config(2), test::two_room_layout());
    msg::Observation o;
    env.observe(1, o);  // agent 1 at (1,2); switches (0,0) and (0,2) free; agent 0 at (1,0)
    EXPECT_FLOAT_EQ(o.features[feature::own_x], 1.0f / 6.0f);
    EXPECT_FLOAT_EQ(o.features[feature::own_y], 1.0f);
    EXPECT_EQ(o.features[feature::on_switch], 0.0f);
    EXPECT_EQ(o.features[feature::free_switch_exists], 1.0f);
    EXPECT_FLOAT_EQ(o.features[feature::free_switch_dx], -1.0f / 7.0f);  // to (0,2)
    EXPECT_EQ(o.features[feature::free_switch_dy], 0.0f);
    EXPECT_FLOAT_EQ(o.features[feature::exit_dx], 2.0f / 7.0f);  // to the door (3,1)
    EXPECT_FLOAT_EQ(o.features[feature::exit_dy], -1.0f / 3.0f);
    // Window row y-2 = 0, x -1..3: off the grid, switch (0,0), agent 0, floor, wall.
    const float* row0 = &o.features[feature::window];
    EXPECT_EQ(std::vector<float>(row0, row0 + 5), (std::vector<float>{1.0f, 0.25f, 0.5f, 0.0f, 1.0f}));
    env.step(actions({3, 3}));
    env.observe(1, o);
    EXPECT_EQ(o.features[feature::on_switch], 1.0f);
    EXPECT_FLOAT_EQ(o.features[feature::own_switch], 1.0f);  // (1+1) / 2
    EXPECT_EQ(o.features[feature::door_open], 1.0f);
    EXPECT_EQ(o.features[feature::switches_occupied], 1.0f);
    EXPECT_EQ(o.features[feature::free_switch_exists], 0.0f);
}

}  // namespace
}  // namespace i2a::coop
