// i2a — the planner loop of one agent, independent of the transport: an `advance` thread on the
// latest observation, an `emit` thread that issues instructions per instruction mode, and
// step-aligned chat rounds. The DDS gateway (gateway.hpp) feeds it from readers and gives it
// writers; tests and in-process agents can feed it directly. No DDS: links with i2a::planner only.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "i2a/msg/messages.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

/// Wall-time or step statistics over the most recent samples (mean over all samples, p95 and max
/// over the last 1024).
struct LatencyStats {
    std::uint64_t count = 0;
    double mean = 0.0;
    double p95 = 0.0;
    double max = 0.0;
};

/// Counters of one agent's planner loop (the planner's own counters are in `planner`).
struct GatewayMetrics {
    std::uint64_t epoch = 0;                 ///< this engine's epoch (see EngineOptions::epoch)
    std::uint64_t observations = 0;          ///< observations of this agent received
    std::uint64_t observations_ignored = 0;  ///< samples for other agents
    std::uint64_t stop_events = 0;           ///< stop events of this agent
    std::uint64_t stale_stop_events = 0;     ///< stop events for an instruction not in force (older id or epoch)
    std::uint64_t instructions_issued = 0;
    std::uint64_t instructions_rejected = 0;  ///< empty or over-long instructions from the planner
    std::uint64_t publish_failures = 0;       ///< instruction writes the transport refused (each is retried)
    std::uint64_t publish_retries = 0;        ///< instruction writes that succeeded after a failure
    std::uint64_t instructions_superseded = 0;  ///< unsent instructions replaced by a newer one before a retry got through
    std::uint64_t emits_without_instruction = 0;  ///< emit calls that had nothing to issue yet
    std::uint64_t advances_postponed = 0;     ///< advances that waited for budget.min_period
    std::string budget_exhausted_by;          ///< "" while advancing; "max_requests" or "max_tokens" once spent
    std::uint64_t chat_received = 0;
    std::uint64_t chat_dropped = 0;   ///< received messages dropped: wrong room, or the backlog was full
    std::uint64_t chat_sent = 0;
    std::uint64_t chat_rejected = 0;  ///< outgoing messages refused: recipient not allowed, empty, too long, write failed
    std::uint64_t chat_deferred = 0;  ///< outgoing messages held for the next round (one message per round)
    std::uint64_t chat_replaced = 0;  ///< held messages replaced by a newer one before their round came
    std::uint64_t planner_exceptions = 0;  ///< exceptions caught around planner calls (metrics() included)
    LatencyStats call_ms;      ///< wall time of every planner call (advance and emit), milliseconds
    LatencyStats advance_ms;   ///< wall time of each advance call, milliseconds
    LatencyStats emit_ms;      ///< wall time of each emit call, milliseconds
    LatencyStats staleness_steps;  ///< steps from a stop event to the instruction issued for it
    PlannerMetrics planner;
};

/// How the loop of one agent is set up.
struct EngineOptions {
    std::string agent_id;
    std::string planner_name;  ///< written into each Instruction's `planner` field
    InstructionMode mode;
    /// Offline: no background advance; an emit that is due first runs advance on the same context
    /// (the planner's one serial step of algorithm 2).
    PlanningMode planning = PlanningMode::Online;
    PlannerLimits limits;
    AdvanceBudget budget;
    /// Written into every Instruction; 0 = the wall-clock time (ns since the Unix epoch) at
    /// construction. A controller lets an instruction of a newer epoch replace any of an older one,
    /// so a restarted gateway (whose ids start at 1 again) takes over at once.
    std::uint64_t epoch = 0;
    std::string room;                ///< chat room (messages from other rooms are dropped)
    std::vector<std::string> peers;  ///< recipients this agent may address by name
    bool may_broadcast = false;      ///< "@all" allowed
    bool multi_agent = false;        ///< chat is on for this agent
    std::size_t max_pending_chat = 256;  ///< received messages waiting for their round (oldest dropped)
    /// An emit that produced nothing is retried when the planner's draft may have changed (an
    /// advance finished, a stop event came) and at the latest after this long.
    std::chrono::milliseconds emit_retry_interval{500};
    /// After a stop event for step s, emit waits up to this long for the observation of step s
    /// (online: the view the controller stopped at; the two topics are not ordered with each
    /// other) or of step s + 1 (offline: the step the controller holds for the instruction, as in
    /// algorithm 2, where the planner's step follows the environment's). Offline with a control
    /// period longer than this, the planner starts on the observation of step s.
    std::chrono::milliseconds stop_observation_grace{200};
    /// A refused instruction write is retried after this long, doubling up to max_publish_backoff.
    std::chrono::milliseconds publish_backoff{50};
    std::chrono::milliseconds max_publish_backoff{2000};
    /// Receives one line per notable event (instructions issued, failures, dropped or stale input).
    /// Called from the worker threads, never from two at once; may be empty.
    std::function<void(const std::string&)> log;
};

/// Runs one planner for one agent.
///
/// Inputs (`post_*`) may be called from any thread; they only copy into the loop's state and wake
/// its threads. Outputs go through the two sinks, called from the worker threads: the instruction
/// sink only from the emit thread, the chat sink from either worker but never from two threads at
/// once, in sequence-number order. A sink returns false when the transport refused the sample; a
/// refused instruction is retried (with back-off) until it is written or a newer one replaces it.
/// Exceptions thrown by the planner, the sinks or the log are caught, counted and logged; they
/// never stop the loop. Neither copyable nor movable.
class PlannerEngine {
public:
    using InstructionSink = std::function<bool(const msg::Instruction&)>;
    using ChatSink = std::function<bool(const msg::ChatMessage&)>;

    /// Throws i2a::Error when `planner` is null.
    PlannerEngine(std::unique_ptr<Planner> planner, EngineOptions options, InstructionSink instructions,
                  ChatSink chat);
    ~PlannerEngine();
    PlannerEngine(const PlannerEngine&) = delete;
    PlannerEngine& operator=(const PlannerEngine&) = delete;
    PlannerEngine(PlannerEngine&&) = delete;
    PlannerEngine& operator=(PlannerEngine&&) = delete;

    /// Starts the advance and emit threads. Idempotent; a stopped engine does not start again.
    void start();
    /// Interrupts the planner, stops and joins the threads. Idempotent and safe to call from
    /// several threads at once (each returns once the threads are joined).
    void stop();

    /// An observation (samples of other agents are counted and ignored).
    void post_observation(msg::Observation observation);
    /// The same, shared (no copy of the image).
    void post_observation(std::shared_ptr<const msg::Observation> observation);
    /// A stop event of this agent: asks for an instruction (on_stop and proactive modes). A stop
    /// event of another epoch or of an instruction no longer in force is counted, logged and ignored.
    void post_stop_event(const msg::StopEvent& stop);
    /// An action of this agent: only its p_stop is kept (the live completion probability).
    void post_action(const msg::Action& action);
    /// A chat message; handed to the planner once the agent's step passes its round.
    void post_chat(msg::ChatMessage message);

    GatewayMetrics metrics() const;
    std::uint64_t epoch() const noexcept;
    /// Id of the last instruction issued in this epoch (0 = none).
    std::uint64_t last_instruction_id() const;
    /// Blocks until the instruction sink has accepted at least `count` instructions, or the timeout passes.
    bool wait_for_instructions(std::uint64_t count, std::chrono::nanoseconds timeout) const;
    const Planner& planner() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::planner
