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

/// "step 12; reward 0.5; text: ...; features: [..]" (`max_features` values at most).
std::string text_state(const PlannerContext& context, std::size_t max_features);

/// "[round 12] chef_1 -> you: text" for a received message (`self` is the receiving agent).
std::string chat_line(const msg::ChatMessage& message, const std::string& self);

/// The lines of `messages`, or `empty` when there are none.
std::string chat_lines(const std::deque<msg::ChatMessage>& messages, const std::string& self, const char* empty);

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
