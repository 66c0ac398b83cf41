// The actuation guard (guard.hpp): plain logic, shared by the agent's controller thread and the
// environment node.
#include "i2a/agent/guard.hpp"

#include <algorithm>
#include <cmath>

#include "i2a/core/error.hpp"

namespace i2a::agent {

const char* to_string(ActionGuardLimits::OnViolation v) noexcept {
    return v == ActionGuardLimits::OnViolation::Reject ? "reject" : "clamp";
}

const char* to_string(GuardCounters::Cause cause) noexcept {
    switch (cause) {
        case GuardCounters::Rate: return "rate";
        case GuardCounters::Shape: return "shape";
        case GuardCounters::NotFinite: return "not_finite";
        case GuardCounters::Bounds: return "bounds";
        case GuardCounters::Discrete: return "discrete";
        case GuardCounters::Change: return "change";
        case GuardCounters::causes: break;
    }
    return "unknown";
}

std::uint64_t GuardCounters::total_violations() const noexcept {
    std::uint64_t n = 0;
    for (std::uint64_t v : violations) n += v;
    return n;
}

ActionGuard::ActionGuard(ActionGuardLimits limits, ActionSpace space) : limits_(std::move(limits)), space_(std::move(space)) {
    if (limits_.continuous.empty()) limits_.continuous.assign(space_.continuous, ActionGuardLimits::Bound{});
    if (limits_.continuous.size() != space_.continuous) {
        throw ConfigError("", 0, "guard.continuous",
                          "gives " + std::to_string(limits_.continuous.size()) + " bounds; the action space has " +
                              std::to_string(space_.continuous) + " continuous dimension(s)");
    }
    for (const auto& b : limits_.continuous) {
        if (!(std::isfinite(b.low) && std::isfinite(b.high) && b.low <= b.high)) {
            throw ConfigError("", 0, "guard.continuous", "each bound needs finite low <= high");
        }
    }
    for (std::int32_t d : limits_.discrete) {
        if (d < 0 || d >= space_.discrete) {
            throw ConfigError("", 0, "guard.discrete",
                              "action " + std::to_string(d) + " is not in the action space (0.." +
                                  std::to_string(space_.discrete - 1) + ")");
        }
    }
    if (!(limits_.max_change >= 0.0f) || !(limits_.max_rate >= 0.0)) {
        throw ConfigError("", 0, "guard", "max_change and max_rate must not be negative");
    }
    last_.assign(space_.continuous, 0.0f);
    if (limits_.max_rate > 0.0) window_.resize(static_cast<std::size_t>(std::max(1.0, std::floor(limits_.max_rate))));
}

void ActionGuard::reset() noexcept { have_last_ = false; }

// A sliding window: n = max(1, floor(rate)) actions in any n / rate seconds.
bool ActionGuard::admit(std::chrono::steady_clock::time_point now) noexcept {
    if (window_.empty()) return true;
    const std::size_t n = window_.size();
    const auto span = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(static_cast<double>(n) / limits_.max_rate));
    if (window_size_ == n) {
        const auto oldest = window_[window_next_];  // the ring is full: the next slot holds the oldest
        if (now - oldest < span) return false;
    }
    window_[window_next_] = now;
    window_next_ = (window_next_ + 1) % n;
    window_size_ = std::min(window_size_ + 1, n);
    return true;
}

void ActionGuard::make_noop(msg::Action& a) const noexcept {
    a.has_discrete = space_.discrete > 0;
    a.discrete = space_.discrete > 0 ? space_.noop : 0;
    // assign within capacity: the action's buffer is reused, so this allocates only the first time.
    a.continuous.assign(space_.continuous, 0.0f);
}

bool ActionGuard::is_noop(const msg::Action& a) const noexcept {
    if (a.has_discrete != (space_.discrete > 0)) return false;
    if (a.has_discrete && a.discrete != space_.noop) return false;
    if (a.continuous.size() != space_.continuous) return false;
    return std::all_of(a.continuous.begin(), a.continuous.end(), [](float v) { return v == 0.0f; });
}

void ActionGuard::remember(const msg::Action& a) noexcept {
    std::copy(a.continuous.begin(), a.continuous.end(), last_.begin());
    have_last_ = true;
}

ActionGuard::Verdict ActionGuard::apply(msg::Action& a, std::chrono::steady_clock::time_point now) noexcept {
    ++counters_.actions;
    auto& v = counters_.violations;
    if (!admit(now)) {
        ++v[GuardCounters::Rate];
        ++counters_.rejected;
        make_noop(a);
        remember(a);
        return Verdict::Rejected;
    }
    if (is_noop(a)) {
        remember(a);
        return Verdict::Passed;
    }
    const bool shape_ok = a.continuous.size() == space_.continuous && a.has_discrete == (space_.discrete > 0);
    if (!shape_ok) {
        ++v[GuardCounters::Shape];
        ++counters_.rejected;
        make_noop(a);
        remember(a);
        return Verdict::Rejected;
    }
    const bool reject = limits_.on_violation == ActionGuardLimits::OnViolation::Reject;
    bool violated = false;
    if (a.has_discrete) {
        const bool in_space = a.discrete >= 0 && a.discrete < space_.discrete;
        const bool allowed = in_space && (limits_.discrete.empty() || std::find(limits_.discrete.begin(), limits_.discrete.end(),
                                                                                a.discrete) != limits_.discrete.end());
        if (!allowed && a.discrete != space_.noop) {
            ++v[GuardCounters::Discrete];
            violated = true;
            a.discrete = space_.noop;  // nothing to clamp a discrete choice to
        }
    }
    bool not_finite = false, bounds = false, change = false;
    for (std::size_t k = 0; k < a.continuous.size(); ++k) {
        const auto& b = limits_.continuous[k];
        float x = a.continuous[k];
        if (!std::isfinite(x)) {
            not_finite = true;
            x = std::clamp(0.0f, b.low, b.high);
        } else if (x < b.low || x > b.high) {
            bounds = true;
            x = std::clamp(x, b.low, b.high);
        }
        if (limits_.max_change > 0.0f && have_last_ && std::fabs(x - last_[k]) > limits_.max_change) {
            change = true;
            x = std::clamp(x, last_[k] - limits_.max_change, last_[k] + limits_.max_change);
            x = std::clamp(x, b.low, b.high);
        }
        a.continuous[k] = x;
    }
    if (not_finite) ++v[GuardCounters::NotFinite];
    if (bounds) ++v[GuardCounters::Bounds];
    if (change) ++v[GuardCounters::Change];
    violated = violated || not_finite || bounds || change;
    if (!violated) {
        remember(a);
        return Verdict::Passed;
    }
    if (reject) {
        ++counters_.rejected;
        make_noop(a);
        remember(a);
        return Verdict::Rejected;
    }
    ++counters_.clamped;
    remember(a);
    return Verdict::Clamped;
}

}  // namespace i2a::agent
