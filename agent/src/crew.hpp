// The agents of one process: their DDS endpoints, the DDS thread that takes instructions and sends
// heartbeats, and one controller thread per group of agents that share a controller. Private to
// i2a::agent; Agent and AgentGroup are its public faces.
#pragma once

#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "i2a/agent/agent.hpp"
#include "i2a/agent/mailbox.hpp"
#include "i2a/controller/controller.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/waitset.hpp"
#include "i2a/msg/instruction_order.hpp"
#include "i2a/planner_gateway/gateway.hpp"

namespace i2a::agent {

/// The agent id an environment node uses on i2a/status (its own heartbeat, and the end of a run).

/// What the DDS thread hands the controller thread: fixed size and trivially copyable (mailbox.hpp).
struct InstructionSlot {
    controller::Setpoint setpoint;  ///< instruction_id = this agent's own sequence (1, 2, ...)
    msg::InstructionRef ref;        ///< its identity on the wire
    std::uint64_t issued_step = 0;
    std::uint32_t text_size = 0;
    std::array<char, 512> text{};   ///< for scripted controllers and logs (cut to fit)
};

/// Mean over all samples, p95 over the last 1024; fixed size (the controller thread adds to it).
class StepStats {
public:
    void add(double v) noexcept {
        ++count_;
        sum_ += v;
        ring_[next_] = v;
        next_ = (next_ + 1) % ring_.size();
        if (filled_ < ring_.size()) ++filled_;
    }
    planner::LatencyStats stats() const;
    /// The last (at most 1024) values, oldest first.
    std::vector<double> values() const;

private:
    std::array<double, 1024> ring_{};
    std::size_t next_ = 0, filled_ = 0;
    std::uint64_t count_ = 0;
    double sum_ = 0.0;
};

/// What the controller thread reports for the log: fixed size, so that it formats nothing itself.
struct ControlEvent {
    enum class Kind : std::uint8_t { Consumed, Stopped, Refused, Waiting } kind = Kind::Consumed;
    std::uint64_t episode = 0, step = 0;
    msg::InstructionRef ref;
    float p_stop = 0.0f;
    msg::StopCause cause = msg::StopCause::Head;
    std::uint64_t staleness = 0;
};

/// A single-producer (controller thread), single-consumer (DDS thread) ring of events; an event
/// that finds it full is dropped and counted.
class EventRing {
public:
    bool push(const ControlEvent& e) noexcept {
        const std::size_t head = head_.load(std::memory_order_relaxed);
        if (head - tail_.load(std::memory_order_acquire) >= ring_.size()) {
            dropped_.fetch_add(1, std::memory_order_relaxed);
            return false;
        }
        ring_[head % ring_.size()] = e;
        head_.store(head + 1, std::memory_order_release);
        return true;
    }
    bool pop(ControlEvent& out) noexcept {
        const std::size_t tail = tail_.load(std::memory_order_relaxed);
        if (tail == head_.load(std::memory_order_acquire)) return false;
        out = ring_[tail % ring_.size()];
        tail_.store(tail + 1, std::memory_order_release);
        return true;
    }
    std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

private:
    std::array<ControlEvent, 256> ring_{};
    std::atomic<std::size_t> head_{0}, tail_{0};
    std::atomic<std::uint64_t> dropped_{0};
};

class ControlGroup;

/// One agent's endpoints and state. The DDS thread owns `dds`, the controller thread owns
/// `control`; `counters` is shared under `metrics_mutex` (never held by a planner thread).
struct Member {
    AgentConfig config;
    std::unique_ptr<mw::Participant> participant;
    std::optional<mw::Reader<msg::Observation>> observations;
    std::optional<mw::Reader<msg::Instruction>> instructions;
    std::optional<mw::Writer<msg::Action>> actions;
    std::optional<mw::Writer<msg::StopEvent>> stops;
    std::optional<mw::Writer<msg::AgentStatus>> status;
    std::unique_ptr<planner::Gateway> gateway;
    LatestValueMailbox<InstructionSlot> mailbox;

    // ---- the DDS thread's ----
    struct Dds {
        msg::InstructionRef received;  // the newest instruction taken from the topic
        std::uint64_t local_ids = 0;
        std::unique_ptr<controller::LanguageEncoder> encoder;  // learned controllers only
        std::size_t embed_dim = 0;
        msg::Instruction sample;
        msg::AgentStatus heartbeat;
    } dds;

    // ---- the controller thread's ----
    struct Control {
        bool seen_any = false;
        std::uint64_t episode = 0;
        std::uint64_t step = 0;            // of the last observation handled
        bool in_force = false;             // an instruction conditions the controller
        InstructionSlot slot;              // the one in force (or the last one)
        std::uint64_t steps_in_instruction = 0;
        std::uint64_t unchanged_steps = 0;
        std::vector<float> last_features;
        bool waiting = false;              // offline: waiting for the next instruction
        std::chrono::steady_clock::time_point wait_start{};
        std::optional<std::uint64_t> stop_step;  // step of the last stop event, until the next instruction
        std::uint64_t stop_episode = 0;
        msg::Observation obs;              // reused buffers
        bool fresh = false;                // obs holds an observation not handled yet
        bool hold_counted = false;         // its blocking step (offline wait) was counted
        msg::Action action;
        msg::StopEvent stop;
        msg::AgentStatus waiting_status;
        std::unique_ptr<ScriptedController> scripted;
        std::optional<ActionGuard> guard;  // AgentConfig::guard, when enabled
        std::chrono::steady_clock::time_point first_step{}, last_step{};
    } control;

    std::atomic<bool> waiting{false};       // published by the controller thread for the heartbeat
    std::atomic<std::uint64_t> waiting_step{0};  // the step a wait holds (stored before `waiting`)
    std::atomic<std::uint64_t> last_step{0};

    ControlGroup* group = nullptr;          // wakes it when a waiting agent's instruction comes
    EventRing events;                       // controller thread -> DDS thread (which logs them)

    mutable std::mutex metrics_mutex;       // controller thread, DDS thread, metrics() callers
    AgentMetrics counters;
    StepStats staleness;

    /// "<id>: <line>" to the configured log (DDS thread only).
    void log(const std::string& line) const;
};

class Crew {
public:
    explicit Crew(std::vector<AgentConfig> configs);
    ~Crew();
    Crew(const Crew&) = delete;
    Crew& operator=(const Crew&) = delete;

    void start();
    void stop();
    std::size_t size() const noexcept { return members_.size(); }
    const Member& member(std::size_t i) const { return *members_[i]; }
    AgentMetrics metrics(std::size_t i) const;
    std::size_t groups() const noexcept { return groups_.size(); }

private:
    void dds_loop();
    void take_instruction(Member& m);
    void send_heartbeat(Member& m, msg::AgentState state);

    std::vector<std::unique_ptr<Member>> members_;
    std::vector<std::unique_ptr<ControlGroup>> groups_;
    mw::WaitSet instruction_set_;
    std::vector<std::size_t> instruction_index_;  // member -> index in instruction_set_
    std::mutex lifecycle_;
    bool started_ = false;
    std::atomic<bool> stopping_{false};
    std::thread dds_thread_;
};

}  // namespace i2a::agent
