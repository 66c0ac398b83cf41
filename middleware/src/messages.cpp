#include "i2a/middleware/messages.hpp"

namespace i2a::mw {

namespace {

// XCDR1 sizes. Each field adds at most 7 bytes of alignment padding; the bound counts them all.
constexpr std::size_t header = 4;  // encapsulation
constexpr std::size_t pad = 7;
constexpr std::size_t fixed(std::size_t bytes) { return bytes + pad; }
std::size_t str(const std::string& s) { return 4 + s.size() + 1 + pad; }
template <class V>
std::size_t seq(const V& v) {
    return 4 + v.size() * sizeof(typename V::value_type) + pad;
}

}  // namespace

std::string_view short_name(MessageKind kind) noexcept {
    switch (kind) {
        case MessageKind::Observation: return message_traits<msg::Observation>::short_name;
        case MessageKind::Action: return message_traits<msg::Action>::short_name;
        case MessageKind::Instruction: return message_traits<msg::Instruction>::short_name;
        case MessageKind::StopEvent: return message_traits<msg::StopEvent>::short_name;
        case MessageKind::Chat: return message_traits<msg::ChatMessage>::short_name;
        case MessageKind::Status: return message_traits<msg::AgentStatus>::short_name;
    }
    return "?";
}

std::string_view type_name(MessageKind kind) noexcept {
    switch (kind) {
        case MessageKind::Observation: return message_traits<msg::Observation>::type_name;
        case MessageKind::Action: return message_traits<msg::Action>::type_name;
        case MessageKind::Instruction: return message_traits<msg::Instruction>::type_name;
        case MessageKind::StopEvent: return message_traits<msg::StopEvent>::type_name;
        case MessageKind::Chat: return message_traits<msg::ChatMessage>::type_name;
        case MessageKind::Status: return message_traits<msg::AgentStatus>::type_name;
    }
    return "?";
}

std::string_view default_topic(MessageKind kind) noexcept {
    switch (kind) {
        case MessageKind::Observation: return message_traits<msg::Observation>::topic;
        case MessageKind::Action: return message_traits<msg::Action>::topic;
        case MessageKind::Instruction: return message_traits<msg::Instruction>::topic;
        case MessageKind::StopEvent: return message_traits<msg::StopEvent>::topic;
        case MessageKind::Chat: return message_traits<msg::ChatMessage>::topic;
        case MessageKind::Status: return message_traits<msg::AgentStatus>::topic;
    }
    return "?";
}

bool is_keyed(MessageKind kind) noexcept { return kind != MessageKind::Chat; }

std::size_t serialized_size_bound(const msg::Observation& s) noexcept {
    return header + str(s.agent_id) + fixed(8) + fixed(8) + fixed(8) + seq(s.features) + fixed(4) + fixed(4) +
           fixed(4) + seq(s.image_data) + fixed(4) + fixed(1) + str(s.text_state);
}

std::size_t serialized_size_bound(const msg::Action& s) noexcept {
    return header + str(s.agent_id) + fixed(8) + fixed(8) + fixed(8) + fixed(1) + fixed(4) + seq(s.continuous) +
           fixed(8) + fixed(4);
}

std::size_t serialized_size_bound(const msg::Instruction& s) noexcept {
    return header + str(s.agent_id) + fixed(8) + fixed(8) + str(s.text) + seq(s.embedding) + fixed(8) +
           str(s.planner) + fixed(8);
}

std::size_t serialized_size_bound(const msg::StopEvent& s) noexcept {
    return header + str(s.agent_id) + fixed(8) + fixed(8) + fixed(8) + fixed(4) + fixed(4) + fixed(8);
}

std::size_t serialized_size_bound(const msg::ChatMessage& s) noexcept {
    return header + str(s.room) + str(s.sender) + str(s.recipient) + fixed(8) + fixed(8) + str(s.text) + fixed(8);
}

std::size_t serialized_size_bound(const msg::AgentStatus& s) noexcept {
    std::size_t counters = 4 + pad;
    for (const msg::Counter& c : s.counters) counters += str(c.name) + fixed(8);
    return header + str(s.agent_id) + fixed(4) + fixed(8) + fixed(8) + counters;
}

}  // namespace i2a::mw
