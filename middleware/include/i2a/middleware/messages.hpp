// i2a — the neutral message structs: plain C++ mirrors of idl/*.idl.
//
// These are what applications write and read. Each backend converts them to and from its own
// generated types, which never leave the backend. A conformance test round-trips every field of
// every struct through every backend, so the structs and the IDL cannot drift apart.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace i2a::msg {

enum class ImageEncoding : std::uint8_t {
    None = 0,   ///< no image in the sample
    Rgb8 = 1,   ///< raw, row-major, width * height * 3 bytes
    Gray8 = 2,  ///< raw, row-major, width * height bytes
    Jpeg = 3,   ///< a complete JPEG file
};

/// i2a::Observation — what the environment shows one agent at one step (keyed on agent_id).
struct Observation {
    std::string agent_id;
    std::uint64_t step = 0;
    std::int64_t stamp_ns = 0;
    std::vector<float> features;
    ImageEncoding image_encoding = ImageEncoding::None;
    std::uint32_t image_width = 0;
    std::uint32_t image_height = 0;
    std::vector<std::uint8_t> image_data;  ///< empty when image_encoding is None
    float reward = 0.0f;
    bool done = false;
    std::string text_state;  ///< optional textual state; empty when absent
};

/// i2a::Action — one agent's controller output for one step (keyed on agent_id).
struct Action {
    std::string agent_id;
    std::uint64_t step = 0;
    std::int64_t stamp_ns = 0;
    bool has_discrete = false;
    std::int32_t discrete = 0;
    std::vector<float> continuous;
    std::uint64_t instruction_id = 0;  ///< instruction in force; 0 = none
    float p_stop = 0.0f;
};

/// i2a::Instruction — a planner's setpoint for one agent (keyed on agent_id; transient-local).
struct Instruction {
    std::string agent_id;
    std::uint64_t instruction_id = 0;  ///< monotonic per agent, from 1
    std::string text;
    std::vector<float> embedding;  ///< optional; empty = the controller encodes `text`
    std::uint64_t issued_step = 0;
    std::string planner;
    std::int64_t stamp_ns = 0;
};

enum class StopCause : std::uint8_t {
    Head = 0,   ///< the stop head's probability crossed the threshold
    Timer = 1,  ///< the instruction ran out of its step budget
    Stuck = 2,  ///< no progress was detected
};

/// i2a::StopEvent — the controller declares its instruction done (keyed on agent_id; keep-all).
struct StopEvent {
    std::string agent_id;
    std::uint64_t instruction_id = 0;
    std::uint64_t step = 0;
    float p_stop = 0.0f;
    StopCause cause = StopCause::Head;
    std::int64_t stamp_ns = 0;
};

/// i2a::ChatMessage — one planner-to-planner message (not keyed; routed by partitions).
struct ChatMessage {
    std::string room;
    std::string sender;
    std::string recipient;  ///< an agent id, or "@all"
    std::uint64_t round = 0;  ///< the sender's step when it spoke
    std::uint64_t sequence_number = 0;
    std::string text;
    std::int64_t stamp_ns = 0;
};

enum class AgentState : std::uint8_t { Starting = 0, Running = 1, Waiting = 2, Stopped = 3, Error = 4 };

struct Counter {
    std::string name;
    std::int64_t value = 0;
};

/// i2a::AgentStatus — optional best-effort heartbeat (keyed on agent_id).
struct AgentStatus {
    std::string agent_id;
    AgentState state = AgentState::Starting;
    std::uint64_t step = 0;
    std::int64_t stamp_ns = 0;
    std::vector<Counter> counters;
};

/// Lower-case names as used in JSON and YAML: "none", "rgb8", "gray8", "jpeg"; "head", "timer",
/// "stuck"; "starting", "running", "waiting", "stopped", "error".
const char* to_string(ImageEncoding e) noexcept;
const char* to_string(StopCause c) noexcept;
const char* to_string(AgentState s) noexcept;

}  // namespace i2a::msg

namespace i2a::mw {

/// The six wire types. Backends switch on this to pick their generated type.
enum class MessageKind : std::uint8_t { Observation, Action, Instruction, StopEvent, Chat, Status };

inline constexpr std::size_t message_kind_count = 6;

/// Compile-time facts about each neutral struct: its kind, DDS type name and default topic name.
template <class T>
struct message_traits;  // only the six specialisations below exist

template <>
struct message_traits<msg::Observation> {
    static constexpr MessageKind kind = MessageKind::Observation;
    static constexpr std::string_view type_name = "i2a::Observation";
    static constexpr std::string_view topic = "i2a/observation";
    static constexpr std::string_view short_name = "observation";
};
template <>
struct message_traits<msg::Action> {
    static constexpr MessageKind kind = MessageKind::Action;
    static constexpr std::string_view type_name = "i2a::Action";
    static constexpr std::string_view topic = "i2a/action";
    static constexpr std::string_view short_name = "action";
};
template <>
struct message_traits<msg::Instruction> {
    static constexpr MessageKind kind = MessageKind::Instruction;
    static constexpr std::string_view type_name = "i2a::Instruction";
    static constexpr std::string_view topic = "i2a/instruction";
    static constexpr std::string_view short_name = "instruction";
};
template <>
struct message_traits<msg::StopEvent> {
    static constexpr MessageKind kind = MessageKind::StopEvent;
    static constexpr std::string_view type_name = "i2a::StopEvent";
    static constexpr std::string_view topic = "i2a/stop_event";
    static constexpr std::string_view short_name = "stop_event";
};
template <>
struct message_traits<msg::ChatMessage> {
    static constexpr MessageKind kind = MessageKind::Chat;
    static constexpr std::string_view type_name = "i2a::ChatMessage";
    static constexpr std::string_view topic = "i2a/chat";
    static constexpr std::string_view short_name = "chat";
};
template <>
struct message_traits<msg::AgentStatus> {
    static constexpr MessageKind kind = MessageKind::Status;
    static constexpr std::string_view type_name = "i2a::AgentStatus";
    static constexpr std::string_view topic = "i2a/status";
    static constexpr std::string_view short_name = "status";
};

/// "observation", "action", ... for a kind.
std::string_view short_name(MessageKind kind) noexcept;
/// "i2a::Observation", ... for a kind.
std::string_view type_name(MessageKind kind) noexcept;
/// "i2a/observation", ... for a kind.
std::string_view default_topic(MessageKind kind) noexcept;

/// An upper bound of the XCDR1 serialised size of a sample (header included). Used for the
/// per-topic size limit; exact to within alignment padding. Never allocates.
std::size_t serialized_size_bound(const msg::Observation& s) noexcept;
std::size_t serialized_size_bound(const msg::Action& s) noexcept;
std::size_t serialized_size_bound(const msg::Instruction& s) noexcept;
std::size_t serialized_size_bound(const msg::StopEvent& s) noexcept;
std::size_t serialized_size_bound(const msg::ChatMessage& s) noexcept;
std::size_t serialized_size_bound(const msg::AgentStatus& s) noexcept;

}  // namespace i2a::mw
