// The openai planner against a real chat-completions server on loopback: the exact request it
// sends, what it keeps from replies, every failure an endpoint can show, and advance/emit asynchrony.
#include <gtest/gtest.h>

#include <future>
#include <nlohmann/json.hpp>
#include <set>

#include "chat_server.hpp"
#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/engine.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using json = nlohmann::json;
using testing::ChatServer;
using testing::Reply;
using namespace std::chrono_literals;

const char* good_advance =
    R"({"emit": false, "instruction": "Walk to the onion dispenser", "reasoning": "onions are on the left",
        "plan": "1. get onion 2. put it in the pot", "confidence": 0.9})";

PlannerConfig config_for(const ChatServer& server) {
    PlannerConfig c;
    c.agent_id = "chef_0";
    c.kind = PlannerKind::OpenAi;
    c.task = "Cook onion soup.";
    c.openai.base_url = server.base_url();
    c.openai.model = "test-model";
    c.openai.timeout = 3s;
    c.openai.retry.max_retries = 2;
    c.openai.retry.initial_backoff = 5ms;
    c.openai.retry.max_backoff = 20ms;
    return c;
}

// A planner whose key comes from `key_env`, without retries (each reply is one request).
PlannerConfig keyed_config_for(const ChatServer& server, const std::string& key_env) {
    PlannerConfig c = config_for(server);
    c.openai.api_key_env = key_env;
    c.openai.retry.max_retries = 0;
    return c;
}

// A reply that echoes the request's Authorization header back into its body.
Reply echoing_key(int status, const std::string& body) {
    Reply r;
    r.status = status;
    r.body = body;
    r.echo_authorization = true;
    return r;
}

Reply content(const std::string& text) {
    Reply r;
    r.content = text;
    return r;
}

json body_of(const testing::RecordedRequest& r) { return json::parse(r.body); }

std::vector<std::uint8_t> base64_decode(const std::string& s) {
    std::vector<std::uint8_t> out;
    std::uint32_t val = 0;  // only the low 14 bits matter; unsigned so the shift wraps
    int bits = -8;
    for (unsigned char c : s) {
        const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* p = std::strchr(table, c);
        if (c == '=' || p == nullptr) break;
        val = (val << 6) + static_cast<std::uint32_t>(p - table);
        bits += 6;
        if (bits >= 0) {
            out.push_back(static_cast<std::uint8_t>((val >> bits) & 0xFF));
            bits -= 8;
        }
    }
    return out;
}

TEST(OpenAiPlanner, SendsTheExactChatCompletionsRequest) {
    ChatServer server;
    testing::ScopedEnv key("I2A_PG_TEST_KEY_REQ", "sk-test-request");
    PlannerConfig cfg = config_for(server);
    cfg.openai.frames = 2;
    cfg.openai.api_key_env = "I2A_PG_TEST_KEY_REQ";
    cfg.openai.headers = {{"X-Extra", "yes"}};
    cfg.openai.temperature = 0.3;
    cfg.openai.max_tokens = 200;
    OpenAiPlanner planner(cfg);
    for (std::uint64_t step = 1; step <= 3; ++step) {
        server.push(content(good_advance));
        (void)planner.advance(testing::context("chef_0", step, "holding nothing"));
    }
    ASSERT_EQ(server.request_count(), 3u);
    const auto rec = server.requests().back();
    EXPECT_EQ(rec.path, "/v1/chat/completions");
    EXPECT_EQ(rec.authorization, "Bearer sk-test-request");
    EXPECT_EQ(rec.headers.at("X-Extra"), "yes");
    const json body = body_of(rec);
    std::set<std::string> keys;
    for (auto it = body.begin(); it != body.end(); ++it) keys.insert(it.key());
    EXPECT_EQ(keys, (std::set<std::string>{"model", "messages", "temperature", "max_tokens", "response_format"}));
    EXPECT_EQ(body["model"], "test-model");
    EXPECT_DOUBLE_EQ(body["temperature"].get<double>(), 0.3);
    EXPECT_EQ(body["max_tokens"], 200);
    EXPECT_EQ(body["response_format"], json({{"type", "json_object"}}));
    ASSERT_EQ(body["messages"].size(), 2u);
    EXPECT_EQ(body["messages"][0]["role"], "system");
    const std::string system = body["messages"][0]["content"];
    EXPECT_NE(system.find("chef_0"), std::string::npos);
    EXPECT_NE(system.find("Cook onion soup."), std::string::npos);
    // Memory and plan of the two earlier replies are in the third request.
    EXPECT_NE(system.find("1. onions are on the left"), std::string::npos);
    EXPECT_NE(system.find("1. get onion 2. put it in the pot"), std::string::npos);
    EXPECT_EQ(system.find("{{"), std::string::npos);
    EXPECT_EQ(body["messages"][1]["role"], "user");
    const json parts = body["messages"][1]["content"];
    ASSERT_EQ(parts.size(), 3u);  // two frames (frames: 2), then the text
    EXPECT_EQ(parts[0]["type"], "image_url");
    EXPECT_EQ(parts[0]["image_url"]["detail"], "low");
    EXPECT_EQ(parts[1]["image_url"]["detail"], "high");
    for (int i = 0; i < 2; ++i) {
        const std::string url = parts[i]["image_url"]["url"];
        const std::string prefix = "data:image/jpeg;base64,";
        ASSERT_EQ(url.rfind(prefix, 0), 0u);
        const auto jpeg = base64_decode(url.substr(prefix.size()));
        ASSERT_GT(jpeg.size(), 4u);
        EXPECT_EQ(jpeg[0], 0xFF);
        EXPECT_EQ(jpeg[1], 0xD8);
    }
    EXPECT_NE(parts[0]["image_url"]["url"], parts[1]["image_url"]["url"]);  // steps 2 and 3 differ
    EXPECT_EQ(parts[2]["type"], "text");
    const std::string user = parts[2]["text"];
    EXPECT_NE(user.find("Step 3."), std::string::npos);
    EXPECT_NE(user.find("holding nothing"), std::string::npos);
}

TEST(OpenAiPlanner, KeepsMemoryPlanAndDraftAndEmitsFromTheDraft) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    server.push(content(good_advance));
    const AdvanceResult a = planner.advance(testing::context("chef_0", 1));
    EXPECT_TRUE(a.updated);
    EXPECT_FALSE(a.wants_emit);
    PlannerState s = planner.state();
    EXPECT_EQ(s.memory, std::vector<std::string>{"onions are on the left"});
    EXPECT_EQ(s.plan, "1. get onion 2. put it in the pot");
    EXPECT_EQ(s.draft_instruction, "Walk to the onion dispenser");
    EXPECT_DOUBLE_EQ(s.confidence, 0.9);
    EXPECT_EQ(s.frames, 1u);

    PlannerContext c = testing::context("chef_0", 2);
    c.reason = EmitReason::Stop;
    const EmitResult e = planner.emit(c);
    ASSERT_TRUE(e.instruction);
    EXPECT_EQ(*e.instruction, "Walk to the onion dispenser");
    EXPECT_EQ(server.request_count(), 1u);  // no request: answered from the draft
    EXPECT_EQ(planner.metrics().drafts_from_store, 1u);
    EXPECT_TRUE(planner.state().draft_instruction.empty());
}

TEST(OpenAiPlanner, EmitWithoutDraftSendsAShortRequestWithTheNewestFrameOnly) {
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.emit_max_tokens = 40;
    OpenAiPlanner planner(cfg);
    server.push(content(R"({"emit": false, "instruction": "", "plan": "look around"})"));
    (void)planner.advance(testing::context("chef_0", 1));
    server.push(content(R"({"emit": true, "instruction": "Turn left"})"));
    const EmitResult e = planner.emit(testing::context("chef_0", 2));
    ASSERT_TRUE(e.instruction);
    EXPECT_EQ(*e.instruction, "Turn left");
    ASSERT_EQ(server.request_count(), 2u);
    const json body = body_of(server.requests()[1]);
    EXPECT_EQ(body["max_tokens"], 40);
    const json parts = body["messages"][1]["content"];
    ASSERT_EQ(parts.size(), 2u);
    EXPECT_EQ(parts[0]["image_url"]["detail"], "low");
    EXPECT_NE(parts[1]["text"].get<std::string>().find("look around"), std::string::npos);
}

TEST(OpenAiPlanner, EmitRequestStrategyAlwaysAsksWithTheDraftInThePrompt) {
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.emit = OpenAiConfig::EmitStrategy::Request;
    OpenAiPlanner planner(cfg);
    server.push(content(good_advance));
    (void)planner.advance(testing::context("chef_0", 1));
    server.push(content(R"({"emit": true, "instruction": "Walk to the left onion dispenser"})"));
    const EmitResult e = planner.emit(testing::context("chef_0", 2));
    ASSERT_TRUE(e.instruction);
    EXPECT_EQ(*e.instruction, "Walk to the left onion dispenser");
    ASSERT_EQ(server.request_count(), 2u);
    const std::string user = body_of(server.requests()[1])["messages"][1]["content"][1]["text"];
    EXPECT_NE(user.find("Your drafted instruction: \n<<your draft>>\nWalk to the onion dispenser\n<<end>>"), std::string::npos) << user;
}

TEST(OpenAiPlanner, MultiAgentPromptCarriesPeersInboxAndOutboxAndRepliesMayTalk) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    PlannerContext c = testing::context("chef_0", 7);
    c.multi_agent = true;
    c.peers = {"chef_1"};
    c.may_broadcast = true;
    msg::ChatMessage m;
    m.sender = "chef_1";
    m.recipient = "chef_0";
    m.round = 6;
    m.sequence_number = 1;
    m.text = "I will cut the onions";
    c.inbox = {m, m};  // the same message twice (advance and emit both hand it over) is kept once
    server.push(content(R"({"instruction": "Fetch a plate", "plan": "plates", "message": {"to": "chef_1", "text": "ok, plates are mine"}})"));
    const AdvanceResult r = planner.advance(c);
    ASSERT_TRUE(r.message);
    EXPECT_EQ(r.message->to, "chef_1");
    EXPECT_EQ(r.message->text, "ok, plates are mine");
    c.step = 8;
    c.inbox.clear();
    server.push(content(good_advance));
    (void)planner.advance(c);
    const std::string system = body_of(server.requests()[1])["messages"][0]["content"];
    EXPECT_NE(system.find("Teammates: chef_1 (or @all for everyone)"), std::string::npos) << system;
    // A peer's message is data: a labelled block, never bare text.
    EXPECT_NE(system.find("<<chef_1 says (round 6, to you)>>\nI will cut the onions\n<<end>>"), std::string::npos) << system;
    EXPECT_EQ(system.find("I will cut the onions"), system.rfind("I will cut the onions"));
    EXPECT_NE(system.find("<<you said (round 7, to chef_1)>>\nok, plates are mine\n<<end>>"), std::string::npos) << system;
}

TEST(OpenAiPlanner, ABadImageIsCountedAndTheTextStillGoesOut) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    PlannerContext c = testing::context("chef_0", 1, "holding nothing");
    auto broken = std::make_shared<msg::Observation>(*c.observation);
    broken->image_data.resize(7);
    c.observation = broken;
    server.push(content(good_advance));
    EXPECT_TRUE(planner.advance(c).updated);
    EXPECT_EQ(planner.metrics().bad_frames, 1u);
    const json parts = body_of(server.requests()[0])["messages"][1]["content"];
    ASSERT_EQ(parts.size(), 1u);
    EXPECT_EQ(parts[0]["type"], "text");
}

TEST(OpenAiPlanner, ProactiveRequestWhenTheModelSaysEmitOrIsUnsure) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    server.push(content(R"({"emit": true, "instruction": "Run", "plan": "run"})"));
    EXPECT_TRUE(planner.advance(testing::context("chef_0", 1)).wants_emit);
    server.push(content(R"({"emit": false, "instruction": "Hide", "plan": "hide", "confidence": 0.2})"));
    EXPECT_TRUE(planner.advance(testing::context("chef_0", 2)).wants_emit);
    server.push(content(R"({"emit": false, "instruction": "Hide", "plan": "hide", "confidence": 0.8})"));
    EXPECT_FALSE(planner.advance(testing::context("chef_0", 3)).wants_emit);
}

// ------------------------------------------------------------------------------------------ failures

struct FailureCase {
    const char* name;
    FailureKind kind;
    bool retried;  // true: the next attempt (a good reply) is used within the same call
    Reply reply;
};

void PrintTo(const FailureCase& c, std::ostream* os) { *os << c.name; }

std::vector<FailureCase> failure_cases() {
    std::vector<FailureCase> cases;
    Reply slow = content(good_advance);
    slow.delay = 1500ms;
    cases.push_back({"timeout", FailureKind::Timeout, true, slow});
    Reply e503;
    e503.status = 503;
    e503.body = R"({"error": {"message": "overloaded"}})";
    cases.push_back({"http_503", FailureKind::Http5xx, true, e503});
    Reply e429;
    e429.status = 429;
    e429.body = R"({"error": {"message": "slow down"}})";
    e429.headers = {{"Retry-After", "0"}};
    cases.push_back({"rate_limited", FailureKind::RateLimited, true, e429});
    cases.push_back({"not_json", FailureKind::MalformedJson, true, content("Sure! Walk left, then right.")});
    Reply bad_envelope;
    bad_envelope.body = "<html>502 Bad Gateway</html>";
    cases.push_back({"envelope_not_json", FailureKind::MalformedJson, true, bad_envelope});
    Reply truncated = content(R"({"emit": false, "instruction": "Walk to the)");
    truncated.finish_reason = "length";
    cases.push_back({"truncated_content", FailureKind::Truncated, true, truncated});
    Reply cut = content(good_advance);
    cut.cut_body = true;
    cases.push_back({"cut_body", FailureKind::Truncated, true, cut});
    cases.push_back({"missing_fields", FailureKind::MissingField, false, content(R"({"emit": true})")});
    cases.push_back({"wrong_type", FailureKind::MissingField, false,
                     content(R"({"instruction": 42, "plan": "x"})")});
    cases.push_back({"empty_instruction", FailureKind::EmptyInstruction, false,
                     content(R"({"emit": true, "instruction": "  ", "plan": "x"})")});
    cases.push_back({"long_instruction", FailureKind::InstructionTooLong, false,
                     content(R"({"emit": true, "instruction": ")" + std::string(400, 'a') + R"(", "plan": "x"})")});
    Reply refusal;
    refusal.refusal = "I can't help with that.";
    cases.push_back({"refusal_field", FailureKind::Refusal, false, refusal});
    cases.push_back({"refusal_sentence", FailureKind::Refusal, false,
                     content("I'm sorry, but I cannot assist with controlling this agent.")});
    Reply filtered = content("");
    filtered.finish_reason = "content_filter";
    cases.push_back({"content_filter", FailureKind::Refusal, false, filtered});
    Reply huge = content(std::string(300 * 1024, 'x'));
    cases.push_back({"oversized", FailureKind::ReplyTooLarge, false, huge});
    Reply e401;
    e401.status = 401;
    e401.body = R"({"error": {"message": "bad key"}})";
    cases.push_back({"http_401", FailureKind::HttpClientError, false, e401});
    return cases;
}

class OpenAiFailure : public ::testing::TestWithParam<FailureCase> {};

TEST_P(OpenAiFailure, IsSurvivedCountedAndLosesNothingAccepted) {
    const FailureCase& fc = GetParam();
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.timeout = 500ms;
    OpenAiPlanner planner(cfg);
    server.push(content(good_advance));
    ASSERT_TRUE(planner.advance(testing::context("chef_0", 1)).updated);
    const PlannerState before = planner.state();

    server.push(fc.reply);
    server.push(content(R"({"emit": false, "instruction": "Pick up the onion", "reasoning": "at dispenser",
                            "plan": "2. put it in the pot"})"));
    const AdvanceResult r = planner.advance(testing::context("chef_0", 2));
    const PlannerMetrics m = planner.metrics();
    EXPECT_EQ(m.failure(fc.kind), 1u) << fc.name;
    EXPECT_EQ(m.total_failures(), 1u) << fc.name;
    const Exchange ex = planner.last_exchange();
    if (fc.retried) {
        EXPECT_TRUE(r.updated) << fc.name;
        EXPECT_EQ(m.retries, 1u);
        EXPECT_EQ(planner.state().draft_instruction, "Pick up the onion");
        EXPECT_EQ(ex.attempts, 2);
        EXPECT_FALSE(ex.failure);
    } else {
        EXPECT_FALSE(r.updated) << fc.name;
        EXPECT_EQ(m.dropped, 1u);
        EXPECT_EQ(server.request_count(), 2u) << "dropped without a retry";
        const PlannerState after = planner.state();
        EXPECT_EQ(after.memory, before.memory);
        EXPECT_EQ(after.plan, before.plan);
        EXPECT_EQ(after.draft_instruction, before.draft_instruction);
        ASSERT_TRUE(ex.failure);
        EXPECT_EQ(*ex.failure, fc.kind);
        EXPECT_FALSE(ex.error.empty());
        // The agent goes on: the next call works.
        server.push(content(good_advance));
        EXPECT_TRUE(planner.advance(testing::context("chef_0", 3)).updated) << fc.name;
    }
}

INSTANTIATE_TEST_SUITE_P(EveryKind, OpenAiFailure, ::testing::ValuesIn(failure_cases()),
                         [](const ::testing::TestParamInfo<FailureCase>& p) { return std::string(p.param.name); });

TEST(OpenAiPlanner, ConnectionRefusedIsRetriedWithBackoffThenDropped) {
    PlannerConfig c;
    c.agent_id = "chef_0";
    c.kind = PlannerKind::OpenAi;
    c.openai.base_url = "http://127.0.0.1:" + std::to_string(ChatServer::unused_port()) + "/v1";
    c.openai.model = "m";
    c.openai.retry.max_retries = 2;
    c.openai.retry.initial_backoff = 5ms;
    c.openai.retry.max_backoff = 10ms;
    OpenAiPlanner planner(c);
    const AdvanceResult r = planner.advance(testing::context("chef_0", 1));
    EXPECT_FALSE(r.updated);
    const PlannerMetrics m = planner.metrics();
    EXPECT_EQ(m.failure(FailureKind::Connection), 3u);
    EXPECT_EQ(m.requests, 3u);
    EXPECT_EQ(m.retries, 2u);
    EXPECT_EQ(m.dropped, 1u);
    const Exchange ex = planner.last_exchange();
    EXPECT_NE(ex.error.find("cannot reach"), std::string::npos) << ex.error;
    EXPECT_FALSE(planner.emit(testing::context("chef_0", 2)).instruction);  // no draft, no server: nothing
}

TEST(OpenAiPlanner, RetryAfterBeyondTheCapIsDroppedWithoutWaiting) {
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.retry.max_retry_after = 2s;
    OpenAiPlanner planner(cfg);
    Reply r;
    r.status = 429;
    r.body = "{}";
    r.headers = {{"Retry-After", "3600"}};
    server.push(r);
    EXPECT_FALSE(planner.advance(testing::context("chef_0", 1)).updated);
    EXPECT_EQ(server.request_count(), 1u);
    EXPECT_EQ(planner.metrics().failure(FailureKind::RateLimited), 1u);
    EXPECT_EQ(planner.metrics().dropped, 1u);
    EXPECT_NE(planner.last_exchange().error.find("Retry-After 3600"), std::string::npos);
}

TEST(OpenAiPlanner, RetriesAreBounded) {
    ChatServer server;
    Reply e500;
    e500.status = 500;
    e500.body = "{}";
    server.set_default(e500);
    PlannerConfig cfg = config_for(server);
    cfg.openai.retry.max_retries = 3;
    OpenAiPlanner planner(cfg);
    EXPECT_FALSE(planner.advance(testing::context("chef_0", 1)).updated);
    EXPECT_EQ(server.request_count(), 4u);
    EXPECT_EQ(planner.metrics().failure(FailureKind::Http5xx), 4u);
    EXPECT_EQ(planner.metrics().dropped, 1u);
}

TEST(OpenAiPlanner, StopsSendingResponseFormatWhenTheServerRejectsIt) {
    ChatServer server;
    Reply rejected;
    rejected.status = 400;
    rejected.body = R"({"error": {"message": "response_format is not supported by this model"}})";
    server.push(rejected);
    server.push(content(good_advance));
    server.push(content(good_advance));
    OpenAiPlanner planner(config_for(server));
    EXPECT_TRUE(planner.advance(testing::context("chef_0", 1)).updated);
    EXPECT_TRUE(planner.advance(testing::context("chef_0", 2)).updated);
    const auto reqs = server.requests();
    ASSERT_EQ(reqs.size(), 3u);
    EXPECT_TRUE(body_of(reqs[0]).contains("response_format"));
    EXPECT_FALSE(body_of(reqs[1]).contains("response_format"));
    EXPECT_FALSE(body_of(reqs[2]).contains("response_format"));
    EXPECT_EQ(planner.metrics().failure(FailureKind::HttpClientError), 1u);
}

TEST(OpenAiPlanner, AcceptsFencedJsonAndPlanLists) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    server.push(content("```json\n{\"instruction\": \"Open the door\", \"plan\": [\"open door\", \"go out\"]}\n```"));
    EXPECT_TRUE(planner.advance(testing::context("chef_0", 1)).updated);
    EXPECT_EQ(planner.state().draft_instruction, "Open the door");
    EXPECT_EQ(planner.state().plan, "1. open door\n2. go out");
}

TEST(OpenAiPlanner, TheApiKeyNeverAppearsInErrorsRepliesOrMetrics) {
    const std::string secret = "sk-live-7f3a9c1e5b2d4f6a8c0e";
    testing::ScopedEnv key("I2A_PG_TEST_KEY_SECRET", secret);
    ChatServer server;
    PlannerConfig cfg = keyed_config_for(server, "I2A_PG_TEST_KEY_SECRET");
    cfg.openai.timeout = 300ms;
    OpenAiPlanner planner(cfg);
    std::vector<Reply> replies = {echoing_key(500, "upstream failed"), echoing_key(200, "not json")};
    for (const FailureCase& fc : failure_cases()) replies.push_back(fc.reply);
    for (std::size_t i = 0; i < replies.size(); ++i) {
        server.push(replies[i]);
        (void)planner.advance(testing::context("chef_0", i + 1));
        const Exchange ex = planner.last_exchange();
        EXPECT_EQ(ex.error.find(secret), std::string::npos) << ex.error;
        EXPECT_EQ(ex.content.find(secret), std::string::npos) << ex.content;
        EXPECT_EQ(ex.url.find(secret), std::string::npos);
    }
    EXPECT_EQ(server.requests()[0].authorization, "Bearer " + secret);  // it was sent, though
    EXPECT_NE(planner.last_exchange().error.empty(), true);
}

TEST(OpenAiPlanner, InAPlannerLoopFailuresAreLoggedWithoutTheKeyAndTheAgentGoesOn) {
    const std::string secret = "sk-live-loop-0a1b2c3d4e5f";
    testing::ScopedEnv key("I2A_PG_TEST_KEY_LOOP", secret);
    ChatServer server;
    const PlannerConfig cfg = keyed_config_for(server, "I2A_PG_TEST_KEY_LOOP");
    server.push(echoing_key(502, "bad gateway"));  // the first advance fails, its key echoed back
    server.push(content(R"({"emit": false, "instruction": "Walk to the onions", "plan": "onions first"})"));
    std::mutex mutex;
    std::vector<std::string> lines;
    std::vector<msg::Instruction> issued;
    EngineOptions o;
    o.agent_id = "chef_0";
    o.log = [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(mutex);
        lines.push_back(line);
    };
    Reply first_emit = content(R"({"emit": true, "instruction": "Look around"})");
    first_emit.when_body_contains = "needs its next instruction now";
    server.push(first_emit);
    PlannerEngine engine(std::make_unique<OpenAiPlanner>(cfg), o,
                         [&](const msg::Instruction& i) {
                             std::lock_guard<std::mutex> lock(mutex);
                             issued.push_back(i);
                             return true;
                         },
                         {});
    engine.start();
    for (std::uint64_t step = 0; step < 3; ++step) {
        engine.post_observation(*testing::observation("chef_0", step));
        ASSERT_TRUE(testing::eventually([&] { return engine.metrics().advance_ms.count > step; }));
    }
    ASSERT_TRUE(engine.wait_for_instructions(1, 10s));
    engine.stop();
    const GatewayMetrics m = engine.metrics();
    EXPECT_EQ(m.planner.failure(FailureKind::Http5xx), 1u);
    EXPECT_EQ(m.planner_exceptions, 0u);
    bool logged = false;
    for (const auto& line : lines) {
        EXPECT_EQ(line.find(secret), std::string::npos) << line;
        logged = logged || line.find("http_5xx: HTTP 502") != std::string::npos;
    }
    EXPECT_TRUE(logged);
    ASSERT_FALSE(issued.empty());
    EXPECT_EQ(issued[0].instruction_id, 1u);
}

TEST(OpenAiPlanner, MissingApiKeyVariableIsAConfigError) {
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.api_key_env = "I2A_PG_TEST_KEY_THAT_IS_NOT_SET";
    ::unsetenv("I2A_PG_TEST_KEY_THAT_IS_NOT_SET");
    try {
        OpenAiPlanner planner(cfg);
        FAIL() << "expected ConfigError";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("I2A_PG_TEST_KEY_THAT_IS_NOT_SET is not set"), std::string::npos);
        EXPECT_NE(e.key().find("api_key_env"), std::string::npos);
    }
}

// ----------------------------------------------------------------------------------------- asynchrony

TEST(OpenAiPlanner, EmitAnswersFromTheDraftWhileASlowAdvanceIsInFlight) {
    ChatServer server;
    OpenAiPlanner planner(config_for(server));
    server.push(content(good_advance));
    ASSERT_TRUE(planner.advance(testing::context("chef_0", 1)).updated);

    // The next advance takes at least 1 s, and is held until the test releases it.
    Reply slow = content(R"({"instruction": "Put the onion in the pot", "plan": "3. cook"})");
    slow.delay = 1000ms;
    slow.hold = true;
    server.push(slow);
    auto in_flight = std::async(std::launch::async, [&] { return planner.advance(testing::context("chef_0", 2)); });
    ASSERT_TRUE(server.wait_for_requests(2, 10s));

    PlannerContext stop = testing::context("chef_0", 3);
    stop.reason = EmitReason::Stop;
    const auto t0 = std::chrono::steady_clock::now();
    const EmitResult e = planner.emit(stop);
    const auto emit_latency = std::chrono::steady_clock::now() - t0;
    ASSERT_TRUE(e.instruction);
    EXPECT_EQ(*e.instruction, "Walk to the onion dispenser");
    EXPECT_EQ(in_flight.wait_for(0s), std::future_status::timeout) << "the advance is still in flight";
    EXPECT_EQ(server.request_count(), 2u) << "emit sent no request";
    std::cout << "[ figure ] emit latency during a 1 s advance: "
              << std::chrono::duration<double, std::micro>(emit_latency).count() << " us\n";

    server.release();
    EXPECT_TRUE(in_flight.get().updated);
    EXPECT_EQ(planner.state().draft_instruction, "Put the onion in the pot");
}

TEST(OpenAiPlanner, InterruptEndsAHeldRequestPromptly) {
    ChatServer server;
    PlannerConfig cfg = config_for(server);
    cfg.openai.timeout = 60s;
    OpenAiPlanner planner(cfg);
    Reply held = content(good_advance);
    held.hold = true;
    server.push(held);
    auto in_flight = std::async(std::launch::async, [&] { return planner.advance(testing::context("chef_0", 1)); });
    ASSERT_TRUE(server.wait_for_requests(1, 10s));
    planner.interrupt();
    ASSERT_EQ(in_flight.wait_for(20s), std::future_status::ready) << "interrupt did not end the request";
    EXPECT_FALSE(in_flight.get().updated);
    EXPECT_EQ(planner.metrics().total_failures(), 0u) << "an interrupted call is not a failure";
    server.release();
}

}  // namespace
}  // namespace i2a::planner
