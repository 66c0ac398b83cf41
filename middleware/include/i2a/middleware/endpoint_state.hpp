// i2a — the state a backend's listener posts to: counters and wake-ups for waits.
//
// Listener callbacks run on vendor threads. They only post here: each call takes a short,
// uncontended lock, updates a counter and notifies waiters; none blocks, allocates or throws.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "i2a/middleware/status.hpp"

namespace i2a::mw {

class WaitSignal;

class EndpointState {
public:
    EndpointState() = default;
    EndpointState(const EndpointState&) = delete;
    EndpointState& operator=(const EndpointState&) = delete;
    /// Tells every WaitSet it is attached to that it is gone.
    ~EndpointState();

    // ---- posted by backends (any thread) ----
    /// The matched count is now `current`; `change` new matches were made since the last call.
    void post_matched(std::int32_t current, std::int32_t change) noexcept;
    void post_data_available() noexcept;
    void post_deadline_missed(std::uint32_t change) noexcept;
    void post_incompatible_qos(std::uint32_t change, std::int32_t last_policy_id) noexcept;
    void post_sample_lost(std::uint32_t change) noexcept;
    void post_sample_rejected(std::uint32_t change) noexcept;
    void post_liveliness_lost(std::uint32_t change) noexcept;
    void post_liveliness_changed(std::int32_t alive_count, std::uint32_t change) noexcept;
    /// A take or read dropped samples: `filtered` excluded by the reader's keys, `malformed` undecodable.
    void post_dropped(std::uint64_t filtered, std::uint64_t malformed) noexcept;

    // ---- read by the API (any thread) ----
    EndpointCounters counters() const noexcept;
    /// Blocks until `matched >= count` or the timeout passes; returns whether the count was reached.
    bool wait_matched(std::int32_t count, std::chrono::nanoseconds timeout) const;
    /// A counter bumped by every data-available notification. Read it, check the reader cache,
    /// then wait_data_since(generation): a notification between the two is never lost.
    std::uint64_t data_generation() const noexcept;
    /// Blocks until data_generation() differs from `generation` or the timeout passes.
    bool wait_data_since(std::uint64_t generation, std::chrono::nanoseconds timeout) const;
    /// Wakes every waiter (used when an endpoint is closing).
    void wake_all() noexcept;

    // ---- WaitSet attachment (waitset.cpp) ----
    /// From now on every data-available notification also wakes `signal`.
    void attach(const std::shared_ptr<WaitSignal>& signal);
    void detach(const WaitSignal* signal) noexcept;

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    EndpointCounters counters_;
    std::uint64_t data_generation_ = 0;
    std::vector<std::shared_ptr<WaitSignal>> signals_;
};

}  // namespace i2a::mw
