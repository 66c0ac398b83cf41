// i2a — coop_switches: what one agent observes, as text (for planners and the scripted controller)
// and as a fixed-size feature vector (for a learned controller).
//
// The text state, six lines (agent 3 of a 4-agent puzzle from seed 3, at the start):
//
//   step 0 of 84. you are agent_3 (agent 3 of 4) at (1,6) in the start room, not on a switch.
//   door: closed, cells (7,3) to (7,3). switches occupied: 0 of 4. agents at the exit: 0 of 4.
//   switches: 0 at (6,2) free; 1 at (2,0) free; 2 at (2,4) free; 3 at (0,4) free.
//   exit: the exit room, x 8 to 10, y 0 to 6, east of the door.
//   agents: agent_0 at (4,3); agent_1 at (3,5); agent_2 at (2,1); agent_3 at (1,6).
//   grid: 11 by 7 cells, wall at x 7 except the door; up is y-1, down y+1, left x-1, right x+1.
//
// A switch someone stands on names that agent instead of "free"; the first line ends with
// "on switch K." for an agent on one, and says "in the exit room" there.
//
// Everything a planner or the scripted controller needs is in it, so both can run in another
// process than the environment: parse_text_state() gives it back as a CoopView.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/coop_switches/world.hpp"

namespace i2a::coop {

/// One agent's view of the puzzle: the layout (without starts), everyone's cell and the door.
struct CoopView {
    std::uint64_t step = 0;
    std::uint64_t horizon = 0;
    std::size_t self = 0;  ///< the observing agent's index
    Layout layout;         ///< starts are not part of a view (left empty)
    bool door_open = false;
    std::vector<std::string> names;  ///< agent names, index order
    std::vector<Cell> agents;        ///< agent cells, index order

    Cell position() const { return agents.at(self); }
    /// The agent standing on switch k, or -1.
    int occupant(std::size_t k) const;
    /// Switches with an agent on them.
    std::size_t switches_occupied() const;
    /// Agents in the exit room.
    std::size_t agents_at_exit() const;
    /// Whether another agent than `except` (default: the observer) stands on `c`.
    bool occupied_by_other(Cell c) const { return occupied_by_other(c, self); }
    bool occupied_by_other(Cell c, std::size_t except) const;
};

/// The text state of `view` (the format above). Allocates the string.
std::string render_text_state(const CoopView& view);

/// The result of parsing a text state: a view, or why not.
struct ParsedView {
    std::optional<CoopView> view;
    std::string error;  ///< names the line and the item that did not parse
};

/// Reads a text state written by render_text_state. Never throws for bad text (it says why in
/// `error`); the view it gives is consistent (agent and switch counts match, cells on the grid).
ParsedView parse_text_state(std::string_view text);

/// The feature vector (EnvironmentInfo::feature_dim = feature::count), indices below. Positions
/// are divided by the grid's width-1 / height-1, offsets by width / height, counts by the number
/// of agents N, so that every value lies in [-1, 1].
namespace feature {
inline constexpr std::size_t own_x = 0;                ///< x / (width-1)
inline constexpr std::size_t own_y = 1;                ///< y / (height-1)
inline constexpr std::size_t in_exit_room = 2;         ///< 1 in the exit room
inline constexpr std::size_t on_switch = 3;            ///< 1 standing on a switch
inline constexpr std::size_t own_switch = 4;           ///< (k+1) / N standing on switch k, else 0
inline constexpr std::size_t door_open = 5;            ///< 1 once the door is open
inline constexpr std::size_t switches_occupied = 6;    ///< occupied switches / N
inline constexpr std::size_t agents_at_exit = 7;       ///< agents in the exit room / N
inline constexpr std::size_t free_switch_dx = 8;       ///< to the nearest switch nobody stands on: dx / width
inline constexpr std::size_t free_switch_dy = 9;       ///< ... dy / height (both 0 when every switch is taken)
inline constexpr std::size_t free_switch_exists = 10;  ///< 1 when a switch is free
inline constexpr std::size_t exit_dx = 11;             ///< from the start room to the nearest door cell: dx / width
inline constexpr std::size_t exit_dy = 12;             ///< ... dy / height (both 0 in the exit room)
inline constexpr std::size_t time_fraction = 13;       ///< step / horizon
/// 25 values from here: the 5x5 cells around the agent, row by row from (x-2, y-2) to (x+2, y+2):
/// 1 wall, grid edge or closed door; 0.5 another agent; 0.25 a switch nobody stands on; 0 floor.
inline constexpr std::size_t window = 14;
inline constexpr std::size_t count = window + 25;
}  // namespace feature

/// Fills `out` (resized to feature::count) from `view`.
void fill_features(const CoopView& view, std::vector<float>& out);

}  // namespace i2a::coop
