// Shortest paths on the grid of a view, shared by the scripted controller and the planner.
// Private to i2a_coop_switches.
#pragma once

#include <cstddef>
#include <vector>

#include "i2a/coop_switches/environment.hpp"
#include "i2a/coop_switches/view.hpp"

namespace i2a::coop::nav {

inline constexpr int unreachable = -1;

/// Which other agents are obstacles for the observer: `blocks[j]` (the observer's own entry is
/// ignored). Empty: nobody blocks.
using Blockers = std::vector<bool>;

/// Steps from every cell to the nearest of `goals` (indexed by Layout::index; unreachable = -1),
/// over the cells walkable with the view's door, around the agents `blocks` names (goals under
/// them are no goals).
std::vector<int> distances(const CoopView& v, const std::vector<Cell>& goals, const Blockers& blocks);

/// The depth of every exit-room cell: steps from the door through the exit room (walls only;
/// -1 outside the exit room).
std::vector<int> exit_depth(const Layout& l);

/// Exit-room cells no other agent stands on, deeper than `than` (-1: all of them).
std::vector<Cell> free_exit_cells(const CoopView& v, const std::vector<int>& depth, int than);

/// The observer is in the exit room and no free exit-room cell lies deeper than its own: where
/// "go to the exit" is complete.
bool parked_at_exit(const CoopView& v);

/// The move toward the nearest of `goals`: along a shortest path around the agents `blocks`
/// names, waiting when the next cell holds an agent it does not name (that one is expected to
/// make way); with no such path, one step that shortens the path through everyone if that cell
/// is free. `prefer` rotates the order in which equal moves are tried (agents given different
/// values spread out). Sets `blocked` when no move helps.
Move toward(const CoopView& v, const std::vector<Cell>& goals, const Blockers& blocks, std::size_t prefer,
            bool& blocked);

/// A free neighbouring cell that does not lengthen the path to `goals` by more than one step,
/// or Stay. `prefer` rotates the choice.
Move sidestep(const CoopView& v, const std::vector<Cell>& goals, std::size_t prefer);

}  // namespace i2a::coop::nav
