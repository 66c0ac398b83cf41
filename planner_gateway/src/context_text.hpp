// Plain-text renderings of a planner context, shared by the planners that show it to a model or
// a person. Private to the planner gateway.
#pragma once

#include <cstddef>
#include <deque>
#include <string>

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

/// `s` cut to at most `n` bytes (not splitting a UTF-8 sequence).
std::string cut_utf8(const std::string& s, std::size_t n);

}  // namespace i2a::planner
