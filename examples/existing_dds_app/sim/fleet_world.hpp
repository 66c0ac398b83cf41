// fleet — a small warehouse: robots drive along the aisles between shelf racks to their charging docks.
//
// Deterministic: the start of episode e depends only on the seed and e, and a step depends only on
// the state and the joint move. No DDS and no i2a in here; fleet_sim.cpp puts it on the wire.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fleet_layout.hpp"

namespace fleet {

struct WorldOptions {
    std::vector<std::string> robots;  ///< robot ids, 1..max_robots; robot k owns dock k
    std::uint64_t horizon = 60;       ///< moves per episode before it ends unsolved
    std::uint64_t seed = 1;
};

struct Robot {
    int x = 0;
    int y = 0;
    int dock_x = 0;
    int dock_y = 0;
    int battery_permille = 1000;
    bool docked = false;
    bool bumped = false;  ///< its last move was refused
    float reward = 0.0f;  ///< of the last move
};

/// Moves and charging rules (also in the README):
/// - a move into a wall or rack, or with an empty battery, is refused (bumped, -0.2);
/// - two robots heading for the same cell: the one named first gets it, the other is bumped;
/// - a robot may follow one that leaves its cell in the same move, but two robots never swap;
/// - every move costs 1 % of charge (staying 0.2 %); a robot on its dock charges 5 % per step;
/// - reward per robot and move: +10 on arriving at its dock, -10 on leaving it, -0.05 while away
///   from it, -0.2 when bumped. The episode is solved when every robot stands on its dock.
class FleetWorld {
  public:
    /// Throws std::invalid_argument for no robots, more than max_robots, an empty or repeated id,
    /// or a zero horizon.
    explicit FleetWorld(WorldOptions options);

    /// Starts episode `episode`: robots on distinct aisle cells north of the docks, charge 50..99 %.
    void reset(std::uint64_t episode);
    /// Applies one joint move (`moves[k]` for robot k, a Move; anything else counts as Stay).
    /// Throws std::invalid_argument when moves.size() differs from the number of robots.
    void step(const std::vector<std::int32_t>& moves);
    /// Puts robot k on (x, y) with `battery_permille` charge, for a hand-made start (tests, demos).
    /// Throws std::invalid_argument for a rack, a cell off the floor or one another robot holds.
    void place(std::size_t k, int x, int y, int battery_permille = 1000);

    /// Robot k's view: `features` (feature_count floats), the GRAY8 map `image`
    /// (floor_width x floor_height) and a one-line text state. Reuses the buffers.
    void observe(std::size_t k, std::vector<float>& features, std::vector<std::uint8_t>& image,
                 std::string& text) const;

    bool solved() const noexcept { return docked_count() == robots_.size(); }
    /// Solved, or the horizon reached.
    bool done() const noexcept { return solved() || moves_ >= options_.horizon; }
    std::uint64_t moves() const noexcept { return moves_; }
    std::size_t docked_count() const noexcept;
    /// The episode's summed reward over all robots.
    double score() const noexcept { return score_; }

    std::size_t size() const noexcept { return robots_.size(); }
    const Robot& robot(std::size_t k) const { return robots_.at(k); }
    const std::string& id(std::size_t k) const { return options_.robots.at(k); }
    const WorldOptions& options() const noexcept { return options_; }

  private:
    bool occupied_by_other(int x, int y, std::size_t k) const noexcept;

    WorldOptions options_;
    std::vector<Robot> robots_;
    std::uint64_t moves_ = 0;
    double score_ = 0.0;
};

}  // namespace fleet
