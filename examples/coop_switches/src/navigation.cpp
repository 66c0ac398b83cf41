// Breadth-first distances on the grid and the moves the scripted controller makes from them.
#include "navigation.hpp"

#include <array>
#include <deque>

namespace i2a::coop::nav {

namespace {

constexpr std::array<Move, 4> moves = {Move::Up, Move::Right, Move::Down, Move::Left};

// Breadth-first from `sources` over cells for which `open(cell)` holds.
template <typename Open>
std::vector<int> bfs(const Layout& l, const std::vector<Cell>& sources, Open open) {
    std::vector<int> d(l.cells(), unreachable);
    std::deque<Cell> queue;
    for (const Cell s : sources) {
        if (!open(s) || d[l.index(s)] == 0) continue;
        d[l.index(s)] = 0;
        queue.push_back(s);
    }
    while (!queue.empty()) {
        const Cell c = queue.front();
        queue.pop_front();
        for (const Move m : moves) {
            const Cell n = moved(c, m);
            if (!l.inside(n) || d[l.index(n)] != unreachable || !open(n)) continue;
            d[l.index(n)] = d[l.index(c)] + 1;
            queue.push_back(n);
        }
    }
    return d;
}

int at(const Layout& l, const std::vector<int>& d, Cell c) { return l.inside(c) ? d[l.index(c)] : unreachable; }

bool free_cell(const CoopView& v, Cell c) { return v.layout.walkable(c, v.door_open) && !v.occupied_by_other(c); }

}  // namespace

std::vector<int> distances(const CoopView& v, const std::vector<Cell>& goals, const Blockers& blocks) {
    std::vector<bool> blocked(v.layout.cells(), false);
    for (std::size_t j = 0; j < v.agents.size() && j < blocks.size(); ++j) {
        if (j != v.self && blocks[j] && v.layout.inside(v.agents[j])) blocked[v.layout.index(v.agents[j])] = true;
    }
    return bfs(v.layout, goals,
               [&](Cell c) { return v.layout.walkable(c, v.door_open) && !blocked[v.layout.index(c)]; });
}

std::vector<int> exit_depth(const Layout& l) {
    std::vector<Cell> inside_door;
    for (int y = l.door_y0; y <= l.door_y1; ++y) inside_door.push_back({l.wall_x + 1, y});
    std::vector<int> d = bfs(l, inside_door, [&](Cell c) { return l.in_exit_room(c); });
    for (int& x : d) x = x == unreachable ? unreachable : x + 1;
    return d;
}

std::vector<Cell> free_exit_cells(const CoopView& v, const std::vector<int>& depth, int than) {
    std::vector<Cell> out;
    const Layout& l = v.layout;
    for (int y = 0; y < l.height; ++y) {
        for (int x = l.wall_x + 1; x < l.width; ++x) {
            const Cell c{x, y};
            if (at(l, depth, c) > than && !v.occupied_by_other(c)) out.push_back(c);
        }
    }
    return out;
}

bool parked_at_exit(const CoopView& v) {
    const Cell me = v.position();
    if (!v.layout.in_exit_room(me)) return false;
    const std::vector<int> depth = exit_depth(v.layout);
    return free_exit_cells(v, depth, at(v.layout, depth, me)).empty();
}

Move toward(const CoopView& v, const std::vector<Cell>& goals, const Blockers& blocks, std::size_t prefer,
            bool& blocked) {
    blocked = false;
    const Layout& l = v.layout;
    const Cell me = v.position();
    const std::vector<int> around = distances(v, goals, blocks);
    const int here = at(l, around, me);
    if (here == 0) return Move::Stay;
    if (here > 0) {
        bool waiting = false;
        for (std::size_t r = 0; r < moves.size(); ++r) {
            const Move m = moves[(r + prefer) % moves.size()];
            const Cell n = moved(me, m);
            if (at(l, around, n) != here - 1) continue;
            if (!v.occupied_by_other(n)) return m;
            waiting = true;  // an agent that should make way stands there
        }
        if (waiting) return Move::Stay;
    }
    // No way around: shorten the path through everyone where the next cell is free.
    const std::vector<int> through = distances(v, goals, Blockers{});
    const int far = at(l, through, me);
    if (far > 0) {
        for (std::size_t r = 0; r < moves.size(); ++r) {
            const Move m = moves[(r + prefer) % moves.size()];
            const Cell n = moved(me, m);
            const int d = at(l, through, n);
            if (d != unreachable && d < far && free_cell(v, n)) return m;
        }
    }
    blocked = true;
    return Move::Stay;
}

Move sidestep(const CoopView& v, const std::vector<Cell>& goals, std::size_t prefer) {
    const Layout& l = v.layout;
    const Cell me = v.position();
    const std::vector<int> through = distances(v, goals, Blockers{});
    const int far = at(l, through, me);
    // Best: a free cell no farther from the goal; then one step farther; off switches before on
    // them (a switch may be where the agent that needs the way is going).
    Move best = Move::Stay;
    int best_rank = 4;
    for (std::size_t r = 0; r < moves.size(); ++r) {
        const Move m = moves[(r + prefer) % moves.size()];
        const Cell n = moved(me, m);
        const int d = at(l, through, n);
        if (!free_cell(v, n) || d == unreachable || d > far + 1) continue;
        const int rank = (d > far ? 1 : 0) + (l.switch_at(n) >= 0 ? 2 : 0);
        if (rank < best_rank) {
            best = m;
            best_rank = rank;
        }
    }
    return best;
}

}  // namespace i2a::coop::nav
