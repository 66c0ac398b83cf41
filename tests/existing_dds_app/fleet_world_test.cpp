// Unit: the fleet simulator's warehouse rules (pure logic, no DDS).
#include "fleet_world.hpp"

#include <gtest/gtest.h>

#include <set>
#include <stdexcept>

namespace {

using fleet::East;
using fleet::FleetWorld;
using fleet::North;
using fleet::South;
using fleet::Stay;
using fleet::West;

FleetWorld world_of(std::size_t robots, std::uint64_t horizon = 60, std::uint64_t seed = 1) {
    std::vector<std::string> ids;
    for (std::size_t k = 0; k < robots; ++k) ids.push_back("r" + std::to_string(k));
    return FleetWorld({ids, horizon, seed});
}

TEST(FleetWorld, EpisodeStartsDependOnSeedAndEpisodeOnly) {
    FleetWorld a = world_of(8, 60, 7), b = world_of(8, 60, 7), c = world_of(8, 60, 8);
    std::set<std::vector<int>> starts;
    for (std::uint64_t e = 0; e < 5; ++e) {
        a.reset(e);
        b.reset(e);
        c.reset(e);
        std::vector<int> cells;
        std::set<std::pair<int, int>> distinct;
        for (std::size_t k = 0; k < a.size(); ++k) {
            const auto& r = a.robot(k);
            EXPECT_EQ(r.x, b.robot(k).x);
            EXPECT_EQ(r.y, b.robot(k).y);
            EXPECT_EQ(r.battery_permille, b.robot(k).battery_permille);
            EXPECT_TRUE(fleet::drivable(r.x, r.y));
            EXPECT_LT(r.y, 6);  // among the racks, north of the docks
            EXPECT_GE(r.battery_permille, 500);
            EXPECT_LT(r.battery_permille, 1000);
            EXPECT_FALSE(r.docked);
            distinct.emplace(r.x, r.y);
            cells.push_back(r.x * 100 + r.y);
        }
        EXPECT_EQ(distinct.size(), a.size());
        starts.insert(cells);
        std::vector<int> other;
        for (std::size_t k = 0; k < c.size(); ++k) other.push_back(c.robot(k).x * 100 + c.robot(k).y);
        EXPECT_NE(cells, other) << "seed 8 starts like seed 7 in episode " << e;
    }
    EXPECT_EQ(starts.size(), 5u) << "every episode starts differently";
}

TEST(FleetWorld, DocksGoToRobotsInTheOrderNamed) {
    FleetWorld w = world_of(8);
    for (std::size_t k = 0; k < 8; ++k) {
        EXPECT_EQ(w.robot(k).dock_x, static_cast<int>(2 * k));
        EXPECT_EQ(w.robot(k).dock_y, 9);
    }
}

TEST(FleetWorld, RacksWallsAndEmptyBatteriesRefuseAMove) {
    FleetWorld w = world_of(1);
    w.place(0, 0, 1);  // west aisle, a rack to the east
    w.step({East});
    EXPECT_EQ(w.robot(0).x, 0);
    EXPECT_TRUE(w.robot(0).bumped);
    EXPECT_FLOAT_EQ(w.robot(0).reward, -0.25f);
    w.step({West});  // the west wall
    EXPECT_EQ(w.robot(0).x, 0);
    EXPECT_TRUE(w.robot(0).bumped);
    w.step({South});
    EXPECT_EQ(w.robot(0).y, 2);
    EXPECT_FALSE(w.robot(0).bumped);
    EXPECT_FLOAT_EQ(w.robot(0).reward, -0.05f);
    EXPECT_EQ(w.robot(0).battery_permille, 1000 - 2 - 2 - 10);

    w.place(0, 0, 6, 9);  // less than one move's charge
    w.step({South});
    EXPECT_EQ(w.robot(0).y, 6);
    EXPECT_TRUE(w.robot(0).bumped);
}

TEST(FleetWorld, TheRobotNamedFirstWinsAContestedCell) {
    FleetWorld w = world_of(3);
    w.place(0, 3, 6);
    w.place(1, 5, 6);
    w.place(2, 8, 8);
    w.step({East, West, Stay});  // both want (4, 6)
    EXPECT_EQ(w.robot(0).x, 4);
    EXPECT_FALSE(w.robot(0).bumped);
    EXPECT_EQ(w.robot(1).x, 5);
    EXPECT_TRUE(w.robot(1).bumped);
    EXPECT_FALSE(w.robot(2).bumped);
}

TEST(FleetWorld, RobotsFollowEachOtherButNeverSwap) {
    FleetWorld w = world_of(3);
    w.place(0, 3, 6);
    w.place(1, 4, 6);
    w.place(2, 5, 6);
    w.step({East, East, East});  // a train: each follows the one ahead
    EXPECT_EQ(w.robot(0).x, 4);
    EXPECT_EQ(w.robot(1).x, 5);
    EXPECT_EQ(w.robot(2).x, 6);
    EXPECT_FALSE(w.robot(0).bumped || w.robot(1).bumped || w.robot(2).bumped);

    w.step({East, West, Stay});  // 0 and 1 would swap places
    EXPECT_EQ(w.robot(0).x, 4);
    EXPECT_EQ(w.robot(1).x, 5);
    EXPECT_TRUE(w.robot(0).bumped);
    EXPECT_TRUE(w.robot(1).bumped);

    w.step({East, East, Stay});  // 2 stays, so 1 cannot move, so neither can 0
    EXPECT_EQ(w.robot(0).x, 4);
    EXPECT_EQ(w.robot(1).x, 5);
    EXPECT_TRUE(w.robot(0).bumped);
    EXPECT_TRUE(w.robot(1).bumped);
    EXPECT_FALSE(w.robot(2).bumped);
}

TEST(FleetWorld, DockingRewardsChargesAndSolves) {
    FleetWorld w = world_of(2, 10);
    w.place(0, 0, 8, 500);
    w.place(1, 2, 9, 500);  // already on its dock
    EXPECT_FALSE(w.solved());
    w.step({South, Stay});
    EXPECT_TRUE(w.robot(0).docked);
    EXPECT_FLOAT_EQ(w.robot(0).reward, 10.0f);
    EXPECT_EQ(w.robot(0).battery_permille, 500 - 10 + 50);
    EXPECT_FLOAT_EQ(w.robot(1).reward, 0.0f);
    EXPECT_TRUE(w.solved());
    EXPECT_TRUE(w.done());
    EXPECT_DOUBLE_EQ(w.score(), 10.0);
    w.step({North, Stay});  // leaving the dock costs what arriving earned
    EXPECT_FALSE(w.robot(0).docked);
    EXPECT_FLOAT_EQ(w.robot(0).reward, -10.05f);
    EXPECT_FALSE(w.solved());
}

TEST(FleetWorld, TheHorizonEndsAnEpisode) {
    FleetWorld w = world_of(1, 3);
    for (int i = 0; i < 3; ++i) {
        EXPECT_FALSE(w.done());
        w.step({Stay});
    }
    EXPECT_TRUE(w.done());
    EXPECT_FALSE(w.solved());
    EXPECT_EQ(w.moves(), 3u);
    w.reset(1);
    EXPECT_EQ(w.moves(), 0u);
    EXPECT_FALSE(w.done());
}

TEST(FleetWorld, ObservationShowsTheRobotItsNeighboursAndTheMap) {
    FleetWorld w = world_of(2, 60);
    w.place(0, 3, 1, 570);
    w.place(1, 3, 2);
    std::vector<float> f;
    std::vector<std::uint8_t> map;
    std::string text;
    w.observe(0, f, map, text);
    ASSERT_EQ(f.size(), static_cast<std::size_t>(fleet::feature_count));
    EXPECT_EQ(f[fleet::X], 3.0f);
    EXPECT_EQ(f[fleet::Y], 1.0f);
    EXPECT_EQ(f[fleet::DockX], 0.0f);
    EXPECT_EQ(f[fleet::DockY], 9.0f);
    EXPECT_FLOAT_EQ(f[fleet::Battery], 0.57f);
    EXPECT_EQ(f[fleet::Docked], 0.0f);
    EXPECT_EQ(f[fleet::BlockedNorth], 0.0f);
    EXPECT_EQ(f[fleet::BlockedEast], 1.0f);   // rack
    EXPECT_EQ(f[fleet::BlockedSouth], 1.0f);  // robot 1
    EXPECT_EQ(f[fleet::BlockedWest], 1.0f);   // rack
    EXPECT_EQ(f[fleet::FleetDocked], 0.0f);
    EXPECT_EQ(f[fleet::StepsLeft], 1.0f);
    ASSERT_EQ(map.size(), static_cast<std::size_t>(fleet::floor_width * fleet::floor_height));
    EXPECT_EQ(map[1 * 16 + 3], fleet::ThisRobot);
    EXPECT_EQ(map[2 * 16 + 3], fleet::OtherRobot);
    EXPECT_EQ(map[1 * 16 + 1], fleet::Rack);
    EXPECT_EQ(map[0], fleet::Aisle);
    EXPECT_EQ(map[9 * 16 + 0], fleet::DockCell);
    EXPECT_EQ(text, "robot 'r0' at (3, 1), battery 57%, dock (0, 9), not docked; fleet 0/2 docked; move 0 of 60");
    w.observe(1, f, map, text);
    EXPECT_EQ(f[fleet::BlockedNorth], 1.0f);
    EXPECT_EQ(map[1 * 16 + 3], fleet::OtherRobot);
    EXPECT_EQ(map[2 * 16 + 3], fleet::ThisRobot);
}

TEST(FleetWorld, BadSetUpIsNamed) {
    EXPECT_THROW(FleetWorld({{}, 60, 1}), std::invalid_argument);
    EXPECT_THROW(FleetWorld({{"a", "b", "c", "d", "e", "f", "g", "h", "i"}, 60, 1}), std::invalid_argument);
    EXPECT_THROW(FleetWorld({{"a", "a"}, 60, 1}), std::invalid_argument);
    EXPECT_THROW(FleetWorld({{"a"}, 0, 1}), std::invalid_argument);
    FleetWorld w = world_of(2);
    EXPECT_THROW(w.step({Stay}), std::invalid_argument);
    EXPECT_THROW(w.place(0, 1, 1), std::invalid_argument);
    w.place(0, 0, 0);
    try {
        w.place(1, 0, 0);
        FAIL() << "placed two robots on one cell";
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "cell (0, 0) holds another robot");
    }
}

}  // namespace
