// Layout geometry and generation, and the configuration checks.
#include <algorithm>
#include <cmath>
#include <string>

#include "i2a/coop_switches/config.hpp"
#include "i2a/coop_switches/world.hpp"
#include "i2a/core/error.hpp"

namespace i2a::coop {

namespace {

// splitmix64: small, fast and the same everywhere (std::uniform_int_distribution is not).
class Rng {
  public:
    explicit Rng(std::uint64_t seed) : state_(seed ^ 0x9e3779b97f4a7c15ull) {}
    std::uint64_t next() noexcept {
        std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    /// Uniform in [0, n), n > 0 (rejection keeps it unbiased).
    std::size_t below(std::size_t n) noexcept {
        const std::uint64_t bound = static_cast<std::uint64_t>(n);
        const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % bound);
        std::uint64_t v = next();
        while (v >= limit) v = next();
        return static_cast<std::size_t>(v % bound);
    }

  private:
    std::uint64_t state_;
};

// The first `count` entries of `pool` become a uniform random choice (partial Fisher-Yates).
void choose(std::vector<Cell>& pool, std::size_t count, Rng& rng) {
    for (std::size_t i = 0; i < count; ++i) std::swap(pool[i], pool[i + rng.below(pool.size() - i)]);
    pool.resize(count);
}

void check_agents(std::size_t agents) {
    if (agents < min_agents || agents > max_agents) {
        throw ConfigError("", 0, "agents",
                          "must be between " + std::to_string(min_agents) + " and " + std::to_string(max_agents) +
                              " (got " + std::to_string(agents) + ")");
    }
}

std::string cell_text(Cell c) { return "(" + std::to_string(c.x) + "," + std::to_string(c.y) + ")"; }

bool valid_id_char(char c) noexcept {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '.' ||
           c == '-';
}

// Checks a list of agent ids; `key` names the list in errors ("agent_ids", "agents").
void check_ids(const std::vector<std::string>& ids, const std::string& key) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
        const std::string k = key + "[" + std::to_string(i) + "]";
        const std::string& id = ids[i];
        if (id.empty() || id.size() > 64) throw ConfigError("", 0, k, "an agent id has 1 to 64 characters");
        if (!std::all_of(id.begin(), id.end(), valid_id_char)) {
            throw ConfigError("", 0, k, "'" + id + "' has a character outside [A-Za-z0-9_.-]");
        }
        if (id.back() == '.') throw ConfigError("", 0, k, "'" + id + "' ends with '.' (the text state's full stop)");
        for (std::size_t j = 0; j < i; ++j) {
            if (ids[j] == id)
                throw ConfigError("", 0, k, "'" + id + "' is already " + key + "[" + std::to_string(j) + "]");
        }
    }
}

}  // namespace

int manhattan(Cell a, Cell b) noexcept { return std::abs(a.x - b.x) + std::abs(a.y - b.y); }

int Layout::switch_at(Cell c) const noexcept {
    for (std::size_t k = 0; k < switches.size(); ++k) {
        if (switches[k] == c) return static_cast<int>(k);
    }
    return -1;
}

std::uint64_t default_horizon(std::size_t agents) noexcept { return 60 + 6 * static_cast<std::uint64_t>(agents); }

Layout layout_geometry(std::size_t agents) {
    check_agents(agents);
    const int n = static_cast<int>(agents);
    int side = std::max(5, static_cast<int>(std::ceil(std::sqrt(8.0 * n))));
    if (side % 2 == 0) ++side;  // odd: switch cells (even x and y) reach both edges
    const int door = 1 + (n - 1) / 8;
    // Cells two or more steps from the door must hold every agent, with half as many again spare.
    const int exit_width = std::max(3, (n + n / 2 + side - 1) / side + 1);
    Layout l;
    l.width = side + 1 + exit_width;
    l.height = side;
    l.wall_x = side;
    l.door_y0 = (side - door) / 2;
    l.door_y1 = l.door_y0 + door - 1;
    return l;
}

Layout make_layout(std::size_t agents, std::uint64_t seed) {
    Layout l = layout_geometry(agents);
    Rng rng(seed);
    std::vector<Cell> lattice;
    for (int y = 0; y < l.height; y += 2) {
        for (int x = 0; x < l.wall_x; x += 2) {
            // Keep the cells in front of the door clear of switches.
            if (x == l.wall_x - 1 && y >= l.door_y0 && y <= l.door_y1) continue;
            lattice.push_back({x, y});
        }
    }
    choose(lattice, agents, rng);
    l.switches = lattice;
    std::vector<Cell> floor;
    for (int y = 0; y < l.height; ++y) {
        for (int x = 0; x < l.wall_x; ++x) {
            if (l.switch_at({x, y}) < 0) floor.push_back({x, y});
        }
    }
    choose(floor, agents, rng);
    l.starts = floor;
    return l;
}

void check_layout(const Layout& l, std::size_t agents) {
    const std::string what = "coop_switches layout: ";
    if (l.wall_x < 1 || l.wall_x > l.width - 2) {
        throw Error(what + "the wall (x " + std::to_string(l.wall_x) + ") must leave a room on each side of a grid " +
                    std::to_string(l.width) + " wide");
    }
    if (l.height < 1 || l.door_y0 < 0 || l.door_y1 < l.door_y0 || l.door_y1 >= l.height) {
        throw Error(what + "the door rows " + std::to_string(l.door_y0) + " to " + std::to_string(l.door_y1) +
                    " must lie inside a grid " + std::to_string(l.height) + " high");
    }
    auto check_cells = [&](const std::vector<Cell>& cells, const char* name) {
        if (cells.size() != agents) {
            throw Error(what + std::to_string(cells.size()) + " " + name + " for " + std::to_string(agents) +
                        " agents");
        }
        for (std::size_t i = 0; i < cells.size(); ++i) {
            const std::string item = std::string(name) + "[" + std::to_string(i) + "] " + cell_text(cells[i]);
            if (!l.walkable(cells[i], false)) throw Error(what + item + " is outside the grid or on the wall");
            for (std::size_t j = 0; j < i; ++j) {
                if (cells[j] == cells[i]) throw Error(what + item + " is also " + name + "[" + std::to_string(j) + "]");
            }
        }
    };
    check_cells(l.switches, "switches");
    check_cells(l.starts, "starts");
}

std::vector<std::string> agent_names(const CoopSwitchesConfig& config) {
    check_config(config);
    if (!config.agent_ids.empty()) return config.agent_ids;
    std::vector<std::string> names;
    for (std::size_t i = 0; i < config.agents; ++i) names.push_back("agent_" + std::to_string(i));
    return names;
}

void check_config(const CoopSwitchesConfig& config) {
    check_agents(config.agents);
    if (!config.agent_ids.empty() && config.agent_ids.size() != config.agents) {
        throw ConfigError("", 0, "agent_ids",
                          std::to_string(config.agent_ids.size()) + " ids for " + std::to_string(config.agents) +
                              " agents (give one per agent, or none for agent_0, agent_1, ...)");
    }
    check_ids(config.agent_ids, "agent_ids");
}

void check_config(const CoopControllerConfig& config) {
    if (config.wait_steps == 0) throw ConfigError("", 0, "wait_steps", "must be at least 1");
    if (config.sidestep_after == 0) throw ConfigError("", 0, "sidestep_after", "must be at least 1");
}

void check_config(const CoopPlannerConfig& config) {
    check_agents(config.agents.size());
    check_ids(config.agents, "agents");
    if (config.agent_index >= config.agents.size()) {
        throw ConfigError("", 0, "agent_index",
                          std::to_string(config.agent_index) + " is not below the " +
                              std::to_string(config.agents.size()) + " agents");
    }
    if (config.agents[config.agent_index] != config.agent_id) {
        throw ConfigError("", 0, "agent_id",
                          "'" + config.agent_id + "' is not agents[" + std::to_string(config.agent_index) + "] ('" +
                              config.agents[config.agent_index] + "')");
    }
    if (config.chat == planner::ChatConfig::Mode::Centralised && !config.hub.empty() &&
        std::find(config.agents.begin(), config.agents.end(), config.hub) == config.agents.end()) {
        throw ConfigError("", 0, "hub", "'" + config.hub + "' is not one of the agents");
    }
    if (config.wait_steps == 0) throw ConfigError("", 0, "wait_steps", "must be at least 1");
    if (config.max_message_chars < 32) throw ConfigError("", 0, "max_message_chars", "must be at least 32");
}

}  // namespace i2a::coop
