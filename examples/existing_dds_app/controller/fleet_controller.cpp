#include "i2a/dds_app/fleet_controller.hpp"

#include <array>
#include <cctype>
#include <cmath>
#include <deque>
#include <optional>
#include <string_view>
#include <vector>

#include "fleet_layout.hpp"

namespace i2a::dds_app {

namespace {

using Grid = std::array<std::uint8_t, fleet::floor_width * fleet::floor_height>;

constexpr const char* vocabulary_text =
    "'dock' (drive to the robot's own charging dock), 'go to X Y' (drive to column X, row Y), "
    "'move north|east|south|west [N]' (N cells, default 1), 'wait [N]' (stay N steps, default 1)";
constexpr int max_cells = 100;
constexpr int max_wait = 1000;

using fleet::dx;
using fleet::dy;

constexpr std::array<std::int32_t, 4> moves = {fleet::North, fleet::East, fleet::South, fleet::West};

bool on_floor(int x, int y) noexcept { return x >= 0 && y >= 0 && x < fleet::floor_width && y < fleet::floor_height; }
bool rack(int x, int y) noexcept { return !fleet::drivable(x, y); }  // a rack, or off the floor
std::size_t at(int x, int y) noexcept { return static_cast<std::size_t>(y * fleet::floor_width + x); }

const char* direction_name(std::int32_t m) noexcept {
    switch (m) {
        case fleet::North:
            return "north";
        case fleet::East:
            return "east";
        case fleet::South:
            return "south";
        case fleet::West:
            return "west";
    }
    return "?";
}

std::optional<std::int32_t> direction(std::string_view w) noexcept {
    if (w == "north" || w == "up") return fleet::North;
    if (w == "east" || w == "right") return fleet::East;
    if (w == "south" || w == "down") return fleet::South;
    if (w == "west" || w == "left") return fleet::West;
    return std::nullopt;
}

bool filler(std::string_view w) noexcept {
    static constexpr std::array<std::string_view, 20> words = {
        "please", "now",  "then",   "the",  "your", "its",      "my",   "a",     "to",   "go",
        "drive",  "move", "return", "back", "head", "charging", "cell", "cells", "step", "steps"};
    for (std::string_view f : words)
        if (w == f) return true;
    return false;
}

bool number(std::string_view w) noexcept {
    if (w.empty() || w.size() > 6) return false;
    for (char c : w)
        if (!std::isdigit(static_cast<unsigned char>(c))) return false;
    return true;
}

// Lower-case words; anything but letters, digits and '-' separates them ("(3, 6)." -> "3", "6").
std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> out;
    std::string w;
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (std::isalnum(u) || c == '-') {
            w += static_cast<char>(std::tolower(u));
        } else if (!w.empty()) {
            out.push_back(std::move(w));
            w.clear();
        }
    }
    if (!w.empty()) out.push_back(std::move(w));
    return out;
}

// The map: the observation's image when it is this simulator's, else the floor plan with the other
// robots the blocked-neighbour features reveal.
Grid read_map(const msg::Observation& o, int x, int y) {
    Grid g{};
    const bool image_ok = o.image_encoding == msg::ImageEncoding::Gray8 &&
                          o.image_width == static_cast<std::uint32_t>(fleet::floor_width) &&
                          o.image_height == static_cast<std::uint32_t>(fleet::floor_height) &&
                          o.image_data.size() == g.size();
    if (image_ok) {
        for (std::size_t i = 0; i < g.size(); ++i) g[i] = o.image_data[i];
        return g;
    }
    for (int cy = 0; cy < fleet::floor_height; ++cy)
        for (int cx = 0; cx < fleet::floor_width; ++cx)
            g[at(cx, cy)] = rack(cx, cy)                       ? fleet::Rack
                            : fleet::floor_plan[cy][cx] == 'D' ? fleet::DockCell
                                                               : fleet::Aisle;
    const int flags[] = {fleet::BlockedNorth, fleet::BlockedEast, fleet::BlockedSouth, fleet::BlockedWest};
    for (std::size_t i = 0; i < moves.size(); ++i) {
        const int nx = x + dx(moves[i]), ny = y + dy(moves[i]);
        if (!rack(nx, ny) && o.features[static_cast<std::size_t>(flags[i])] > 0.5f) g[at(nx, ny)] = fleet::OtherRobot;
    }
    return g;
}

// Steps from every cell to the goal (-1: unreachable), over aisles and the goal itself; other
// robots' docks are never driven over, and, with `avoid_robots`, nor are cells robots stand on.
std::array<int, fleet::floor_width * fleet::floor_height> distances(const Grid& g, int gx, int gy, bool avoid_robots) {
    std::array<int, fleet::floor_width * fleet::floor_height> dist;
    dist.fill(-1);
    std::deque<std::pair<int, int>> queue;
    dist[at(gx, gy)] = 0;
    queue.emplace_back(gx, gy);
    while (!queue.empty()) {
        const auto [cx, cy] = queue.front();
        queue.pop_front();
        for (std::int32_t m : moves) {
            const int nx = cx + dx(m), ny = cy + dy(m);
            if (!on_floor(nx, ny) || dist[at(nx, ny)] >= 0) continue;
            const std::uint8_t c = g[at(nx, ny)];
            if (c == fleet::Rack || c == fleet::DockCell || (avoid_robots && c == fleet::OtherRobot)) continue;
            dist[at(nx, ny)] = dist[at(cx, cy)] + 1;
            queue.emplace_back(nx, ny);
        }
    }
    return dist;
}

// The first move downhill in `dist` from (x, y); Stay when none. Among equally short ways it keeps
// to the row it is in, so two robots that stepped aside to pass each other go on rather than back.
std::int32_t downhill(const std::array<int, fleet::floor_width * fleet::floor_height>& dist, int x, int y) {
    const int here = dist[at(x, y)];
    if (here <= 0) return fleet::Stay;
    for (std::int32_t m : {fleet::East, fleet::West, fleet::North, fleet::South}) {
        const int nx = x + dx(m), ny = y + dy(m);
        if (on_floor(nx, ny) && dist[at(nx, ny)] == here - 1) return m;
    }
    return fleet::Stay;
}

// A coin that differs between robots and steps but is the same whenever the same observation comes:
// two robots meeting head-on must not both give way, or both insist, step after step.
bool coin(const msg::Observation& o) noexcept {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (char c : o.agent_id) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
    h ^= o.episode * 0x9e3779b97f4a7c15ull + o.step;
    h = (h ^ (h >> 30)) * 0xbf58476d1ce4e5b9ull;  // splitmix64's finaliser; its top bit depends on every bit
    h = (h ^ (h >> 27)) * 0x94d049bb133111ebull;
    return (h >> 63) != 0;
}

// The first move of a shortest path to the goal. When robots stand on every shortest path, it
// either waits for them or takes the shortest way around them, by the coin; with no way around it waits.
std::int32_t drive(const Grid& g, const msg::Observation& o, int x, int y, int gx, int gy) {
    const auto direct = distances(g, gx, gy, false);
    const std::int32_t m = downhill(direct, x, y);
    if (m == fleet::Stay) return m;
    const auto around = distances(g, gx, gy, true);
    if (around[at(x, y)] == direct[at(x, y)]) return downhill(around, x, y);
    if (around[at(x, y)] < 0 || !coin(o)) return g[at(x + dx(m), y + dy(m))] == fleet::OtherRobot ? fleet::Stay : m;
    return downhill(around, x, y);
}

}  // namespace

const char* fleet_vocabulary() noexcept { return vocabulary_text; }

std::string FleetController::set_instruction(const std::string& text) {
    kind_ = Kind::None;
    canonical_.clear();
    progress_ = 0;
    have_last_ = false;
    std::vector<std::string> w;
    for (std::string& word : words(text))
        if (!filler(word)) w.push_back(std::move(word));
    const std::string quoted = "'" + text + "'";
    auto count_of = [&](const std::string& word, int max, int& out) -> std::string {
        if (!number(word) || std::stoi(word) < 1 || std::stoi(word) > max)
            return "in " + quoted + ": '" + word + "' is not a count from 1 to " + std::to_string(max);
        out = std::stoi(word);
        return "";
    };

    if (w.size() == 1 && (w[0] == "dock" || w[0] == "charge" || w[0] == "charger")) {
        kind_ = Kind::Dock;
        canonical_ = "dock";
        return "";
    }
    if (w.size() == 2 && number(w[0]) && number(w[1])) {
        const int x = std::stoi(w[0]), y = std::stoi(w[1]);
        if (!on_floor(x, y))
            return "in " + quoted + ": cell (" + w[0] + ", " + w[1] + ") is off the floor (columns 0.." +
                   std::to_string(fleet::floor_width - 1) + ", rows 0.." + std::to_string(fleet::floor_height - 1) +
                   ")";
        if (rack(x, y)) return "in " + quoted + ": cell (" + w[0] + ", " + w[1] + ") is a shelf rack";
        kind_ = Kind::GoTo;
        goal_x_ = x;
        goal_y_ = y;
        canonical_ = "go to " + w[0] + " " + w[1];
        return "";
    }
    if (!w.empty() && w.size() <= 2 && (direction(w[0]) || (w.size() == 2 && direction(w[1])))) {
        const bool first = direction(w[0]).has_value();
        direction_ = first ? *direction(w[0]) : *direction(w[1]);
        count_ = 1;
        if (w.size() == 2) {
            if (auto problem = count_of(first ? w[1] : w[0], max_cells, count_); !problem.empty()) return problem;
        }
        kind_ = Kind::Move;
        canonical_ = std::string("move ") + direction_name(direction_) + " " + std::to_string(count_);
        return "";
    }
    if (!w.empty() && w.size() <= 2 && (w[0] == "wait" || w[0] == "stay")) {
        count_ = 1;
        if (w.size() == 2) {
            if (auto problem = count_of(w[1], max_wait, count_); !problem.empty()) return problem;
        }
        kind_ = Kind::Wait;
        canonical_ = "wait " + std::to_string(count_);
        return "";
    }
    return "unknown instruction " + quoted + "; the fleet controller understands " + vocabulary_text;
}

void FleetController::clear_instruction() {
    kind_ = Kind::None;
    canonical_.clear();
    progress_ = 0;
    have_last_ = false;
}

void FleetController::reset() {
    progress_ = 0;
    have_last_ = false;
}

agent::ScriptedController::Decision FleetController::step(const msg::Observation& o) {
    Decision d;
    d.has_discrete = true;
    d.discrete = fleet::Stay;
    d.p_stop = kind_ == Kind::Complete ? 1.0f : 0.0f;
    if (o.features.size() < static_cast<std::size_t>(fleet::feature_count)) return d;
    const int x = static_cast<int>(std::lround(o.features[fleet::X]));
    const int y = static_cast<int>(std::lround(o.features[fleet::Y]));
    if (!on_floor(x, y)) return d;

    bool complete = false;
    switch (kind_) {
        case Kind::None:
        case Kind::Complete:
            break;
        case Kind::Dock:
        case Kind::GoTo: {
            const int gx = kind_ == Kind::Dock ? static_cast<int>(std::lround(o.features[fleet::DockX])) : goal_x_;
            const int gy = kind_ == Kind::Dock ? static_cast<int>(std::lround(o.features[fleet::DockY])) : goal_y_;
            if (x == gx && y == gy) {
                complete = true;
            } else if (on_floor(gx, gy)) {
                d.discrete = drive(read_map(o, x, y), o, x, y, gx, gy);
            }
            break;
        }
        case Kind::Move: {
            if (have_last_ && x == last_x_ + dx(direction_) && y == last_y_ + dy(direction_)) ++progress_;
            const int nx = x + dx(direction_), ny = y + dy(direction_);
            if (progress_ >= count_ || rack(nx, ny)) {
                complete = true;
            } else if (read_map(o, x, y)[at(nx, ny)] != fleet::OtherRobot) {
                d.discrete = direction_;
            }
            break;
        }
        case Kind::Wait:
            complete = ++progress_ >= count_;
            break;
    }
    have_last_ = true;
    last_x_ = x;
    last_y_ = y;
    if (complete) {
        kind_ = Kind::Complete;
        d.stopped = true;
        d.p_stop = 1.0f;
    }
    return d;
}

std::unique_ptr<agent::ScriptedController> make_fleet_controller() { return std::make_unique<FleetController>(); }

}  // namespace i2a::dds_app
