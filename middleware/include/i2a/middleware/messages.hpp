// i2a — what the middleware knows about each neutral message struct (i2a/msg/messages.hpp): its
// kind, DDS type name, default topic and serialised size bound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/msg/messages.hpp"

namespace i2a::mw {

/// The six wire types. Backends switch on this to pick their generated type.
enum class MessageKind : std::uint8_t { Observation, Action, Instruction, StopEvent, Chat, Status };

inline constexpr std::size_t message_kind_count = 6;

/// Compile-time facts about each neutral struct: its kind, DDS type name, default topic name, and
/// whether it is keyed (on agent_id, its first field).
template <class T>
struct message_traits;  // only the six specialisations below exist

template <>
struct message_traits<msg::Observation> {
    static constexpr MessageKind kind = MessageKind::Observation;
    static constexpr std::string_view type_name = "i2a::Observation";
    static constexpr std::string_view topic = "i2a/observation";
    static constexpr std::string_view short_name = "observation";
    static constexpr bool keyed = true;
};
template <>
struct message_traits<msg::Action> {
    static constexpr MessageKind kind = MessageKind::Action;
    static constexpr std::string_view type_name = "i2a::Action";
    static constexpr std::string_view topic = "i2a/action";
    static constexpr std::string_view short_name = "action";
    static constexpr bool keyed = true;
};
template <>
struct message_traits<msg::Instruction> {
    static constexpr MessageKind kind = MessageKind::Instruction;
    static constexpr std::string_view type_name = "i2a::Instruction";
    static constexpr std::string_view topic = "i2a/instruction";
    static constexpr std::string_view short_name = "instruction";
    static constexpr bool keyed = true;
};
template <>
struct message_traits<msg::StopEvent> {
    static constexpr MessageKind kind = MessageKind::StopEvent;
    static constexpr std::string_view type_name = "i2a::StopEvent";
    static constexpr std::string_view topic = "i2a/stop_event";
    static constexpr std::string_view short_name = "stop_event";
    static constexpr bool keyed = true;
};
template <>
struct message_traits<msg::ChatMessage> {
    static constexpr MessageKind kind = MessageKind::Chat;
    static constexpr std::string_view type_name = "i2a::ChatMessage";
    static constexpr std::string_view topic = "i2a/chat";
    static constexpr std::string_view short_name = "chat";
    static constexpr bool keyed = false;
};
template <>
struct message_traits<msg::AgentStatus> {
    static constexpr MessageKind kind = MessageKind::Status;
    static constexpr std::string_view type_name = "i2a::AgentStatus";
    static constexpr std::string_view topic = "i2a/status";
    static constexpr std::string_view short_name = "status";
    static constexpr bool keyed = true;
};

/// "observation", "action", ... for a kind.
std::string_view short_name(MessageKind kind) noexcept;
/// "i2a::Observation", ... for a kind.
std::string_view type_name(MessageKind kind) noexcept;
/// "i2a/observation", ... for a kind.
std::string_view default_topic(MessageKind kind) noexcept;
/// Whether samples of a kind are keyed on agent_id (every kind but Chat).
bool is_keyed(MessageKind kind) noexcept;

/// An upper bound of the XCDR1 serialised size of a sample (header included). Used for the
/// per-topic size limit; exact to within alignment padding. Never allocates.
std::size_t serialized_size_bound(const msg::Observation& s) noexcept;
std::size_t serialized_size_bound(const msg::Action& s) noexcept;
std::size_t serialized_size_bound(const msg::Instruction& s) noexcept;
std::size_t serialized_size_bound(const msg::StopEvent& s) noexcept;
std::size_t serialized_size_bound(const msg::ChatMessage& s) noexcept;
std::size_t serialized_size_bound(const msg::AgentStatus& s) noexcept;

}  // namespace i2a::mw
