// i2a — the `fallback` planner: a chain of planners, the first that works is used.
//
// Calls go to the planner in use (at first the chain's first). After `failures` failed calls in a
// row, or one call that runs past `latency_budget`, the next planner of the chain takes over (the
// last one stays in use whatever it does). While a later planner is in use, an advance is sent to
// the first planner every `retry_primary` (a probe); when it succeeds the chain goes back to it.
// Each switch is counted in PlannerMetrics (fallback_*) and reported through take_events().
#pragma once

#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

class FallbackPlanner final : public Planner {
  public:
    using Clock = std::chrono::steady_clock;

    /// `chain` holds at least one planner (throws i2a::ConfigError otherwise), in order of
    /// preference. With a latency budget each planner's advance and emit run on two worker threads
    /// of this object (started here, joined by the destructor), so that a call that hangs can be
    /// abandoned; without one they run on the caller's thread.
    FallbackPlanner(FallbackConfig config, std::vector<std::unique_ptr<Planner>> chain);
    ~FallbackPlanner() override;

    std::string_view kind() const noexcept override { return "fallback"; }
    AdvanceResult advance(const PlannerContext& context) override;
    EmitResult emit(const PlannerContext& context) override;
    /// The chain's counters summed, plus the fallback_* counters. A call abandoned after the
    /// latency budget counts as a `timeout` failure here.
    PlannerMetrics metrics() const override;
    /// The state of the planner in use.
    PlannerState state() const override;
    void interrupt() noexcept override;
    std::string last_failure() const override;
    std::vector<std::string> take_events() override;

    /// Index in the chain of the planner in use.
    std::size_t active() const;

  private:
    struct Member;
    enum class Outcome { Ok, Neutral, Failed, OverBudget, Busy };
    template <class R, class F>
    Outcome call(Member& member, bool is_advance, F&& fn, R& out);
    // Counts the outcome of a call of member `index`; may move the chain on. Returns true when it did.
    bool record(std::size_t index, Outcome outcome, const char* what);
    void note(std::string event);

    FallbackConfig config_;
    std::vector<std::unique_ptr<Member>> chain_;
    mutable std::mutex mutex_;
    std::size_t active_ = 0;
    int consecutive_failures_ = 0;
    Clock::time_point next_probe_{};
    std::uint64_t switches_ = 0, returns_ = 0, probes_ = 0, over_budget_ = 0;
    std::vector<std::string> events_;  ///< bounded: the oldest are dropped past 64
    std::string last_failure_;
};

}  // namespace i2a::planner
