// The planner engine's state and threads, shared by engine.cpp (the advance and emit loops,
// instructions) and engine_chat.cpp (chat rounds). Private to i2a::planner.
#pragma once

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "i2a/planner_gateway/engine.hpp"

namespace i2a::planner {

using Clock = std::chrono::steady_clock;

/// Mean over every sample; p95 and max over a ring of the last 1024.
class Recorder {
public:
    void add(double v) {
        ++count_;
        sum_ += v;
        ring_[next_] = v;
        next_ = (next_ + 1) % ring_.size();
        filled_ = std::min(filled_ + 1, ring_.size());
    }
    LatencyStats stats() const;

private:
    std::array<double, 1024> ring_{};
    std::size_t next_ = 0;
    std::size_t filled_ = 0;
    std::uint64_t count_ = 0;
    double sum_ = 0.0;
};

std::string trim(const std::string& s);
std::int64_t now_ns();

struct PlannerEngine::Impl {
    std::unique_ptr<Planner> planner;
    EngineOptions options;
    InstructionSink instruction_sink;
    ChatSink chat_sink;
    std::uint64_t epoch = 0;

    // ---- lifecycle (lifecycle_mutex) ----
    std::mutex lifecycle_mutex;
    bool started = false;
    std::thread advance_thread;
    std::thread emit_thread;

    // ---- loop state (mutex) ----
    mutable std::mutex mutex;
    mutable std::condition_variable changed;
    bool stopping = false;
    std::shared_ptr<const msg::Observation> latest;
    std::uint64_t observation_seq = 0;  // counts observations (steps may restart with an episode)
    std::uint64_t advanced_seq = 0;
    Clock::time_point last_advance_start{};
    bool advanced_any = false;
    float p_stop = 0.0f;
    std::optional<msg::StopEvent> last_stop;
    std::uint64_t instruction_id = 0;
    std::string instruction_text;
    std::uint64_t instruction_step = 0;
    bool issued_any = false;
    bool emit_pending = false;
    EmitReason emit_reason = EmitReason::First;
    std::uint64_t pending_stop_step = 0;
    Clock::time_point stop_received_at{};
    std::uint64_t draft_generation = 0;  // bumped when the planner's draft may have changed
    std::uint64_t attempted_generation = ~0ull;
    Clock::time_point attempted_at{};
    // An issued instruction the sink refused: retried by the emit thread until written or replaced.
    std::optional<msg::Instruction> unsent;
    int unsent_failures = 0;
    std::uint64_t written = 0;  // instructions the sink accepted
    Clock::time_point unsent_retry_at{};
    // Received chat waiting for its round, then released; each call kind has its cursor, so
    // advance and emit each see every message.
    std::deque<msg::ChatMessage> pending_chat;
    std::deque<msg::ChatMessage> released;
    std::uint64_t released_base = 0;  // index of released.front()
    std::uint64_t advance_cursor = 0;
    std::uint64_t emit_cursor = 0;
    GatewayMetrics metrics;
    Recorder advance_ms, emit_ms, call_ms, staleness;

    // ---- outgoing chat (chat_mutex, taken before `mutex` when both are needed) ----
    std::mutex chat_mutex;
    std::uint64_t chat_sequence = 0;
    std::optional<std::uint64_t> last_chat_round;  // the round of the last message sent
    struct Held {
        std::uint64_t round;
        ChatOut out;
    };
    std::optional<Held> held_chat;  // the message waiting for the next round

    mutable std::mutex log_mutex;

    // engine.cpp
    void log(const std::string& line) const noexcept;
    std::uint64_t step() const { return latest ? latest->step : 0; }
    void request_emit(EmitReason reason);
    PlannerContext context(EmitReason reason, bool for_emit);
    PlannerMetrics planner_metrics() const noexcept;
    void count_exception(const char* call, const std::string& what);
    std::optional<std::string> budget_spent(const PlannerMetrics& m) const;
    bool wait_for_advance(std::unique_lock<std::mutex>& lock);
    void advance_once();
    void offline_advance(const PlannerContext& c);
    AdvanceResult call_advance(const PlannerContext& c, const PlannerMetrics& before, double& ms);
    /// Runs `once` until stopping; nothing it throws leaves the thread.
    void run_loop(const char* name, void (Impl::*once)());
    std::uint64_t stop_observation_step() const;
    bool waiting_for_stop_observation() const;
    bool emit_due() const;
    std::optional<Clock::time_point> next_emit_wake() const;
    void emit_once();
    void issue(const PlannerContext& c, EmitReason reason, std::uint64_t stop_step, const std::string& text);
    void publish_unsent();
    void log_failures(std::uint64_t before) const;

    // engine_chat.cpp
    /// Moves pending messages whose round is below `now` to `released` and returns those the call
    /// kind has not seen. `mutex` held.
    std::vector<msg::ChatMessage> release_chat(std::uint64_t now, bool for_emit);
    /// Checks and sends one message for round `round`, or holds it when this round already has one.
    void send_chat(std::uint64_t round, const ChatOut& out);
    /// Sends the held message once `round` is past the last one sent.
    void flush_held_chat(std::uint64_t round);
    void receive_chat(msg::ChatMessage message);

private:
    bool write_chat(std::uint64_t round, const std::string& to, const std::string& text);  // chat_mutex held
};

}  // namespace i2a::planner
