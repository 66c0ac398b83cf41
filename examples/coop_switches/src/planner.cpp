// The scripted planner: reads the inbox and the text state, decides this agent's switch per step
// (claims, the hub's assignment, or its own), and turns it into instructions and chat.
#include "i2a/coop_switches/planner.hpp"

#include <algorithm>
#include <mutex>

#include "coordination.hpp"
#include "i2a/coop_switches/view.hpp"
#include "i2a/coop_switches/vocabulary.hpp"
#include "navigation.hpp"

namespace i2a::coop {

using Mode = planner::ChatConfig::Mode;

struct CoopPlanner::Impl {
    CoopPlannerConfig config;
    std::size_t hub = 0;

    mutable std::mutex mutex;
    std::optional<std::uint64_t> episode;
    // What the messages said: decentralised, each agent's latest claim and the (round, sequence)
    // it came in; centralised, the hub's assignment.
    std::vector<int> claims;
    std::vector<std::pair<std::uint64_t, std::uint64_t>> claim_order;
    std::vector<int> assignment;
    // This agent's decision, made once per step (advance and emit of one step share it).
    bool decided = false;
    std::uint64_t decided_step = 0;
    int target = -1;
    int announced = -1;
    std::vector<std::string> hub_texts;
    std::size_t hub_sent = 0;
    std::string draft;
    std::uint64_t ignored = 0;
    planner::PlannerMetrics metrics;
    std::string last_failure;

    bool is_hub() const { return config.chat == Mode::Centralised && config.agent_index == hub; }

    void start_episode(std::uint64_t e) {
        episode = e;
        claims.assign(config.agents.size(), -1);
        claim_order.assign(config.agents.size(), {0, 0});
        assignment.assign(config.agents.size(), -1);
        decided = false;
        decided_step = 0;
        target = announced = -1;
        hub_texts.clear();
        hub_sent = 0;
    }

    void take_in(const msg::ChatMessage& m) {
        const auto who = std::find(config.agents.begin(), config.agents.end(), m.sender);
        if (who == config.agents.end()) {
            ++ignored;
            return;
        }
        const auto j = static_cast<std::size_t>(who - config.agents.begin());
        if (config.chat == Mode::Decentralised) {
            const std::optional<int> k = coord::read_claim(m.text);
            if (!k) {
                ++ignored;
                return;
            }
            const std::pair<std::uint64_t, std::uint64_t> order{m.round, m.sequence_number};
            if (claims[j] < 0 || order > claim_order[j]) {
                claims[j] = *k;
                claim_order[j] = order;
            }
        } else if (config.chat != Mode::Centralised || j != hub ||
                   !coord::read_assignment(m.text, config.agents, assignment)) {
            ++ignored;
        }
    }

    // The view of this call, with the inbox taken in; null when the text state does not parse.
    std::optional<CoopView> absorb(const planner::PlannerContext& c) {
        if (!c.observation) return std::nullopt;
        if (!episode || *episode != c.observation->episode) start_episode(c.observation->episode);
        for (const auto& m : c.inbox) take_in(m);
        ParsedView p = parse_text_state(c.observation->text_state);
        if (!p.view) {
            ++metrics.failures[static_cast<std::size_t>(planner::FailureKind::MissingField)];
            last_failure = "missing_field: the observation has no coop_switches text state: " + p.error;
            return std::nullopt;
        }
        if (p.view->agents.size() != config.agents.size() || p.view->self != config.agent_index) {
            ++metrics.failures[static_cast<std::size_t>(planner::FailureKind::MissingField)];
            last_failure = "missing_field: the text state shows agent " + std::to_string(p.view->self) + " of " +
                           std::to_string(p.view->agents.size()) + ", this planner is agent " +
                           std::to_string(config.agent_index) + " of " + std::to_string(config.agents.size());
            return std::nullopt;
        }
        decide(c.step, *p.view);
        return std::move(p.view);
    }

    void decide(std::uint64_t step, const CoopView& v) {
        if (decided && step <= decided_step) return;
        decided = true;
        decided_step = step;
        const std::size_t self = config.agent_index;
        if (config.chat == Mode::Decentralised) {
            target = coord::choose_claim(v, claims, self, target);
            return;
        }
        if (config.chat == Mode::Off || is_hub()) {
            if (assignment[self] < 0) {
                assignment = coord::greedy_assignment(v);
                if (is_hub()) hub_texts = coord::assignment_texts(config.agents, assignment, config.max_message_chars);
            }
        }
        target = assignment[self];
    }

    bool ready() const {
        if (target < 0) return false;
        if (config.chat != Mode::Decentralised) return true;
        return coord::claim_final(claims, config.agent_index, target);
    }

    std::string instruction(const std::optional<CoopView>& v) const {
        CoopInstruction in;
        in.wait_steps = config.wait_steps;
        if (v && v->door_open) {
            in.wait_steps = 0;
            if (!nav::parked_at_exit(*v)) in.command = CoopInstruction::Command::GoToExit;
        } else if (v && ready() && static_cast<std::size_t>(target) < v->layout.switches.size()) {
            const bool on_it = v->position() == v->layout.switches.at(static_cast<std::size_t>(target));
            in.command = on_it ? CoopInstruction::Command::HoldSwitch : CoopInstruction::Command::GoToSwitch;
            in.switch_index = target;
        }
        return to_text(in);
    }
};

CoopPlanner::CoopPlanner(const CoopPlannerConfig& config) : impl_(std::make_unique<Impl>()) {
    check_config(config);
    impl_->config = config;
    if (config.chat == Mode::Centralised && !config.hub.empty()) {
        impl_->hub = static_cast<std::size_t>(std::find(config.agents.begin(), config.agents.end(), config.hub) -
                                              config.agents.begin());
    }
    impl_->start_episode(0);
    impl_->episode.reset();
}

CoopPlanner::~CoopPlanner() = default;

planner::AdvanceResult CoopPlanner::advance(const planner::PlannerContext& context) {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.metrics.advance_calls;
    planner::AdvanceResult r;
    const std::optional<CoopView> v = m.absorb(context);
    if (!v) return r;
    r.updated = true;
    m.draft = m.instruction(v);
    if (!context.may_broadcast) return r;
    if (m.config.chat == Mode::Decentralised && m.target >= 0 && m.target != m.announced) {
        r.message = planner::ChatOut{"@all", coord::claim_text(m.target)};
        m.announced = m.target;
    } else if (m.is_hub() && m.hub_sent < m.hub_texts.size()) {
        r.message = planner::ChatOut{"@all", m.hub_texts[m.hub_sent++]};
    }
    return r;
}

planner::EmitResult CoopPlanner::emit(const planner::PlannerContext& context) {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.metrics.emit_calls;
    const std::optional<CoopView> v = m.absorb(context);
    m.draft = m.instruction(v);
    planner::EmitResult r;
    r.instruction = m.draft;
    return r;
}

planner::PlannerMetrics CoopPlanner::metrics() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->metrics;
}

planner::PlannerState CoopPlanner::state() const {
    const Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.mutex);
    planner::PlannerState s;
    const std::vector<int>& known = m.config.chat == Mode::Decentralised ? m.claims : m.assignment;
    for (std::size_t j = 0; j < known.size(); ++j) {
        if (known[j] >= 0 && j != m.config.agent_index) {
            s.memory.push_back(m.config.agents[j] +
                               (m.config.chat == Mode::Decentralised ? " claims" : " is assigned") + " switch " +
                               std::to_string(known[j]));
        }
    }
    if (m.target >= 0) {
        s.plan = "take switch " + std::to_string(m.target) + (m.ready() ? "" : " (not settled yet)") +
                 ", wait there until the door opens, then go to the exit";
    } else {
        s.plan = "find a switch";
    }
    s.draft_instruction = m.draft;
    return s;
}

std::string CoopPlanner::last_failure() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->last_failure;
}

std::optional<int> CoopPlanner::target_switch() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->target < 0) return std::nullopt;
    return impl_->target;
}

std::uint64_t CoopPlanner::messages_ignored() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->ignored;
}

std::unique_ptr<planner::Planner> make_coop_planner(const CoopPlannerConfig& config) {
    return std::make_unique<CoopPlanner>(config);
}

}  // namespace i2a::coop
