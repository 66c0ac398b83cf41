#include "i2a/planner_gateway/planner.hpp"

#include "i2a/planner_gateway/config.hpp"

namespace i2a::planner {

const char* to_string(EmitReason reason) noexcept {
    switch (reason) {
        case EmitReason::First: return "first";
        case EmitReason::Stop: return "stop";
        case EmitReason::Cadence: return "cadence";
        case EmitReason::Proactive: return "proactive";
    }
    return "unknown";
}

const char* to_string(FailureKind kind) noexcept {
    switch (kind) {
        case FailureKind::Timeout: return "timeout";
        case FailureKind::Connection: return "connection";
        case FailureKind::Http5xx: return "http_5xx";
        case FailureKind::RateLimited: return "rate_limited";
        case FailureKind::HttpClientError: return "http_client_error";
        case FailureKind::MalformedJson: return "malformed_json";
        case FailureKind::Truncated: return "truncated";
        case FailureKind::MissingField: return "missing_field";
        case FailureKind::EmptyInstruction: return "empty_instruction";
        case FailureKind::InstructionTooLong: return "instruction_too_long";
        case FailureKind::Refusal: return "refusal";
        case FailureKind::ReplyTooLarge: return "reply_too_large";
        case FailureKind::Exception: return "exception";
    }
    return "unknown";
}

std::uint64_t PlannerMetrics::total_failures() const noexcept {
    std::uint64_t sum = 0;
    for (std::uint64_t n : failures) sum += n;
    return sum;
}

const char* to_string(PlanningMode mode) noexcept {
    return mode == PlanningMode::Offline ? "offline" : "online";
}

const char* to_string(PlannerKind kind) noexcept {
    switch (kind) {
        case PlannerKind::OpenAi: return "openai";
        case PlannerKind::Scripted: return "scripted";
        case PlannerKind::Human: return "human";
        case PlannerKind::Replay: return "replay";
        case PlannerKind::Environment: return "environment";
        case PlannerKind::Fallback: return "fallback";
    }
    return "unknown";
}

const char* to_string(InstructionMode::Kind kind) noexcept {
    switch (kind) {
        case InstructionMode::Kind::OnStop: return "on_stop";
        case InstructionMode::Kind::FixedCadence: return "fixed_cadence";
        case InstructionMode::Kind::Proactive: return "proactive";
    }
    return "unknown";
}

const char* to_string(ChatConfig::Mode mode) noexcept {
    switch (mode) {
        case ChatConfig::Mode::Off: return "off";
        case ChatConfig::Mode::Decentralised: return "decentralised";
        case ChatConfig::Mode::Centralised: return "centralised";
    }
    return "unknown";
}

}  // namespace i2a::planner
