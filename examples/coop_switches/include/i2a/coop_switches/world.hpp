// i2a — coop_switches: the grid, its rooms, the door and the switches.
//
//   x grows east (right), y grows south (down); (0,0) is the north-west corner.
//
//   start room            wall (x = wall_x)   exit room
//   x 0 .. wall_x-1       door rows open       x wall_x+1 .. width-1
//   . . S . . S .         #                    . . .
//   . a . . . . .         #                    . . .
//   . . S . . . a         D  <- door           . . .
//   . . . a . S .         D                    . . .
//   . . S . . . .         #                    . . .
//
// The start room is square (side odd, at least 5, growing with sqrt(8 N)); switches sit on the
// cells whose x and y are both even, so two switches are never side by side and the odd rows stay
// free: agents standing on switches can never wall anyone in. The door has 1 + (N-1)/8 rows in the
// middle of the wall; the exit room is wide enough that N agents fit without anyone standing next
// to the door.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace i2a::coop {

struct Cell {
    int x = 0;
    int y = 0;
    friend bool operator==(Cell a, Cell b) noexcept { return a.x == b.x && a.y == b.y; }
    friend bool operator!=(Cell a, Cell b) noexcept { return !(a == b); }
};

/// Manhattan distance.
int manhattan(Cell a, Cell b) noexcept;

/// The fixed part of a puzzle: the grid, the door, the switches and where the agents start.
struct Layout {
    int width = 0;
    int height = 0;
    int wall_x = 0;              ///< the wall's column; the start room is x < wall_x, the exit room x > wall_x
    int door_y0 = 0;             ///< the door's first row (inclusive)
    int door_y1 = 0;             ///< the door's last row (inclusive)
    std::vector<Cell> switches;  ///< switch k is switches[k]
    std::vector<Cell> starts;    ///< agent i starts on starts[i]

    bool inside(Cell c) const noexcept { return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height; }
    bool is_door(Cell c) const noexcept { return c.x == wall_x && c.y >= door_y0 && c.y <= door_y1; }
    bool in_start_room(Cell c) const noexcept { return inside(c) && c.x < wall_x; }
    bool in_exit_room(Cell c) const noexcept { return inside(c) && c.x > wall_x; }
    /// Inside the grid and not the wall; a door cell only when the door is open.
    bool walkable(Cell c, bool door_open) const noexcept {
        return inside(c) && (c.x != wall_x || (door_open && is_door(c)));
    }
    /// The switch on `c`, or -1.
    int switch_at(Cell c) const noexcept;
    std::size_t cells() const noexcept { return static_cast<std::size_t>(width) * static_cast<std::size_t>(height); }
    std::size_t index(Cell c) const noexcept {
        return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(c.x);
    }
};

/// The geometry for `agents` agents (no switches or starts yet). Throws i2a::ConfigError (`agents`)
/// outside 2..32.
Layout layout_geometry(std::size_t agents);

/// The geometry for `agents` with switches and starts drawn from `seed`: the same seed gives the
/// same layout on every platform (the generator is the project's own, not <random>'s).
/// Throws i2a::ConfigError (`agents`) outside 2..32.
Layout make_layout(std::size_t agents, std::uint64_t seed);

/// Throws i2a::Error saying what is wrong when `layout` cannot host `agents` agents: a wall or
/// door outside the grid, no room on either side of the wall, a switch or start count other than
/// `agents`, a switch or start on the wall or outside the grid, two switches or two starts on one
/// cell. (Generated layouts keep switches and starts in the start room; hand-made ones, e.g. for
/// tests, may put them anywhere off the wall.)
void check_layout(const Layout& layout, std::size_t agents);

}  // namespace i2a::coop
