// Unit: the fleet's scripted controller — its instruction vocabulary and its driving, stepped on the
// simulator's own observations in process (no DDS).
#include "i2a/dds_app/fleet_controller.hpp"

#include <gtest/gtest.h>

#include "fleet_world.hpp"
#include "reference_run.hpp"

namespace {

using i2a::dds_app::FleetController;

std::vector<std::string> ids(std::size_t n) {
    std::vector<std::string> out;
    for (std::size_t k = 0; k < n; ++k) out.push_back("r" + std::to_string(k));
    return out;
}

TEST(FleetController, UnderstandsItsVocabularyInPlainWords) {
    FleetController c;
    const std::pair<const char*, const char*> cases[] = {
        {"dock", "dock"},
        {"Return to your charging dock.", "dock"},
        {"go to the charger", "dock"},
        {"go to 3 6", "go to 3 6"},
        {"Go to (12, 8).", "go to 12 8"},
        {"go to cell 0 0", "go to 0 0"},
        {"move north", "move north 1"},
        {"move north 3", "move north 3"},
        {"Move 2 cells west", "move west 2"},
        {"go down 4", "move south 4"},
        {"right", "move east 1"},
        {"wait", "wait 1"},
        {"Wait 5 steps", "wait 5"},
        {"stay 2", "wait 2"},
    };
    for (const auto& [text, canonical] : cases) {
        EXPECT_EQ(c.set_instruction(text), "") << text;
        EXPECT_EQ(c.instruction(), canonical) << text;
    }
}

TEST(FleetController, RefusesWhatItCannotDoAndSaysWhy) {
    FleetController c;
    ASSERT_EQ(c.set_instruction("dock"), "");
    const std::string unknown = c.set_instruction("pick up the box");
    EXPECT_NE(unknown.find("unknown instruction 'pick up the box'"), std::string::npos) << unknown;
    EXPECT_NE(unknown.find("'go to X Y'"), std::string::npos) << unknown;
    EXPECT_EQ(c.instruction(), "") << "a refused instruction leaves none in force";
    EXPECT_EQ(c.set_instruction("go to 1 1"), "in 'go to 1 1': cell (1, 1) is a shelf rack");
    EXPECT_EQ(c.set_instruction("go to 16 3"),
              "in 'go to 16 3': cell (16, 3) is off the floor (columns 0..15, rows 0..9)");
    EXPECT_EQ(c.set_instruction("move north 0"), "in 'move north 0': '0' is not a count from 1 to 100");
    EXPECT_EQ(c.set_instruction("wait 5000"), "in 'wait 5000': '5000' is not a count from 1 to 1000");
    EXPECT_NE(c.set_instruction("").find("unknown instruction ''"), std::string::npos);
    EXPECT_NE(c.set_instruction("go to 3").find("unknown instruction"), std::string::npos);

    // With nothing in force it holds still and claims nothing.
    fleet::FleetWorld w({ids(1), 60, 1});
    i2a::msg::Observation o;
    fleet_test::observe(w, 0, 0, 0, o);
    const auto d = c.step(o);
    EXPECT_TRUE(d.has_discrete);
    EXPECT_EQ(d.discrete, fleet::Stay);
    EXPECT_FALSE(d.stopped);
    EXPECT_EQ(d.p_stop, 0.0f);
}

// Steps one robot's controller on its own observations until it stops; returns the steps taken.
int run_until_stopped(fleet::FleetWorld& w, FleetController& c, int max_steps, int* stops = nullptr) {
    i2a::msg::Observation o;
    for (int t = 0; t < max_steps; ++t) {
        fleet_test::observe(w, 0, 0, static_cast<std::uint64_t>(t), o);
        const auto d = c.step(o);
        if (d.stopped) {
            if (stops) ++*stops;
            return t;
        }
        w.step({d.discrete});
    }
    return -1;
}

TEST(FleetController, DrivesAShortestPathToTheDockAndStopsOnce) {
    fleet::FleetWorld w({ids(1), 60, 1});
    w.place(0, 15, 0);  // the far corner from dock (0, 9)
    FleetController c;
    ASSERT_EQ(c.set_instruction("dock"), "");
    EXPECT_EQ(run_until_stopped(w, c, 60), 24);  // 15 west + 9 south: nothing shorter exists
    EXPECT_TRUE(w.robot(0).docked);
    i2a::msg::Observation o;
    fleet_test::observe(w, 0, 0, 25, o);
    const auto after = c.step(o);
    EXPECT_FALSE(after.stopped) << "stopped is reported on one step only";
    EXPECT_EQ(after.discrete, fleet::Stay);
    EXPECT_EQ(after.p_stop, 1.0f);
    c.clear_instruction();
    EXPECT_EQ(c.step(o).p_stop, 0.0f);
}

TEST(FleetController, GoesToACellMovesCellsAndWaitsSteps) {
    fleet::FleetWorld w({ids(1), 100, 1});
    w.place(0, 0, 0);
    FleetController c;
    ASSERT_EQ(c.set_instruction("go to 6 3"), "");
    EXPECT_EQ(run_until_stopped(w, c, 60), 9);
    EXPECT_EQ(w.robot(0).x, 6);
    EXPECT_EQ(w.robot(0).y, 3);

    ASSERT_EQ(c.set_instruction("move east 2"), "");
    EXPECT_EQ(run_until_stopped(w, c, 60), 2);
    EXPECT_EQ(w.robot(0).x, 8);

    ASSERT_EQ(c.set_instruction("move north 5"), "");  // (8, 2) is a rack: it ends there, having moved none
    EXPECT_EQ(run_until_stopped(w, c, 60), 0);
    EXPECT_EQ(w.robot(0).y, 3);

    ASSERT_EQ(c.set_instruction("wait 3"), "");
    EXPECT_EQ(run_until_stopped(w, c, 60), 2);  // stopped on the third step it waited
    EXPECT_EQ(w.robot(0).x, 8);
}

TEST(FleetController, WaitsBehindARobotInsteadOfBumpingIt) {
    fleet::FleetWorld w({ids(2), 60, 1});
    w.place(0, 3, 3);
    w.place(1, 4, 3);
    FleetController c;
    ASSERT_EQ(c.set_instruction("move east 1"), "");
    i2a::msg::Observation o;
    fleet_test::observe(w, 0, 0, 0, o);
    const auto d = c.step(o);
    EXPECT_EQ(d.discrete, fleet::Stay);
    EXPECT_FALSE(d.stopped);
    w.step({d.discrete, fleet::East});  // the other robot moves on
    fleet_test::observe(w, 0, 0, 1, o);
    EXPECT_EQ(c.step(o).discrete, fleet::East);
}

TEST(FleetController, ANewEpisodeRestartsAnUnfinishedInstructionButNotAFinishedOne) {
    fleet::FleetWorld w({ids(1), 60, 1});
    w.place(0, 0, 6);
    FleetController c;
    ASSERT_EQ(c.set_instruction("wait 2"), "");
    i2a::msg::Observation o;
    fleet_test::observe(w, 0, 0, 0, o);
    EXPECT_FALSE(c.step(o).stopped);
    c.reset();
    EXPECT_FALSE(c.step(o).stopped) << "counting starts over";
    EXPECT_TRUE(c.step(o).stopped);
    c.reset();
    EXPECT_FALSE(c.step(o).stopped);
    EXPECT_EQ(c.step(o).p_stop, 1.0f) << "still complete";
}

TEST(FleetController, PlansOnTheFloorPlanWhenTheObservationHasNoMap) {
    fleet::FleetWorld w({ids(1), 60, 1});
    w.place(0, 15, 0);
    FleetController c;
    ASSERT_EQ(c.set_instruction("dock"), "");
    i2a::msg::Observation o;
    for (int t = 0; t < 60 && !w.robot(0).docked; ++t) {
        fleet_test::observe(w, 0, 0, static_cast<std::uint64_t>(t), o);
        o.image_encoding = i2a::msg::ImageEncoding::None;
        o.image_data.clear();
        w.step({c.step(o).discrete});
    }
    EXPECT_TRUE(w.robot(0).docked);
    EXPECT_EQ(w.moves(), 24u);

    o.features.resize(3);  // not this simulator's observation
    const auto d = c.step(o);
    EXPECT_EQ(d.discrete, fleet::Stay);
    EXPECT_FALSE(d.stopped);
}

// The property the DDS tests rely on: every fleet size docks in every episode of many seeds.
TEST(FleetController, EveryRobotDocksInEveryEpisodeFromOneToEightRobots) {
    for (std::size_t n = 1; n <= 8; ++n) {
        for (std::uint64_t seed = 1; seed <= 50; ++seed) {
            const auto r = fleet_test::reference_run(ids(n), 4, 60, seed);
            EXPECT_EQ(r.solved, 4u) << n << " robots, seed " << seed;
            EXPECT_EQ(r.docked, 4 * n) << n << " robots, seed " << seed;
            EXPECT_EQ(r.stops, 4 * n) << n << " robots, seed " << seed;
        }
    }
}

TEST(FleetController, TheFactoryMakesOne) {
    auto c = i2a::dds_app::make_fleet_controller();
    ASSERT_NE(c, nullptr);
    EXPECT_EQ(c->set_instruction("dock"), "");
    EXPECT_STREQ(i2a::dds_app::fleet_environment_kind, "fleet");
    EXPECT_NE(std::string(i2a::dds_app::fleet_vocabulary()).find("'wait [N]'"), std::string::npos);
}

}  // namespace
