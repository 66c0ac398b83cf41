#include "i2a/middleware/endpoint_state.hpp"

#include <algorithm>

#include "wait_signal.hpp"

namespace i2a::mw {

EndpointState::~EndpointState() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : signals_) s->forget(this);
}

void EndpointState::attach(const std::shared_ptr<WaitSignal>& signal) {
    std::lock_guard<std::mutex> lock(mutex_);
    signals_.push_back(signal);
}

void EndpointState::detach(const WaitSignal* signal) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    signals_.erase(std::remove_if(signals_.begin(), signals_.end(), [&](const auto& s) { return s.get() == signal; }),
                   signals_.end());
}

void EndpointState::post_matched(std::int32_t current, std::int32_t change) noexcept {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        counters_.matched = current;
        if (change > 0) counters_.matched_total += static_cast<std::uint64_t>(change);
    }
    changed_.notify_all();
}

void EndpointState::post_data_available() noexcept {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        ++counters_.data_available;
        ++data_generation_;
        // Under the lock, so that a set cannot detach (and go) in between. Lock order: this state's
        // mutex, then the signal's; a WaitSet never takes a state's mutex while holding its signal's.
        for (const auto& s : signals_) s->notify();
    }
    changed_.notify_all();
}

void EndpointState::post_deadline_missed(std::uint32_t change) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.deadline_missed += change;
}

void EndpointState::post_incompatible_qos(std::uint32_t change, std::int32_t last_policy_id) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.incompatible_qos += change;
    counters_.last_incompatible_policy = last_policy_id;
}

void EndpointState::post_sample_lost(std::uint32_t change) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.sample_lost += change;
}

void EndpointState::post_sample_rejected(std::uint32_t change) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.sample_rejected += change;
}

void EndpointState::post_liveliness_lost(std::uint32_t change) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.liveliness_lost += change;
}

void EndpointState::post_liveliness_changed(std::int32_t alive_count, std::uint32_t change) noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.alive_writers = alive_count;
    counters_.liveliness_changed += change;
}

void EndpointState::post_dropped(std::uint64_t filtered, std::uint64_t malformed) noexcept {
    if (filtered == 0 && malformed == 0) return;
    std::lock_guard<std::mutex> lock(mutex_);
    counters_.filtered += filtered;
    counters_.malformed += malformed;
}

EndpointCounters EndpointState::counters() const noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return counters_;
}

bool EndpointState::wait_matched(std::int32_t count, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return counters_.matched >= count; });
}

std::uint64_t EndpointState::data_generation() const noexcept {
    std::lock_guard<std::mutex> lock(mutex_);
    return data_generation_;
}

bool EndpointState::wait_data_since(std::uint64_t generation, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return data_generation_ != generation; });
}

void EndpointState::wake_all() noexcept { changed_.notify_all(); }

}  // namespace i2a::mw
