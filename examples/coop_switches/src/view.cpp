// The text state (render and parse) and the feature vector of one agent's view.
#include "i2a/coop_switches/view.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace i2a::coop {

int CoopView::occupant(std::size_t k) const {
    for (std::size_t i = 0; i < agents.size(); ++i) {
        if (agents[i] == layout.switches.at(k)) return static_cast<int>(i);
    }
    return -1;
}

std::size_t CoopView::switches_occupied() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < layout.switches.size(); ++k) n += occupant(k) >= 0 ? 1 : 0;
    return n;
}

std::size_t CoopView::agents_at_exit() const {
    return static_cast<std::size_t>(
        std::count_if(agents.begin(), agents.end(), [this](Cell c) { return layout.in_exit_room(c); }));
}

bool CoopView::occupied_by_other(Cell c, std::size_t except) const {
    for (std::size_t i = 0; i < agents.size(); ++i) {
        if (i != except && agents[i] == c) return true;
    }
    return false;
}

// ---- rendering ----

namespace {

std::string cell(Cell c) { return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + ")"; }
std::string num(std::size_t v) { return std::to_string(v); }
std::string num(int v) { return std::to_string(v); }

}  // namespace

std::string render_text_state(const CoopView& v) {
    const Cell me = v.position();
    const std::size_t n = v.agents.size();
    const int mine = v.layout.switch_at(me);
    std::string t;
    t.reserve(160 + 48 * n);
    t += "step " + std::to_string(v.step) + " of " + std::to_string(v.horizon) + ". you are " + v.names.at(v.self) +
         " (agent " + num(v.self) + " of " + num(n) + ") at " + cell(me) + " in the " +
         (v.layout.in_exit_room(me) ? "exit room" : "start room") +
         (mine >= 0 ? ", on switch " + num(mine) + ".\n" : ", not on a switch.\n");
    t += std::string("door: ") + (v.door_open ? "open" : "closed") + ", cells " +
         cell({v.layout.wall_x, v.layout.door_y0}) + " to " + cell({v.layout.wall_x, v.layout.door_y1}) +
         ". switches occupied: " + num(v.switches_occupied()) + " of " + num(v.layout.switches.size()) +
         ". agents at the exit: " + num(v.agents_at_exit()) + " of " + num(n) + ".\n";
    t += "switches:";
    for (std::size_t k = 0; k < v.layout.switches.size(); ++k) {
        const int who = v.occupant(k);
        t += (k ? "; " : " ") + num(k) + " at " + cell(v.layout.switches[k]) + " " +
             (who >= 0 ? v.names.at(static_cast<std::size_t>(who)) : std::string("free"));
    }
    t += ".\nexit: the exit room, x " + num(v.layout.wall_x + 1) + " to " + num(v.layout.width - 1) + ", y 0 to " +
         num(v.layout.height - 1) + ", east of the door.\nagents:";
    for (std::size_t i = 0; i < n; ++i) t += (i ? "; " : " ") + v.names[i] + " at " + cell(v.agents[i]);
    t += ".\ngrid: " + num(v.layout.width) + " by " + num(v.layout.height) + " cells, wall at x " +
         num(v.layout.wall_x) + " except the door; up is y-1, down y+1, left x-1, right x+1.";
    return t;
}

// ---- parsing ----

namespace {

// Reads one line from left to right; every read skips leading spaces.
class Scanner {
  public:
    explicit Scanner(std::string_view s) : s_(s) {}
    bool literal(std::string_view word) {
        skip();
        if (s_.substr(i_, word.size()) != word) return false;
        i_ += word.size();
        return true;
    }
    bool integer(long& out) {
        skip();
        std::size_t j = i_;
        if (j < s_.size() && s_[j] == '-') ++j;
        const std::size_t digits = j;
        while (j < s_.size() && std::isdigit(static_cast<unsigned char>(s_[j])) && j - digits < 9) ++j;
        if (j == digits) return false;
        out = std::strtol(std::string(s_.substr(i_, j - i_)).c_str(), nullptr, 10);
        i_ = j;
        return true;
    }
    bool word(std::string& out) {  // [A-Za-z0-9_.-]+, not ending in '.' (the sentence's full stop)
        skip();
        std::size_t j = i_;
        while (j < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[j])) || s_[j] == '_' || s_[j] == '-' ||
                                 (s_[j] == '.' && j + 1 < s_.size() && s_[j + 1] != ' ' && s_[j + 1] != '\n'))) {
            ++j;
        }
        if (j == i_) return false;
        out.assign(s_.substr(i_, j - i_));
        i_ = j;
        return true;
    }
    bool cell(Cell& c) {
        long x = 0, y = 0;
        if (!literal("(") || !integer(x) || !literal(",") || !integer(y) || !literal(")")) return false;
        c = {static_cast<int>(x), static_cast<int>(y)};
        return true;
    }

  private:
    void skip() {
        while (i_ < s_.size() && s_[i_] == ' ') ++i_;
    }
    std::string_view s_;
    std::size_t i_ = 0;
};

std::vector<std::string_view> split_lines(std::string_view text) {
    std::vector<std::string_view> lines;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t end = text.find('\n', start);
        lines.push_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
        if (end == std::string_view::npos) break;
        start = end + 1;
    }
    return lines;
}

std::string_view find_line(const std::vector<std::string_view>& lines, std::string_view prefix) {
    for (const auto l : lines) {
        if (l.substr(0, prefix.size()) == prefix) return l;
    }
    return {};
}

ParsedView fail(std::string why) { return ParsedView{std::nullopt, "text state: " + std::move(why)}; }

}  // namespace

ParsedView parse_text_state(std::string_view text) {
    const auto lines = split_lines(text);
    CoopView v;
    long step = 0, horizon = 0, self = 0, count = 0;
    std::string self_name;
    Cell me;
    {
        Scanner s(find_line(lines, "step "));
        if (!s.literal("step") || !s.integer(step) || !s.literal("of") || !s.integer(horizon) || !s.literal(".") ||
            !s.literal("you are") || !s.word(self_name) || !s.literal("(agent") || !s.integer(self) ||
            !s.literal("of") || !s.integer(count) || !s.literal(")") || !s.literal("at") || !s.cell(me)) {
            return fail("the 'step ... you are NAME (agent I of N) at (x,y)' line is missing or malformed");
        }
        if (step < 0 || horizon < 0 || count < 1 || self < 0 || self >= count) {
            return fail("'step' line: agent " + std::to_string(self) + " of " + std::to_string(count) +
                        " is out of range");
        }
    }
    v.step = static_cast<std::uint64_t>(step);
    v.horizon = static_cast<std::uint64_t>(horizon);
    v.self = static_cast<std::size_t>(self);
    {
        Scanner s(find_line(lines, "grid: "));
        long w = 0, h = 0, wall = 0;
        if (!s.literal("grid:") || !s.integer(w) || !s.literal("by") || !s.integer(h) ||
            !s.literal("cells, wall at x") || !s.integer(wall)) {
            return fail("the 'grid: W by H cells, wall at x X' line is missing or malformed");
        }
        if (w < 3 || h < 1 || w > 1000 || h > 1000 || wall < 1 || wall > w - 2) {
            return fail("'grid' line: a grid " + std::to_string(w) + " by " + std::to_string(h) +
                        " with its wall at x " + std::to_string(wall) + " is not a puzzle");
        }
        v.layout.width = static_cast<int>(w);
        v.layout.height = static_cast<int>(h);
        v.layout.wall_x = static_cast<int>(wall);
    }
    {
        Scanner s(find_line(lines, "door: "));
        Cell a, b;
        const bool open = s.literal("door: open");
        if ((!open && !s.literal("door: closed")) || !s.literal(", cells") || !s.cell(a) || !s.literal("to") ||
            !s.cell(b)) {
            return fail("the 'door: open|closed, cells (x,y) to (x,y)' line is missing or malformed");
        }
        if (a.x != v.layout.wall_x || b.x != v.layout.wall_x || a.y < 0 || b.y < a.y || b.y >= v.layout.height) {
            return fail("'door' line: the door cells are not on the wall");
        }
        v.door_open = open;
        v.layout.door_y0 = a.y;
        v.layout.door_y1 = b.y;
    }
    {
        Scanner s(find_line(lines, "switches: "));
        if (!s.literal("switches:")) return fail("the 'switches:' line is missing");
        for (long k = 0; k < count; ++k) {
            long index = -1;
            Cell c;
            std::string who;
            if ((k > 0 && !s.literal(";")) || !s.integer(index) || index != k || !s.literal("at") || !s.cell(c) ||
                !s.word(who)) {
                return fail("'switches' line: switch " + std::to_string(k) + " of " + std::to_string(count) +
                            " is missing or malformed (expected 'K at (x,y) NAME|free')");
            }
            if (!v.layout.walkable(c, false))
                return fail("'switches' line: switch " + std::to_string(k) + " is off the floor");
            v.layout.switches.push_back(c);
        }
    }
    {
        Scanner s(find_line(lines, "agents: "));
        if (!s.literal("agents:")) return fail("the 'agents:' line is missing");
        for (long i = 0; i < count; ++i) {
            std::string name;
            Cell c;
            if ((i > 0 && !s.literal(";")) || !s.word(name) || !s.literal("at") || !s.cell(c)) {
                return fail("'agents' line: agent " + std::to_string(i) + " of " + std::to_string(count) +
                            " is missing or malformed (expected 'NAME at (x,y)')");
            }
            if (!v.layout.walkable(c, true)) return fail("'agents' line: " + name + " is off the floor");
            v.names.push_back(name);
            v.agents.push_back(c);
        }
    }
    if (v.names[v.self] != self_name || v.agents[v.self] != me) {
        return fail("the 'you are' line and the 'agents' line disagree about " + self_name);
    }
    return ParsedView{std::move(v), {}};
}

// ---- features ----

void fill_features(const CoopView& v, std::vector<float>& out) {
    out.assign(feature::count, 0.0f);
    const Layout& l = v.layout;
    const Cell me = v.position();
    const float n = static_cast<float>(v.agents.size());
    const float w = static_cast<float>(l.width);
    const float h = static_cast<float>(l.height);
    out[feature::own_x] = static_cast<float>(me.x) / (w - 1.0f);
    out[feature::own_y] = l.height > 1 ? static_cast<float>(me.y) / (h - 1.0f) : 0.0f;
    out[feature::in_exit_room] = l.in_exit_room(me) ? 1.0f : 0.0f;
    const int mine = l.switch_at(me);
    out[feature::on_switch] = mine >= 0 ? 1.0f : 0.0f;
    out[feature::own_switch] = mine >= 0 ? static_cast<float>(mine + 1) / n : 0.0f;
    out[feature::door_open] = v.door_open ? 1.0f : 0.0f;
    out[feature::switches_occupied] = static_cast<float>(v.switches_occupied()) / n;
    out[feature::agents_at_exit] = static_cast<float>(v.agents_at_exit()) / n;
    int best = -1;
    for (std::size_t k = 0; k < l.switches.size(); ++k) {
        if (v.occupant(k) >= 0) continue;
        if (best < 0 || manhattan(me, l.switches[k]) < manhattan(me, l.switches[static_cast<std::size_t>(best)])) {
            best = static_cast<int>(k);
        }
    }
    if (best >= 0) {
        const Cell s = l.switches[static_cast<std::size_t>(best)];
        out[feature::free_switch_dx] = static_cast<float>(s.x - me.x) / w;
        out[feature::free_switch_dy] = static_cast<float>(s.y - me.y) / h;
        out[feature::free_switch_exists] = 1.0f;
    }
    if (!l.in_exit_room(me)) {
        const int y = std::clamp(me.y, l.door_y0, l.door_y1);
        out[feature::exit_dx] = static_cast<float>(l.wall_x - me.x) / w;
        out[feature::exit_dy] = static_cast<float>(y - me.y) / h;
    }
    out[feature::time_fraction] =
        v.horizon > 0 ? std::min(1.0f, static_cast<float>(v.step) / static_cast<float>(v.horizon)) : 0.0f;
    std::size_t i = feature::window;
    for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx, ++i) {
            const Cell c{me.x + dx, me.y + dy};
            if (!l.walkable(c, v.door_open)) {
                out[i] = 1.0f;
            } else if (c != me && v.occupied_by_other(c)) {
                out[i] = 0.5f;
            } else if (c != me && l.switch_at(c) >= 0) {
                out[i] = 0.25f;
            }
        }
    }
}

}  // namespace i2a::coop
