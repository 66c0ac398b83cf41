// i2a — planners that need no model: `scripted` (rules over the observation), `replay`
// (instructions and timings from a file) and `human` (a person at a terminal).
#pragma once

#include <memory>
#include <ostream>

#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

/// Evaluates its rules on every advance; the first rule whose conditions all hold becomes the
/// draft. Asks to emit (proactive mode) when the draft differs from the instruction in force.
/// emit returns the draft (re-evaluated on the emit's context) or nothing when no rule matches.
class ScriptedPlanner final : public Planner {
public:
    /// Throws i2a::ConfigError for an invalid regex or an empty rule list.
    explicit ScriptedPlanner(const PlannerConfig& config);
    ~ScriptedPlanner() override;

    std::string_view kind() const noexcept override { return "scripted"; }
    AdvanceResult advance(const PlannerContext& context) override;
    EmitResult emit(const PlannerContext& context) override;
    PlannerMetrics metrics() const override;
    PlannerState state() const override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Issues the entries of a replay file in order, each at most once (unless `loop`). An entry with
/// `at_step` is not issued before that step, and asks to be issued once the step is reached.
/// advance and emit sleep `advance_latency` / `emit_latency` to stand in for a slow planner
/// (interrupt() cuts the sleep short).
class ReplayPlanner final : public Planner {
public:
    /// Throws i2a::ConfigError when the replay has no entries.
    explicit ReplayPlanner(const PlannerConfig& config);
    ~ReplayPlanner() override;

    std::string_view kind() const noexcept override { return "replay"; }
    AdvanceResult advance(const PlannerContext& context) override;
    EmitResult emit(const PlannerContext& context) override;
    PlannerMetrics metrics() const override;
    PlannerState state() const override;
    void interrupt() noexcept override;
    /// Entries issued so far.
    std::size_t issued() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// A person types instructions in a terminal. A line of text is the next instruction; a line
/// `@peer text` or `@all text` is a chat message; `/help` lists the commands. Received chat,
/// stop events and (optionally) the observation's step and text state are printed to `out`.
/// Lines are read on a thread of its own from `input_fd` (standard input by default).
class HumanPlanner final : public Planner {
public:
    /// `out` must outlive the planner. Throws i2a::Error when the reader thread cannot start.
    HumanPlanner(const PlannerConfig& config, int input_fd, std::ostream& out);
    ~HumanPlanner() override;

    std::string_view kind() const noexcept override { return "human"; }
    AdvanceResult advance(const PlannerContext& context) override;
    EmitResult emit(const PlannerContext& context) override;
    PlannerMetrics metrics() const override;
    PlannerState state() const override;
    void interrupt() noexcept override;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::planner
