// The scripted controller: the vocabulary executed from the text state, with completion.
#include "i2a/coop_switches/controller.hpp"

#include <algorithm>

#include "i2a/coop_switches/view.hpp"
#include "navigation.hpp"

namespace i2a::coop {

namespace {

// Progress below any reachable one (the goal cannot be reached at all, e.g. the door is closed).
constexpr long no_way = -1000000;

long progress_to(const CoopView& v, const std::vector<Cell>& goals) {
    const std::vector<int> d = nav::distances(v, goals, nav::Blockers{});
    const int here = d[v.layout.index(v.position())];
    return here == nav::unreachable ? no_way : -static_cast<long>(here);
}

}  // namespace

CoopController::CoopController(const CoopControllerConfig& config) : config_(config) { check_config(config_); }

std::string CoopController::set_instruction(const std::string& text) {
    instruction_.reset();
    ParsedInstruction p = parse_instruction(text);
    if (!p.instruction) return p.error;
    const CoopInstruction& in = *p.instruction;
    if (in.command == CoopInstruction::Command::GoToSwitch && switches_seen_ > 0 &&
        static_cast<std::size_t>(in.switch_index) >= switches_seen_) {
        return "switch " + std::to_string(in.switch_index) + " does not exist: this puzzle has switches 0 to " +
               std::to_string(switches_seen_ - 1);
    }
    instruction_ = in;
    steps_in_force_ = 0;
    steps_without_progress_ = 0;
    blocked_steps_ = 0;
    return {};
}

void CoopController::clear_instruction() { instruction_.reset(); }

void CoopController::reset() {
    instruction_.reset();
    steps_in_force_ = steps_without_progress_ = blocked_steps_ = 0;
    last_agents_.clear();
    still_.clear();
}

void CoopController::track_movement(const CoopView& v) {
    if (last_agents_.size() != v.agents.size()) {
        // Nothing seen yet: take everyone for standing until seen moving.
        still_.assign(v.agents.size(), 2);
    } else {
        for (std::size_t j = 0; j < v.agents.size(); ++j)
            still_[j] = v.agents[j] == last_agents_[j] ? still_[j] + 1 : 0;
    }
    last_agents_ = v.agents;
}

CoopController::Decision CoopController::finish(Decision d) {
    if (d.stopped) {
        d.p_stop = 1.0f;
        d.discrete = static_cast<std::int32_t>(Move::Stay);
        instruction_.reset();
    }
    return d;
}

CoopController::Decision CoopController::step(const msg::Observation& observation) {
    Decision d;
    d.has_discrete = true;
    d.discrete = static_cast<std::int32_t>(Move::Stay);
    ParsedView parsed = parse_text_state(observation.text_state);
    if (!parsed.view) {
        ++bad_observations_;
        last_error_ = std::move(parsed.error);
        return d;
    }
    const CoopView& v = *parsed.view;
    switches_seen_ = v.layout.switches.size();
    track_movement(v);
    if (!instruction_) return d;
    const bool first = steps_in_force_ == 0;
    ++steps_in_force_;
    if (first) door_was_open_ = v.door_open;

    std::vector<Cell> goals;
    long progress = 0;
    switch (instruction_->command) {
        case CoopInstruction::Command::Wait: {
            const std::uint32_t n = instruction_->wait_steps ? instruction_->wait_steps : config_.wait_steps;
            d.stopped = (!door_was_open_ && v.door_open) || steps_in_force_ >= n;
            return finish(d);
        }
        case CoopInstruction::Command::HoldSwitch:
            d.stopped = v.door_open || (config_.hold_steps > 0 && steps_in_force_ >= config_.hold_steps);
            return finish(d);
        case CoopInstruction::Command::GoToSwitch: {
            const auto k = static_cast<std::size_t>(instruction_->switch_index);
            if (k >= v.layout.switches.size() || v.position() == v.layout.switches[k]) {
                d.stopped = true;
                return finish(d);
            }
            goals = {v.layout.switches[k]};
            progress = progress_to(v, goals);
            break;
        }
        case CoopInstruction::Command::GoToExit: {
            if (nav::parked_at_exit(v)) {
                d.stopped = true;
                return finish(d);
            }
            const std::vector<int> depth = nav::exit_depth(v.layout);
            const Cell me = v.position();
            if (v.layout.in_exit_room(me)) {
                const int own = depth[v.layout.index(me)];
                goals = nav::free_exit_cells(v, depth, own);
                progress = own;
            } else {
                goals = nav::free_exit_cells(v, depth, -1);
                progress = progress_to(v, goals);
            }
            break;
        }
    }

    // Right of way: around lower indices and agents that stand still; through the others.
    nav::Blockers blocks(v.agents.size(), false);
    for (std::size_t j = 0; j < v.agents.size(); ++j) blocks[j] = j < v.self || still_[j] >= 2;
    bool blocked = false;
    Move m = nav::toward(v, goals, blocks, v.self, blocked);
    // Next to a goal another agent stands on, make way at once: that agent may need to come out.
    const bool goal_taken = std::all_of(goals.begin(), goals.end(), [&](Cell g) { return v.occupied_by_other(g); });
    const bool beside_goal =
        std::any_of(goals.begin(), goals.end(), [&](Cell g) { return manhattan(g, v.position()) == 1; });
    if (!blocked) {
        blocked_steps_ = 0;
    } else if (++blocked_steps_ >= config_.sidestep_after || (goal_taken && beside_goal)) {
        m = nav::sidestep(v, goals, v.self + steps_in_force_);
        blocked_steps_ = 0;
    }
    d.discrete = static_cast<std::int32_t>(m);
    if (first || progress > best_progress_) {
        best_progress_ = progress;
        steps_without_progress_ = 0;
    } else if (config_.patience > 0 && ++steps_without_progress_ >= config_.patience) {
        ++gave_up_;
        d.stopped = true;
    }
    return finish(d);
}

std::unique_ptr<agent::ScriptedController> make_coop_controller(const CoopControllerConfig& config) {
    return std::make_unique<CoopController>(config);
}

}  // namespace i2a::coop
