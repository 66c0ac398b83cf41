// fleet — the warehouse floor and what the simulator puts in each observation.
//
// Plain C++ with no DDS and no i2a: this is the simulator's own published interface, documented in
// the README (feature indices, map image codes, action numbers). A controller written against it
// needs nothing else from the simulator.
#pragma once

#include <array>
#include <cstdint>

namespace fleet {

/// The floor: '.' aisle, '#' shelf rack, 'D' charging dock. Row 0 is the north wall side; x grows
/// eastwards, y southwards. Dock k (k-th 'D' from the west) belongs to the k-th robot named on the
/// command line.
inline constexpr int floor_width = 16;
inline constexpr int floor_height = 10;
inline constexpr std::array<const char*, floor_height> floor_plan = {
    "................",  //
    ".##.##.##.##.##.",  //
    ".##.##.##.##.##.",  //
    "................",  //
    ".##.##.##.##.##.",  //
    ".##.##.##.##.##.",  //
    "................",  //
    "................",  //
    "................",  //
    "D.D.D.D.D.D.D.D.",  //
};
inline constexpr int max_robots = 8;  ///< one per dock

/// Whether (x, y) is on the floor and not a rack.
constexpr bool drivable(int x, int y) noexcept {
    return x >= 0 && y >= 0 && x < floor_width && y < floor_height && floor_plan[y][x] != '#';
}

/// Discrete actions (Action.discrete). 0 is the no-op applied to a robot whose action is missing.
enum Move : std::int32_t { Stay = 0, North = 1, East = 2, South = 3, West = 4 };
inline constexpr std::int32_t move_count = 5;

/// The change of column and row a move makes.
constexpr int dx(std::int32_t move) noexcept { return move == East ? 1 : move == West ? -1 : 0; }
constexpr int dy(std::int32_t move) noexcept { return move == South ? 1 : move == North ? -1 : 0; }

/// Indices into Observation.features (feature_count floats).
enum Feature : int {
    X = 0,             ///< the robot's column, 0..floor_width-1
    Y = 1,             ///< its row, 0..floor_height-1
    DockX = 2,         ///< its dock's column
    DockY = 3,         ///< its dock's row
    Battery = 4,       ///< state of charge, 0..1
    Docked = 5,        ///< 1 when it stands on its own dock
    BlockedNorth = 6,  ///< 1 when the neighbouring cell is a wall, a rack or another robot
    BlockedEast = 7,
    BlockedSouth = 8,
    BlockedWest = 9,
    Bumped = 10,       ///< 1 when its last move was refused (wall, rack, robot, empty battery)
    FleetDocked = 11,  ///< share of the fleet standing on their docks, 0..1
    StepsLeft = 12,    ///< moves left before the horizon, as a share of the horizon, 0..1
    feature_count = 13,
};

/// Pixel values of the map image (GRAY8, floor_width x floor_height, row-major, one pixel per cell).
enum Cell : std::uint8_t {
    Aisle = 0,
    DockCell = 64,  ///< a dock nobody stands on
    OtherRobot = 128,
    ThisRobot = 200,  ///< the robot the observation is for
    Rack = 255,
};

}  // namespace fleet
