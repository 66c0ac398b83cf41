// Fuzzes the planner reply parser (planner_gateway/src/openai_protocol.cpp). The first byte picks
// the call (bit 0: emit, else advance) and whether the rest is the whole HTTP body (bit 1) or the
// model's content, put into a valid chat-completions envelope so that the fuzzer reaches the
// JSON-in-prose search at once. A reply must keep the parser's promises; a failure must say why.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <variant>

#include <nlohmann/json.hpp>

#include "openai_protocol.hpp"

namespace {

void check(bool ok) {
    if (!ok) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const bool emit_call = (data[0] & 1) != 0;
    const bool raw_body = (data[0] & 2) != 0;
    std::string rest(reinterpret_cast<const char*>(data + 1), size - 1);
    std::string body;
    if (raw_body) {
        body = std::move(rest);
    } else {
        nlohmann::json envelope = {{"choices", {{{"message", {{"role", "assistant"}}}, {"finish_reason", "stop"}}}}};
        // Invalid UTF-8 cannot go into the envelope as a string: replace it, as dump() would refuse it.
        envelope["choices"][0]["message"]["content"] = rest;
        body = envelope.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }
    const i2a::planner::PlannerLimits limits;
    const auto result = i2a::planner::parse_reply(body, emit_call, limits);
    if (const auto* reply = std::get_if<i2a::planner::PlannerReply>(&result)) {
        check(reply->instruction.size() <= limits.max_instruction_chars);
        check(!(emit_call || reply->emit) || !reply->instruction.empty());
        check(emit_call || reply->plan.has_value());
        if (reply->confidence) check(*reply->confidence >= 0.0 && *reply->confidence <= 1.0);
        if (reply->message) check(!reply->message->text.empty());
    } else {
        check(!std::get<i2a::planner::ReplyFailure>(result).message.empty());
    }
    (void)i2a::planner::reply_content(body);
    (void)i2a::planner::reply_usage(body);
    for (const std::string& o : i2a::planner::embedded_objects(body)) check(!o.empty() && o.front() == '{');
    return 0;
}
