// i2a — the actuation guard: per-agent limits on the actions that reach an environment.
//
// A scenario gives each agent an optional `guard:` (scenario.hpp). The same limits are enforced
// twice: by the agent before it writes its action, and by the environment node before it applies
// one, so that an action from a modified agent binary, or from any other writer on the action
// topic, is held to them too. The checks, in order:
//  - rate: at most `max_rate` actions per second (a sliding one-second window); one over it is
//    replaced by the no-op whatever `on_violation` says (time cannot be clamped);
//  - shape: a continuous vector of the wrong length, or a discrete action where the space has none
//    (or none where it has some), is replaced by the no-op;
//  - values: a continuous value that is not finite or lies outside its bounds, a discrete action not
//    in the allowlist (by default: every action of the space), and a continuous change from the
//    last action let through larger than `max_change`: with `clamp` each value is pulled into its
//    bounds (and within max_change of the last one; a non-finite value becomes the nearest bound
//    to 0; a discrete one outside the allowlist becomes the no-op), with `reject` the whole action
//    becomes the no-op.
// The no-op (the environment's discrete no-op, a zero vector) is always let through, and every
// violation is counted by cause.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/msg/messages.hpp"

namespace i2a::agent {

/// The `guard:` of one agent.
struct ActionGuardLimits {
    enum class OnViolation : std::uint8_t { Clamp, Reject };
    struct Bound {
        float low = -1.0f;
        float high = 1.0f;
    };
    bool enabled = false;             ///< a guard was configured for this agent
    std::vector<Bound> continuous;    ///< per dimension; empty = [-1, 1] each (the action space's range)
    std::vector<std::int32_t> discrete;  ///< allowlist; empty = every action of the space
    float max_change = 0.0f;          ///< largest change of a continuous value per step (0 = no limit)
    double max_rate = 0.0;            ///< actions per second (0 = no limit)
    OnViolation on_violation = OnViolation::Clamp;
};

/// "clamp" or "reject".
const char* to_string(ActionGuardLimits::OnViolation v) noexcept;

/// What a guard did, counted per agent.
struct GuardCounters {
    enum Cause : std::size_t { Rate, Shape, NotFinite, Bounds, Discrete, Change, causes };
    std::uint64_t actions = 0;   ///< actions checked
    std::uint64_t clamped = 0;   ///< let through with some values changed
    std::uint64_t rejected = 0;  ///< replaced by the no-op
    std::array<std::uint64_t, causes> violations{};  ///< by cause (one action may count several)
    std::uint64_t total_violations() const noexcept;
};

/// "rate", "shape", "not_finite", "bounds", "discrete", "change".
const char* to_string(GuardCounters::Cause cause) noexcept;

/// One agent's guard. Not thread-safe; allocates only at construction.
class ActionGuard {
public:
    enum class Verdict : std::uint8_t { Passed, Clamped, Rejected };

    /// Throws i2a::ConfigError when the limits do not fit `space` (bounds count, allowlist ids).
    ActionGuard(ActionGuardLimits limits, ActionSpace space);

    /// Checks `action` at time `now` and fixes it in place (clamped, or the no-op). Keeps the
    /// agent id, episode, step, stamp and instruction id.
    Verdict apply(msg::Action& action, std::chrono::steady_clock::time_point now) noexcept;
    /// A new episode: the change limit starts again from the next action.
    void reset() noexcept;

    const GuardCounters& counters() const noexcept { return counters_; }
    const ActionGuardLimits& limits() const noexcept { return limits_; }

private:
    bool admit(std::chrono::steady_clock::time_point now) noexcept;
    void make_noop(msg::Action& action) const noexcept;
    bool is_noop(const msg::Action& action) const noexcept;
    void remember(const msg::Action& action) noexcept;

    ActionGuardLimits limits_;
    ActionSpace space_;
    GuardCounters counters_;
    std::vector<float> last_;       // the continuous values last let through
    bool have_last_ = false;
    std::vector<std::chrono::steady_clock::time_point> window_;  // ring of admitted times
    std::size_t window_next_ = 0, window_size_ = 0;
};

}  // namespace i2a::agent
