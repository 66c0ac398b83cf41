#include "fleet_world.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <utility>

namespace fleet {

namespace {

constexpr int move_cost = 10;  // permille
constexpr int stay_cost = 2;
constexpr int charge_rate = 50;
constexpr int full_charge = 1000;
constexpr float arrive_reward = 10.0f;
constexpr float away_penalty = -0.05f;
constexpr float bump_penalty = -0.2f;
constexpr int start_rows = 6;  // robots start in rows 0..5, among the racks

// splitmix64: a tiny, well-mixed generator, so an episode's start depends on (seed, episode) alone.
std::uint64_t mix(std::uint64_t& state) noexcept {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
}

std::vector<std::pair<int, int>> docks() {
    std::vector<std::pair<int, int>> out;
    for (int y = 0; y < floor_height; ++y)
        for (int x = 0; x < floor_width; ++x)
            if (floor_plan[y][x] == 'D') out.emplace_back(x, y);
    return out;
}

}  // namespace

FleetWorld::FleetWorld(WorldOptions options) : options_(std::move(options)) {
    const std::size_t n = options_.robots.size();
    if (n == 0) throw std::invalid_argument("no robots");
    if (n > static_cast<std::size_t>(max_robots))
        throw std::invalid_argument(std::to_string(n) + " robots, but the floor has " + std::to_string(max_robots) +
                                    " docks");
    if (options_.horizon == 0) throw std::invalid_argument("the horizon must be at least one move");
    std::set<std::string> seen;
    for (const std::string& id : options_.robots) {
        if (id.empty()) throw std::invalid_argument("an empty robot id");
        if (!seen.insert(id).second) throw std::invalid_argument("robot id '" + id + "' given twice");
    }
    robots_.resize(n);
    const auto dock_cells = docks();
    for (std::size_t k = 0; k < n; ++k) {
        robots_[k].dock_x = dock_cells[k].first;
        robots_[k].dock_y = dock_cells[k].second;
    }
    reset(0);
}

void FleetWorld::reset(std::uint64_t episode) {
    std::vector<std::pair<int, int>> cells;
    for (int y = 0; y < start_rows; ++y)
        for (int x = 0; x < floor_width; ++x)
            if (drivable(x, y)) cells.emplace_back(x, y);
    std::uint64_t state = options_.seed * 0x100000001b3ull ^ (episode + 1) * 0xcbf29ce484222325ull;
    for (std::size_t i = cells.size() - 1; i > 0; --i) std::swap(cells[i], cells[mix(state) % (i + 1)]);
    for (std::size_t k = 0; k < robots_.size(); ++k) {
        Robot& r = robots_[k];
        r.x = cells[k].first;
        r.y = cells[k].second;
        r.battery_permille = 500 + static_cast<int>(mix(state) % 500);
        r.docked = false;
        r.bumped = false;
        r.reward = 0.0f;
    }
    moves_ = 0;
    score_ = 0.0;
}

void FleetWorld::place(std::size_t k, int x, int y, int battery_permille) {
    Robot& r = robots_.at(k);
    const std::string cell = "(" + std::to_string(x) + ", " + std::to_string(y) + ")";
    if (!drivable(x, y)) throw std::invalid_argument("cell " + cell + " is a rack or off the floor");
    if (occupied_by_other(x, y, k)) throw std::invalid_argument("cell " + cell + " holds another robot");
    r.x = x;
    r.y = y;
    r.battery_permille = std::clamp(battery_permille, 0, full_charge);
    r.docked = x == r.dock_x && y == r.dock_y;
    r.bumped = false;
}

bool FleetWorld::occupied_by_other(int x, int y, std::size_t k) const noexcept {
    for (std::size_t j = 0; j < robots_.size(); ++j)
        if (j != k && robots_[j].x == x && robots_[j].y == y) return true;
    return false;
}

void FleetWorld::step(const std::vector<std::int32_t>& moves) {
    const std::size_t n = robots_.size();
    if (moves.size() != n)
        throw std::invalid_argument("a joint move for " + std::to_string(moves.size()) + " robots, expected " +
                                    std::to_string(n));
    // Targets, then refusals until none changes: a refused robot stays, which may refuse others.
    std::vector<int> tx(n), ty(n);
    std::vector<bool> moving(n, false), bumped(n, false);
    for (std::size_t k = 0; k < n; ++k) {
        const Robot& r = robots_[k];
        const std::int32_t m = moves[k] > Stay && moves[k] < move_count ? moves[k] : Stay;
        tx[k] = r.x + dx(m);
        ty[k] = r.y + dy(m);
        moving[k] = m != Stay;
        if (moving[k] && (!drivable(tx[k], ty[k]) || r.battery_permille < move_cost)) bumped[k] = true;
    }
    auto refuse = [&](std::size_t k) {
        bumped[k] = true;
        tx[k] = robots_[k].x;
        ty[k] = robots_[k].y;
    };
    for (std::size_t k = 0; k < n; ++k)
        if (bumped[k]) refuse(k);
    auto staying = [&](std::size_t j) { return !moving[j] || bumped[j]; };
    for (bool changed = true; changed;) {
        changed = false;
        // A mover heading into a robot that stays, or swapping places with another, stays too;
        // repeated until nothing changes, since each refusal makes one more robot stay.
        for (bool again = true; again;) {
            again = false;
            for (std::size_t k = 0; k < n; ++k) {
                if (staying(k)) continue;
                for (std::size_t j = 0; j < n; ++j) {
                    if (j == k) continue;
                    const bool into_stayer = staying(j) && tx[k] == robots_[j].x && ty[k] == robots_[j].y;
                    const bool swap = !staying(j) && tx[j] == robots_[k].x && ty[j] == robots_[k].y &&
                                      tx[k] == robots_[j].x && ty[k] == robots_[j].y;
                    if (into_stayer || swap) {
                        refuse(k);
                        if (swap) refuse(j);
                        again = changed = true;
                        break;
                    }
                }
            }
        }
        // Of the movers heading for one cell, the robot named first gets it.
        for (std::size_t k = 0; k < n; ++k) {
            if (staying(k)) continue;
            for (std::size_t j = 0; j < k; ++j) {
                if (!staying(j) && tx[j] == tx[k] && ty[j] == ty[k]) {
                    refuse(k);
                    changed = true;
                    break;
                }
            }
        }
    }
    for (std::size_t k = 0; k < n; ++k) {
        Robot& r = robots_[k];
        const bool was_docked = r.docked;
        const bool moved = tx[k] != r.x || ty[k] != r.y;
        r.x = tx[k];
        r.y = ty[k];
        r.bumped = bumped[k];
        r.docked = r.x == r.dock_x && r.y == r.dock_y;
        r.battery_permille -= moved ? move_cost : stay_cost;
        if (r.docked) r.battery_permille = std::min(full_charge, r.battery_permille + charge_rate);
        r.battery_permille = std::max(0, r.battery_permille);
        float reward = r.docked ? 0.0f : away_penalty;
        if (r.docked && !was_docked) reward += arrive_reward;
        if (!r.docked && was_docked) reward -= arrive_reward;
        if (r.bumped) reward += bump_penalty;
        r.reward = reward;
        score_ += reward;
    }
    ++moves_;
}

std::size_t FleetWorld::docked_count() const noexcept {
    return static_cast<std::size_t>(
        std::count_if(robots_.begin(), robots_.end(), [](const Robot& r) { return r.docked; }));
}

void FleetWorld::observe(std::size_t k, std::vector<float>& features, std::vector<std::uint8_t>& image,
                         std::string& text) const {
    const Robot& r = robots_.at(k);
    auto blocked = [&](int x, int y) { return !drivable(x, y) || occupied_by_other(x, y, k) ? 1.0f : 0.0f; };
    features.assign(feature_count, 0.0f);
    features[X] = static_cast<float>(r.x);
    features[Y] = static_cast<float>(r.y);
    features[DockX] = static_cast<float>(r.dock_x);
    features[DockY] = static_cast<float>(r.dock_y);
    features[Battery] = static_cast<float>(r.battery_permille) / full_charge;
    features[Docked] = r.docked ? 1.0f : 0.0f;
    features[BlockedNorth] = blocked(r.x, r.y - 1);
    features[BlockedEast] = blocked(r.x + 1, r.y);
    features[BlockedSouth] = blocked(r.x, r.y + 1);
    features[BlockedWest] = blocked(r.x - 1, r.y);
    features[Bumped] = r.bumped ? 1.0f : 0.0f;
    features[FleetDocked] = static_cast<float>(docked_count()) / static_cast<float>(robots_.size());
    features[StepsLeft] = static_cast<float>(options_.horizon - std::min(moves_, options_.horizon)) /
                          static_cast<float>(options_.horizon);

    image.resize(static_cast<std::size_t>(floor_width) * floor_height);
    for (int y = 0; y < floor_height; ++y)
        for (int x = 0; x < floor_width; ++x) {
            const char c = floor_plan[y][x];
            image[y * floor_width + x] = c == '#' ? Rack : c == 'D' ? DockCell : Aisle;
        }
    for (std::size_t j = 0; j < robots_.size(); ++j)
        image[robots_[j].y * floor_width + robots_[j].x] = j == k ? ThisRobot : OtherRobot;

    char line[256];
    std::snprintf(line, sizeof line,
                  "robot '%s' at (%d, %d), battery %d%%, dock (%d, %d), %s; fleet %zu/%zu docked; move %llu of %llu",
                  options_.robots[k].c_str(), r.x, r.y, r.battery_permille / 10, r.dock_x, r.dock_y,
                  r.docked ? "docked" : "not docked", docked_count(), robots_.size(),
                  static_cast<unsigned long long>(moves_), static_cast<unsigned long long>(options_.horizon));
    text = line;
}

}  // namespace fleet
