// The rules: moves and collisions, the door, the solve condition, observations and the summary.
#include "i2a/coop_switches/environment.hpp"

#include <algorithm>

#include "i2a/core/error.hpp"

namespace i2a::coop {

const char* to_string(Move move) noexcept {
    switch (move) {
        case Move::Stay:
            return "stay";
        case Move::Up:
            return "up";
        case Move::Down:
            return "down";
        case Move::Left:
            return "left";
        case Move::Right:
            return "right";
    }
    return "unknown";
}

Cell moved(Cell from, Move move) noexcept {
    switch (move) {
        case Move::Up:
            return {from.x, from.y - 1};
        case Move::Down:
            return {from.x, from.y + 1};
        case Move::Left:
            return {from.x - 1, from.y};
        case Move::Right:
            return {from.x + 1, from.y};
        case Move::Stay:
            break;
    }
    return from;
}

CoopSwitches::CoopSwitches(const CoopSwitchesConfig& config)
    : agents_(config.agents),
      horizon_(config.horizon ? config.horizon : default_horizon(config.agents)),
      names_(agent_names(config)) {
    reset(config.seed);
}

CoopSwitches::CoopSwitches(const CoopSwitchesConfig& config, Layout layout)
    : agents_(config.agents),
      horizon_(config.horizon ? config.horizon : default_horizon(config.agents)),
      names_(agent_names(config)),
      fixed_layout_(true),
      layout_(std::move(layout)) {
    check_layout(layout_, agents_);
    reset(config.seed);
}

agent::EnvironmentInfo CoopSwitches::info() const {
    agent::EnvironmentInfo i;
    i.agents = agents_;
    i.feature_dim = feature::count;
    i.actions.discrete = move_count;
    i.actions.noop = static_cast<std::int32_t>(Move::Stay);
    for (std::int32_t a = 0; a < move_count; ++a) i.actions.names.emplace_back(to_string(static_cast<Move>(a)));
    i.horizon = horizon_;
    return i;
}

void CoopSwitches::reset(std::uint64_t seed) {
    if (!fixed_layout_) layout_ = make_layout(agents_, seed);
    positions_ = layout_.starts;
    door_open_ = false;
    steps_ = 0;
    steps_to_open_ = -1;
    steps_to_solve_ = -1;
    last_reward_ = 0.0f;
    blocked_by_wall_ = blocked_by_agent_ = invalid_actions_ = 0;
}

void CoopSwitches::apply_moves(const std::vector<msg::Action>& actions) {
    const std::size_t n = agents_;
    std::vector<Cell> target(n);
    std::vector<bool> pending(n, false);
    for (std::size_t i = 0; i < n; ++i) {
        const msg::Action& a = actions[i];
        Move m = Move::Stay;
        if (!a.has_discrete || a.discrete < 0 || a.discrete >= move_count) {
            ++invalid_actions_;
        } else {
            m = static_cast<Move>(a.discrete);
        }
        if (m == Move::Stay) continue;
        target[i] = moved(positions_[i], m);
        if (!layout_.walkable(target[i], door_open_)) {
            ++blocked_by_wall_;
            continue;
        }
        pending[i] = true;
    }
    auto occupied = [this](Cell c) { return std::find(positions_.begin(), positions_.end(), c) != positions_.end(); };
    for (bool progress = true; progress;) {
        progress = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (!pending[i] || occupied(target[i])) continue;
            positions_[i] = target[i];
            pending[i] = false;
            progress = true;
        }
    }
    blocked_by_agent_ += static_cast<std::uint64_t>(std::count(pending.begin(), pending.end(), true));
}

void CoopSwitches::step(const std::vector<msg::Action>& actions) {
    if (actions.size() != agents_) {
        throw Error("coop_switches: step() got " + std::to_string(actions.size()) + " actions for " +
                    std::to_string(agents_) + " agents");
    }
    if (done()) throw Error("coop_switches: step() after the episode ended (call reset)");
    apply_moves(actions);
    ++steps_;
    last_reward_ = 0.0f;
    const bool all_on_switches = std::all_of(layout_.switches.begin(), layout_.switches.end(), [this](Cell s) {
        return std::find(positions_.begin(), positions_.end(), s) != positions_.end();
    });
    if (!door_open_ && all_on_switches) {
        door_open_ = true;
        steps_to_open_ = static_cast<std::int64_t>(steps_);
    }
    const bool all_out =
        std::all_of(positions_.begin(), positions_.end(), [this](Cell c) { return layout_.in_exit_room(c); });
    if (all_out) {
        steps_to_solve_ = static_cast<std::int64_t>(steps_);
        last_reward_ = 1.0f;
    }
}

bool CoopSwitches::done() const { return solved() || steps_ >= horizon_; }

CoopView CoopSwitches::view(std::size_t agent) const {
    if (agent >= agents_) {
        throw Error("coop_switches: agent " + std::to_string(agent) + " does not exist (" + std::to_string(agents_) +
                    " agents)");
    }
    CoopView v;
    v.step = steps_;
    v.horizon = horizon_;
    v.self = agent;
    v.layout = layout_;
    v.layout.starts.clear();
    v.door_open = door_open_;
    v.names = names_;
    v.agents = positions_;
    return v;
}

void CoopSwitches::observe(std::size_t agent, msg::Observation& out) const {
    const CoopView v = view(agent);
    fill_features(v, out.features);
    out.text_state = render_text_state(v);
    out.image_encoding = msg::ImageEncoding::None;
    out.image_width = out.image_height = 0;
    out.image_data.clear();
    out.reward = last_reward_;
    out.done = done();
}

std::vector<agent::Figure> CoopSwitches::summary() const {
    std::size_t at_exit = 0;
    for (const Cell c : positions_) at_exit += layout_.in_exit_room(c) ? 1 : 0;
    std::size_t on = 0;
    for (const Cell s : layout_.switches) on += std::find(positions_.begin(), positions_.end(), s) != positions_.end();
    return {
        {"score", solved() ? 1.0 : 0.0},
        {"solved", solved() ? 1.0 : 0.0},
        {"steps_to_open", static_cast<double>(steps_to_open_)},
        {"steps_to_solve", static_cast<double>(steps_to_solve_)},
        {"steps", static_cast<double>(steps_)},
        {"agents_at_exit", static_cast<double>(at_exit)},
        {"switches_occupied", static_cast<double>(on)},
        {"blocked_by_wall", static_cast<double>(blocked_by_wall_)},
        {"blocked_by_agent", static_cast<double>(blocked_by_agent_)},
        {"invalid_actions", static_cast<double>(invalid_actions_)},
    };
}

std::unique_ptr<agent::Environment> make_coop_switches(const CoopSwitchesConfig& config) {
    return std::make_unique<CoopSwitches>(config);
}

}  // namespace i2a::coop
