// `i2a doctor planner` against the loopback fixture: a good endpoint, an unreachable one, one that
// answers with something other than JSON, and an unset API-key variable.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "chat_server.hpp"
#include "i2a/planner_gateway/commands.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using testing::ChatServer;
using testing::Reply;

struct DoctorRun {
    int code;
    std::string out;
    std::string err;
};

DoctorRun doctor(const DoctorOptions& o) {
    std::ostringstream out, err;
    const int code = run_doctor_planner(o, out, err);
    return {code, out.str(), err.str()};
}

DoctorOptions direct(const ChatServer& server) {
    DoctorOptions o;
    o.base_url = server.base_url();
    o.model = "test-vlm";
    o.timeout = std::chrono::milliseconds(5000);
    return o;
}

const char* good = R"({"emit": true, "instruction": "Walk to the red square on the left",
    "reasoning": "a red square and a blue circle", "plan": "1. go to the square", "confidence": 0.8})";

TEST(DoctorPlanner, PrintsTheReplyTheParsedInstructionAndTheLatency) {
    ChatServer server;
    Reply r;
    r.content = good;
    server.push(r);
    const DoctorRun run = doctor(direct(server));
    EXPECT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find("endpoint:  " + server.base_url() + "/chat/completions"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("status:    HTTP 200"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("latency:   "), std::string::npos);
    EXPECT_NE(run.out.find("instruction: Walk to the red square on the left"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("result:    ok"), std::string::npos);
    EXPECT_TRUE(run.err.empty()) << run.err;
    ASSERT_EQ(server.request_count(), 1u);
    const auto body = nlohmann::json::parse(server.requests()[0].body);
    EXPECT_EQ(body["model"], "test-vlm");
    const auto parts = body["messages"][1]["content"];
    ASSERT_EQ(parts.size(), 2u);  // the rendered test frame, then the text
    EXPECT_EQ(parts[0]["image_url"]["url"].get<std::string>().rfind("data:image/jpeg;base64,/9j/", 0), 0u);
    EXPECT_NE(parts[1]["text"].get<std::string>().find("red square"), std::string::npos);
}

TEST(DoctorPlanner, JsonOutput) {
    ChatServer server;
    Reply r;
    r.content = good;
    server.push(r);
    DoctorOptions o = direct(server);
    o.json = true;
    const DoctorRun run = doctor(o);
    EXPECT_EQ(run.code, 0);
    const auto j = nlohmann::json::parse(run.out);
    EXPECT_TRUE(j["ok"].get<bool>());
    EXPECT_EQ(j["instruction"], "Walk to the red square on the left");
    EXPECT_EQ(j["http_status"], 200);
    EXPECT_GE(j["latency_ms"].get<int>(), 0);
}

TEST(DoctorPlanner, UnreachableEndpointIsAClearError) {
    DoctorOptions o;
    o.base_url = "http://127.0.0.1:" + std::to_string(ChatServer::unused_port()) + "/v1";
    o.model = "m";
    const DoctorRun run = doctor(o);
    EXPECT_EQ(run.code, 1);
    EXPECT_NE(run.err.find("error: connection: cannot reach http://127.0.0.1:"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("hint: is the server running"), std::string::npos) << run.err;
    EXPECT_NE(run.out.find("status:    no HTTP reply"), std::string::npos) << run.out;
}

TEST(DoctorPlanner, NonJsonReplyIsAClearError) {
    ChatServer server;
    Reply html;
    html.body = "<html><body>Welcome to nginx!</body></html>";
    server.push(html);
    const DoctorRun run = doctor(direct(server));
    EXPECT_EQ(run.code, 1);
    EXPECT_NE(run.err.find("error: malformed_json: reply body is not JSON"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find("OpenAI-compatible"), std::string::npos) << run.err;
    EXPECT_NE(run.out.find("Welcome to nginx"), std::string::npos) << run.out;
}

TEST(DoctorPlanner, JsonWithoutThePlannerFieldsIsAClearError) {
    ChatServer server;
    Reply r;
    r.content = R"({"answer": "I see a square"})";
    server.push(r);
    const DoctorRun run = doctor(direct(server));
    EXPECT_EQ(run.code, 1);
    EXPECT_NE(run.err.find("missing_field: reply lacks the field 'instruction'"), std::string::npos) << run.err;
}

TEST(DoctorPlanner, UnsetApiKeyVariableIsAClearError) {
    ChatServer server;
    DoctorOptions o = direct(server);
    o.api_key_env = "I2A_PG_DOCTOR_KEY_NOT_SET";
    ::unsetenv("I2A_PG_DOCTOR_KEY_NOT_SET");
    const DoctorRun run = doctor(o);
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find("error: --api-key-env: environment variable I2A_PG_DOCTOR_KEY_NOT_SET is not set"),
              std::string::npos)
        << run.err;
    EXPECT_EQ(server.request_count(), 0u);
}

TEST(DoctorPlanner, ReadsTheAgentFromAScenario) {
    ChatServer server;
    Reply r;
    r.content = good;
    server.push(r);
    testing::TempDir dir;
    testing::ScopedEnv key("I2A_PG_DOCTOR_KEY", "sk-doctor");
    const std::string path = dir.write("s.yaml", "agents:\n  - id: chef_0\n    planner:\n      kind: openai\n"
                                                 "      base_url: " + server.base_url() +
                                                     "\n      model: scenario-model\n      api_key_env: I2A_PG_DOCTOR_KEY\n"
                                                     "  - id: chef_1\n    planner: {kind: human}\n");
    DoctorOptions o;
    o.scenario_path = path;
    o.agent_id = "chef_0";
    DoctorRun run = doctor(o);
    EXPECT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find("model:     scenario-model"), std::string::npos);
    EXPECT_NE(run.out.find("api key:   from $I2A_PG_DOCTOR_KEY"), std::string::npos);
    EXPECT_EQ(run.out.find("sk-doctor"), std::string::npos);
    EXPECT_EQ(server.requests()[0].authorization, "Bearer sk-doctor");
    ::unsetenv("I2A_PG_DOCTOR_KEY_GONE");
    const std::string unset = dir.write("u.yaml", "agents:\n  - id: a\n    planner: {kind: openai, model: m, api_key_env: I2A_PG_DOCTOR_KEY_GONE}\n");
    DoctorOptions from_scenario;
    from_scenario.scenario_path = unset;
    from_scenario.agent_id = "a";
    run = doctor(from_scenario);
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find("u.yaml: 'agents.a.planner.api_key_env': environment variable I2A_PG_DOCTOR_KEY_GONE is not set"),
              std::string::npos)
        << run.err;
    o.agent_id = "chef_1";
    run = doctor(o);
    EXPECT_EQ(run.code, 2);
    EXPECT_NE(run.err.find("has a 'human' planner"), std::string::npos) << run.err;
    o.agent_id.clear();
    EXPECT_EQ(doctor(o).code, 2);
    EXPECT_EQ(doctor(DoctorOptions{}).code, 2);
}

}  // namespace
}  // namespace i2a::planner
