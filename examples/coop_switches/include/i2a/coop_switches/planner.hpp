// i2a — coop_switches: the scripted planner, which coordinates the agents over chat.
//
// It reads only its PlannerContext: the observation's text state, the chat inbox (messages of
// earlier rounds), and the instruction in force. It never asks for proactive emits: it is made for
// the on_stop instruction mode, and the bounded waits it issues ("wait N steps") bring it back
// regularly while the switches are being settled.
//
// Decentralised (every planner may send one message per call, to "@all" here):
//   - each planner claims a switch with "claim switch K" to @all, and claims again when its claim
//     changes; it claims the nearest switch (by path length) that no lower-index agent claims,
//     preferring one nobody claims; a switch claimed by two agents belongs to the lower index.
//   - its claim is final once every lower-index agent's claim is known and final, and none of
//     them claims its switch (the same rule, applied from agent 0 up, by every planner on the same
//     messages). Until then it says "wait N steps"; then "go to switch K", then "wait on your switch".
// Centralised (only the hub speaks):
//   - the hub assigns every agent a switch from its observation (closest agent-switch pairs
//     first) and sends the assignment to "@all" as "assign switch: agent_0=3, agent_1=0, ...",
//     in as many messages (one per round) as max_message_chars needs; spokes never send.
//   - every agent waits until it knows its switch, then goes to it and waits on it.
// Off: every planner computes the hub's assignment itself from its first observation; no messages.
//
// In every mode: once the door is open, "go to the exit"; in the exit room with no free cell
// deeper, "wait". An unparseable text state is counted (failure MissingField) and answered "wait".
#pragma once

#include <memory>
#include <optional>

#include "i2a/coop_switches/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::coop {

/// advance and emit may run at the same time (the Planner contract): one mutex guards the state.
/// Both derive the decision for a step from the same inputs (the observation of the step and the
/// messages of earlier rounds), so which of the two runs first does not change what it decides.
class CoopPlanner final : public planner::Planner {
  public:
    /// Throws i2a::ConfigError (check_config).
    explicit CoopPlanner(const CoopPlannerConfig& config);
    ~CoopPlanner() override;

    std::string_view kind() const noexcept override { return "coop_switches"; }
    planner::AdvanceResult advance(const planner::PlannerContext& context) override;
    planner::EmitResult emit(const planner::PlannerContext& context) override;
    planner::PlannerMetrics metrics() const override;
    planner::PlannerState state() const override;
    std::string last_failure() const override;

    /// The switch this agent is to take (its claim or assignment), if it has one yet.
    std::optional<int> target_switch() const;
    /// Chat messages it could not read (unknown sender or text); they change nothing.
    std::uint64_t messages_ignored() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The planner the runtime makes from configuration. Throws i2a::ConfigError.
std::unique_ptr<planner::Planner> make_coop_planner(const CoopPlannerConfig& config);

}  // namespace i2a::coop
