// A reply body with a number beyond a double (`1e999`) made nlohmann-json throw out_of_range, which
// parse_reply did not catch (it caught parse_error only): the exception left the planner's HTTP
// call. It is now a MalformedJson failure that says why. The input is in fuzz/corpus/planner_reply/.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "openai_protocol.hpp"

namespace {

using namespace i2a::planner;

TEST(FuzzRegression, ReplyBodyWithANumberBeyondADoubleIsAFailureNotAnException) {
    const std::string body =
        R"({"choices": [{"message": {"role": "assistant", "content": "{}"}, "finish_reason": "stop"}],)"
        R"( "usage": {"prompt_tokens": 1e999}})";
    std::variant<PlannerReply, ReplyFailure> result;
    ASSERT_NO_THROW(result = parse_reply(body, false, PlannerLimits{}));
    const auto* failure = std::get_if<ReplyFailure>(&result);
    ASSERT_NE(failure, nullptr);
    EXPECT_EQ(failure->kind, FailureKind::MalformedJson);
    EXPECT_NE(failure->message.find("number overflow"), std::string::npos) << failure->message;
    // The same reply with a number that fits parses, and fails on its content only.
    const std::string fits =
        R"({"choices": [{"message": {"role": "assistant", "content": "{}"}, "finish_reason": "stop"}],)"
        R"( "usage": {"prompt_tokens": 1e9}})";
    const auto ok = parse_reply(fits, false, PlannerLimits{});
    ASSERT_TRUE(std::holds_alternative<ReplyFailure>(ok));
    EXPECT_TRUE(std::get<ReplyFailure>(ok).in_content) << std::get<ReplyFailure>(ok).message;
}

}  // namespace
