// fleet — the lock-step loop: observations out, every robot's action (or the deadline) back, one move.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cyclone_link.hpp"
#include "fleet_world.hpp"
#include "options.hpp"

namespace fleet {

struct Summary {
    std::uint64_t episodes = 0;
    std::uint64_t solved = 0;
    std::uint64_t steps = 0;    ///< lock-step rounds: one observation per robot, one action back
    std::uint64_t moves = 0;    ///< joint moves applied (an episode of k moves has k + 1 steps)
    std::uint64_t missed = 0;   ///< robot-steps whose action did not come before the deadline
    std::uint64_t refused = 0;  ///< actions ignored: another episode or step, a repeat, an unknown robot, no move
    std::uint64_t docked = 0;   ///< robots on their docks when their episode ended
    std::uint64_t robot_episodes = 0;
    double score = 0.0;              ///< summed reward of every robot and episode
    double steps_per_s = 0.0;        ///< (steps - 1) / (time of the last step - time of the first)
    std::uint64_t instructions = 0;  ///< seen with --watch
    std::uint64_t stop_events = 0;   ///< seen with --watch
    std::vector<std::uint64_t> episode_steps;
    bool gave_up = false;  ///< ended early: `give_up` steps in a row without any action
    bool interrupted = false;
};

/// Runs `options.episodes` episodes of `world` over `link`; every line worth a log goes to `log`.
/// `stop_requested` is polled once per step (a signal handler's flag). Throws DdsError.
Summary run_lockstep(const Options& options, FleetWorld& world, CycloneLink& link,
                     const std::function<void(const std::string&)>& log, const std::function<bool()>& stop_requested);

/// "fleet_sim: 3 episodes (3 solved), 75 steps, ..." or, with `json`, one JSON object.
std::string format_summary(const Summary& summary, std::size_t robots, bool json);

}  // namespace fleet
