// Plain-text renderings of a planner context, shared by the planners that show it to a model or
// a person. Private to the planner gateway.
#pragma once

#include <cstddef>
#include <deque>
#include <set>
#include <string>
#include <tuple>

#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

/// "instruction #3 'go left' finished at step 120 (stop head, p_stop 0.93)", or "none yet".
std::string feedback_text(const PlannerContext& context);

/// "step 12; reward 0.5; text: ...; features: [..]" (`max_features` values at most). With
/// `quote_chars` > 0 the environment's text state is a quoted block (quote_untrusted) of at most
/// that many bytes; 0 shows it as it is (for a person).
std::string text_state(const PlannerContext& context, std::size_t max_features, std::size_t quote_chars = 0);

/// "[round 12] chef_1 -> you: text" for a received message (`self` is the receiving agent).
std::string chat_line(const msg::ChatMessage& message, const std::string& self);

/// The lines of `messages`, or `empty` when there are none. With `quote_chars` > 0 each message
/// is a quoted block labelled with its sender ("<<chef_1 says (round 12, to you)>>", or "<<you
/// said ...>>" for the agent's own) of at most that many bytes.
std::string chat_lines(const std::deque<msg::ChatMessage>& messages, const std::string& self, const char* empty,
                       std::size_t quote_chars = 0);

/// Text that did not come from the scenario's author (a peer's chat, the environment's text, the
/// model's own earlier output), ready for a prompt as data:
///   <<label>>
///   text, cut to `max_bytes` (" [cut]" appended when cut)
///   <<end>>
/// Every "<<" and ">>" inside the text and the label becomes "<\<" and ">\>", so no quoted text
/// can close its block or open another; control characters other than newline and tab become
/// spaces; the label is one line of at most 80 bytes.
std::string quote_untrusted(const std::string& label, const std::string& text, std::size_t max_bytes);

/// Remembers which chat messages a planner has already taken in: advance and emit each hand it
/// every message once, so a planner that keeps history sees each message twice. Bounded.
class SeenMessages {
public:
    /// True the first time a message (sender, sequence number, round) is offered.
    bool first_time(const msg::ChatMessage& m) {
        Key key{m.sender, m.sequence_number, m.round};
        if (!seen_.insert(key).second) return false;
        order_.push_back(std::move(key));
        if (order_.size() > 1024) {
            seen_.erase(order_.front());
            order_.pop_front();
        }
        return true;
    }

private:
    using Key = std::tuple<std::string, std::uint64_t, std::uint64_t>;
    std::set<Key> seen_;
    std::deque<Key> order_;
};

/// `s` cut to at most `n` bytes (not splitting a UTF-8 sequence).
std::string cut_utf8(const std::string& s, std::size_t n);

}  // namespace i2a::planner
