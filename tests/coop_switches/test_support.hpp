// Small hand-made layouts and helpers shared by the coop_switches tests.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "i2a/coop_switches/environment.hpp"

namespace i2a::coop::test {

inline CoopSwitchesConfig config(std::size_t agents) {
    CoopSwitchesConfig c;
    c.agents = agents;
    c.seed = 1;
    return c;
}

/// A layout from its parts (check_layout decides whether it is one).
inline Layout layout(int width, int height, int wall_x, int door_y, std::vector<Cell> switches,
                     std::vector<Cell> starts) {
    Layout l;
    l.width = width;
    l.height = height;
    l.wall_x = wall_x;
    l.door_y0 = l.door_y1 = door_y;
    l.switches = std::move(switches);
    l.starts = std::move(starts);
    return l;
}

/// Two agents:     x 0 1 2 3 4 5 6
///                 y0 s a . # . . .
///                 y1 . . . D . . .     wall x = 3, door (3,1)
///                 y2 s b . # . . .
inline Layout two_room_layout() { return layout(7, 3, 3, 1, {{0, 0}, {0, 2}}, {{1, 0}, {1, 2}}); }

/// two_room_layout with agent 1 already on its switch: the door opens when agent 0 reaches its own.
inline Layout one_switch_to_go() {
    Layout l = two_room_layout();
    l.starts[1] = l.switches[1];
    return l;
}

/// `n` (up to 3) agents in a start room 5 wide and 3 high, switches along its east side
/// (4,0), (4,1), (4,2); wall x = 5, door (5,1); the exit room is x 6 to 8. Starts (0,0), (0,1), (0,2).
inline Layout open_layout(std::size_t n) {
    Layout l = layout(9, 3, 5, 1, {}, {});
    for (std::size_t i = 0; i < n; ++i) {
        l.switches.push_back({4, static_cast<int>(i)});
        l.starts.push_back({0, static_cast<int>(i)});
    }
    return l;
}

/// open_layout(3) with everyone starting on a switch (so the door opens after the first step):
/// agents 0 and 1 in front of the door at (4,1) and (3,1), agent 2 in the far corner (0,0).
inline Layout everyone_on_a_switch() {
    Layout l = open_layout(3);
    l.starts = {{4, 1}, {3, 1}, {0, 0}};
    l.switches = l.starts;
    return l;
}

/// One discrete action per agent.
inline std::vector<msg::Action> actions(const std::vector<std::int32_t>& moves) {
    std::vector<msg::Action> out(moves.size());
    for (std::size_t i = 0; i < moves.size(); ++i) {
        out[i].has_discrete = true;
        out[i].discrete = moves[i];
    }
    return out;
}

/// A figure of the environment's summary (NaN-free: -1e9 when absent, which no test expects).
inline double figure(const agent::Environment& env, const std::string& name) {
    for (const auto& [k, v] : env.summary()) {
        if (k == name) return v;
    }
    return -1e9;
}

}  // namespace i2a::coop::test
