// i2a — coop_switches: the rules. N agents in a start room must all stand on the N switches at
// the same time to open the door to the exit room; then all of them must reach the exit room.
//
// Actions (discrete, ActionSpace::noop = 0): 0 stay, 1 up (y-1), 2 down (y+1), 3 left (x-1),
// 4 right (x+1). An action without a discrete index, or with one outside 0..4, is a stay (counted
// in `invalid_actions`).
//
// Collisions: a move into the wall, a closed door or off the grid fails (`blocked_by_wall`). Moves
// into cells are resolved in agent order, in passes: a move succeeds once its target cell is free
// (so a line of agents walking one behind the other all move in the same step); two agents that
// want the same free cell: the lower index gets it; swaps and cycles fail. Moves still blocked
// when a pass moves nobody fail (`blocked_by_agent`). Two agents never share a cell.
//
// The door opens when every switch has an agent on it at the end of a step, and stays open. The
// puzzle is solved when every agent stands in the exit room; that step gives every agent a
// reward of 1 (the only reward) and ends the episode, as does the horizon.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/coop_switches/config.hpp"
#include "i2a/coop_switches/view.hpp"
#include "i2a/coop_switches/world.hpp"

namespace i2a::coop {

/// The discrete actions.
enum class Move : std::int32_t { Stay = 0, Up = 1, Down = 2, Left = 3, Right = 4 };
inline constexpr std::int32_t move_count = 5;
/// "stay", "up", "down", "left", "right".
const char* to_string(Move move) noexcept;
/// The cell `move` leads to from `from`.
Cell moved(Cell from, Move move) noexcept;

/// The puzzle. Not thread-safe (one thread steps it, as agent::Environment says).
///
/// summary(): score (the episode return of each agent: 1 once solved, else 0), solved (0/1),
/// steps_to_open and steps_to_solve (the step count at which it happened, -1 while it has not),
/// steps, agents_at_exit, switches_occupied, blocked_by_wall, blocked_by_agent, invalid_actions.
class CoopSwitches final : public agent::Environment {
  public:
    /// A generated layout (make_layout) from config.seed; reset(seed) draws a new one.
    /// Throws i2a::ConfigError (see check_config).
    explicit CoopSwitches(const CoopSwitchesConfig& config);
    /// A fixed layout (its geometry need not be a generated one): every reset uses it, whatever
    /// the seed. Throws i2a::ConfigError for the config, i2a::Error for the layout (check_layout).
    CoopSwitches(const CoopSwitchesConfig& config, Layout layout);

    std::string_view kind() const noexcept override { return "coop_switches"; }
    agent::EnvironmentInfo info() const override;
    void reset(std::uint64_t seed) override;
    /// Throws i2a::Error when actions.size() is not the agent count, or after the episode ended.
    void step(const std::vector<msg::Action>& actions) override;
    /// Fills features (feature::count), text_state, reward and done. Throws i2a::Error for an
    /// agent index out of range.
    void observe(std::size_t agent, msg::Observation& out) const override;
    bool done() const override;
    std::vector<agent::Figure> summary() const override;

    /// Inspection (tests, tools).
    const Layout& layout() const noexcept { return layout_; }
    const std::vector<Cell>& positions() const noexcept { return positions_; }
    const std::vector<std::string>& names() const noexcept { return names_; }
    bool door_open() const noexcept { return door_open_; }
    bool solved() const noexcept { return steps_to_solve_ >= 0; }
    std::uint64_t steps() const noexcept { return steps_; }
    std::uint64_t horizon() const noexcept { return horizon_; }
    /// Agent `agent`'s view (what observe() renders).
    CoopView view(std::size_t agent) const;

  private:
    void apply_moves(const std::vector<msg::Action>& actions);

    std::size_t agents_;
    std::uint64_t horizon_;
    std::vector<std::string> names_;
    bool fixed_layout_ = false;
    Layout layout_;
    std::vector<Cell> positions_;
    bool door_open_ = false;
    std::uint64_t steps_ = 0;
    std::int64_t steps_to_open_ = -1;
    std::int64_t steps_to_solve_ = -1;
    float last_reward_ = 0.0f;
    std::uint64_t blocked_by_wall_ = 0;
    std::uint64_t blocked_by_agent_ = 0;
    std::uint64_t invalid_actions_ = 0;
};

/// The environment the runtime makes from configuration. Throws i2a::ConfigError (check_config).
std::unique_ptr<agent::Environment> make_coop_switches(const CoopSwitchesConfig& config);

}  // namespace i2a::coop
