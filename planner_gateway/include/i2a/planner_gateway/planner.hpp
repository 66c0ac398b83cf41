// i2a — the planner interface: the paper's two calls, `advance` and `emit`.
//
// A planner is the slow half of an agent. `advance` is background reasoning: from the latest
// observation, the controller's last p_stop and feedback, and the chat inbox it updates the
// planner's memory bank and draft plan (and its draft of the next instruction). `emit` is the
// short call made when an instruction is due (a stop event, a cadence tick, a proactive request):
// it turns the stored draft into the next instruction, and in multi-agent mode may add one chat
// message. The two run on different threads, so `emit` answers from the draft while an `advance`
// is still in flight.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/msg/messages.hpp"

namespace i2a::planner {

/// Why an instruction is being asked for.
enum class EmitReason : std::uint8_t {
    First,      ///< the agent has no instruction yet
    Stop,       ///< the controller reported its instruction done (a stop event)
    Cadence,    ///< fixed-cadence mode: K steps passed since the last instruction
    Proactive,  ///< proactive mode: the planner asked to issue its draft
};

/// "first", "stop", "cadence" or "proactive".
const char* to_string(EmitReason reason) noexcept;

/// What a planner sees at one call. Built by the gateway; every field is a copy or a shared
/// immutable pointer, so a planner may keep what it needs beyond the call.
struct PlannerContext {
    std::string agent_id;
    /// Step of the latest observation (the current round); 0 before the first one.
    std::uint64_t step = 0;
    /// The latest observation of this agent, or null before the first one arrived.
    std::shared_ptr<const msg::Observation> observation;
    /// The controller's most recent instruction-completion probability.
    float p_stop = 0.0f;
    /// The most recent stop event for this agent, if any.
    std::optional<msg::StopEvent> last_stop;
    /// The instruction in force (id 0 and empty text = the controller runs its null instruction).
    std::uint64_t instruction_id = 0;
    std::string instruction;
    std::uint64_t instruction_step = 0;  ///< step at which it was issued
    /// Chat messages released since the previous call of the same kind (round below `step`),
    /// oldest first: advance and emit each see every message once, so a planner that keeps a
    /// history takes each message in once (by sender, sequence number and round).
    std::vector<msg::ChatMessage> inbox;
    /// Agents this one may message (empty in single-agent mode or when it may not speak).
    std::vector<std::string> peers;
    /// Whether "@all" is an allowed recipient.
    bool may_broadcast = false;
    /// Chat is on for this agent (it may receive messages even when it may not send any).
    bool multi_agent = false;
    /// Why an instruction is asked for (emit calls only).
    EmitReason reason = EmitReason::First;
};

/// One outgoing chat message: `to` is a peer's agent id or "@all".
struct ChatOut {
    std::string to;
    std::string text;
};

/// What `advance` produced.
struct AdvanceResult {
    /// The draft (memory, plan or next instruction) changed.
    bool updated = false;
    /// The planner asks for its draft to be issued now (honoured in proactive mode).
    bool wants_emit = false;
    /// At most one chat message per planner call.
    std::optional<ChatOut> message;
};

/// What `emit` produced. No instruction means "nothing to issue yet": the controller keeps its
/// current (or null) instruction and the gateway asks again later.
struct EmitResult {
    std::optional<std::string> instruction;
    std::optional<ChatOut> message;
};

/// Everything that can go wrong with one planner request. Each is counted, never thrown.
enum class FailureKind : std::uint8_t {
    Timeout,             ///< the request ran past its timeout
    Connection,          ///< connection refused, DNS failure, reset, TLS failure
    Http5xx,             ///< the server answered 500..599
    RateLimited,         ///< 429 (Retry-After honoured up to a cap)
    HttpClientError,     ///< any other non-2xx status (400, 401, 404, ...)
    MalformedJson,       ///< the reply (envelope or content) is not the JSON it should be
    Truncated,           ///< the reply was cut off (finish_reason "length", a body that stopped early)
    MissingField,        ///< the content JSON lacks a required field or has one of the wrong type
    EmptyInstruction,    ///< an instruction was due but empty
    InstructionTooLong,  ///< the instruction exceeds limits.max_instruction_chars
    Refusal,             ///< the model refused (refusal field, content_filter, or a refusal sentence)
    ReplyTooLarge,       ///< the reply body exceeds limits.max_reply_bytes (the transfer is aborted)
    Exception,           ///< anything else thrown inside a planner call
};

inline constexpr std::size_t failure_kind_count = 13;

/// "timeout", "connection", "http_5xx", ... (stable names, used in metrics JSON).
const char* to_string(FailureKind kind) noexcept;

/// Counters of a planner. Never contains the API key or any request text.
struct PlannerMetrics {
    std::uint64_t advance_calls = 0;
    std::uint64_t emit_calls = 0;
    std::uint64_t requests = 0;       ///< HTTP requests sent (retries included)
    std::uint64_t replies_ok = 0;     ///< requests whose reply was accepted
    std::uint64_t retries = 0;        ///< requests that were re-sent after a failure
    std::uint64_t dropped = 0;        ///< calls given up after failures (state left as it was)
    std::uint64_t drafts_from_store = 0;  ///< emits answered from the stored draft without a request
    std::uint64_t bad_frames = 0;     ///< observation images that could not be encoded (skipped)
    std::uint64_t prompt_tokens = 0;      ///< `usage.prompt_tokens` summed over accepted replies
    std::uint64_t completion_tokens = 0;  ///< `usage.completion_tokens` summed over accepted replies
    std::array<std::uint64_t, failure_kind_count> failures{};  ///< indexed by FailureKind
    // A `fallback` planner (the counters above are summed over its chain):
    std::uint64_t fallback_switches = 0;   ///< moves to the next planner of the chain
    std::uint64_t fallback_returns = 0;    ///< moves back to the first planner after a successful probe
    std::uint64_t fallback_probes = 0;     ///< advances sent to the first planner while another was in use
    std::uint64_t fallback_over_budget = 0;  ///< calls abandoned after the latency budget
    std::uint64_t fallback_active = 0;     ///< index in the chain of the planner in use

    std::uint64_t failure(FailureKind kind) const noexcept { return failures[static_cast<std::size_t>(kind)]; }
    std::uint64_t total_failures() const noexcept;
};

/// A snapshot of a planner's bounded state, for inspection and tests.
struct PlannerState {
    std::vector<std::string> memory;  ///< the memory bank M_r, oldest first
    std::string plan;                 ///< the draft plan P_n
    std::string draft_instruction;    ///< the next instruction, ready for emit (empty = none)
    double confidence = 1.0;          ///< the planner's confidence in its current course, 0..1
    std::size_t frames = 0;           ///< observation frames held
};

/// The planner interface.
///
/// Thread-safety: `advance` and `emit` may run at the same time on two different threads; neither
/// is called concurrently with itself. `metrics`, `state` and `interrupt` may be called from any
/// thread at any time. Implementations count their failures instead of throwing; anything that is
/// thrown anyway (by any of these calls, `metrics` included) is caught by the engine, counted in
/// `planner_exceptions`, logged, and the agent goes on.
class Planner {
public:
    virtual ~Planner() = default;
    Planner() = default;
    Planner(const Planner&) = delete;
    Planner& operator=(const Planner&) = delete;

    /// "openai", "scripted", "human", "replay" or "fallback".
    virtual std::string_view kind() const noexcept = 0;
    /// Background reasoning on the latest context: updates memory, plan and draft.
    virtual AdvanceResult advance(const PlannerContext& context) = 0;
    /// Turns the draft into the next instruction (short; answers from the draft when it can).
    virtual EmitResult emit(const PlannerContext& context) = 0;
    virtual PlannerMetrics metrics() const = 0;
    virtual PlannerState state() const = 0;
    /// Makes in-flight and future calls return promptly (used when the agent stops). Idempotent.
    virtual void interrupt() noexcept {}
    /// One line describing the most recent counted failure ("timeout: no reply from ..."), empty
    /// when there was none. Never contains the API key.
    virtual std::string last_failure() const { return {}; }
    /// Notable changes since the previous call (a fallback chain's switches), one line each, for
    /// the engine's log; called after each advance and emit. Never contains the API key.
    virtual std::vector<std::string> take_events() { return {}; }
};

}  // namespace i2a::planner
