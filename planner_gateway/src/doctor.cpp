// `i2a doctor planner`: one real request to an OpenAI-compatible endpoint, with a test frame.
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/commands.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"
#include "image_encoding.hpp"

namespace i2a::planner {

namespace {

const char* hint(FailureKind kind, int status) {
    switch (kind) {
        case FailureKind::Connection:
            return "is the server running, and does base_url name its host and port?";
        case FailureKind::Timeout:
            return "the server accepted the connection but did not answer in time: is the model still loading? "
                   "raise timeout";
        case FailureKind::HttpClientError:
            if (status == 401 || status == 403) return "the server refused the API key: check api_key_env";
            if (status == 404) return "base_url usually ends in /v1, and the model name must be one the server serves";
            return "the server refused the request (see its message above)";
        case FailureKind::Http5xx: return "the server failed internally: see its log";
        case FailureKind::RateLimited: return "the server is rate-limiting: wait, or lower the request rate";
        case FailureKind::MalformedJson:
        case FailureKind::Truncated:
            return "the endpoint did not answer with chat-completions JSON: is base_url an OpenAI-compatible API "
                   "(ending in /v1)? If the model ignores JSON mode, try a larger max_tokens or another model";
        case FailureKind::MissingField:
            return "the model answered JSON without the planner's fields: it may be too small to follow the prompt";
        case FailureKind::Refusal: return "the model refused: check the prompts";
        case FailureKind::ReplyTooLarge: return "raise limits.max_reply_bytes or lower max_tokens";
        case FailureKind::EmptyInstruction:
        case FailureKind::InstructionTooLong: return "the model does not follow the instruction format well";
        case FailureKind::Exception: return "";
    }
    return "";
}

}  // namespace

int run_doctor_planner(const DoctorOptions& o, std::ostream& out, std::ostream& err) {
    nlohmann::json report = {{"ok", false}};
    auto finish = [&](int code, const std::string& error, const std::string& advice) {
        if (o.json) {
            report["ok"] = code == 0;
            if (!error.empty()) report["error"] = error;
            if (!advice.empty()) report["hint"] = advice;
            out << report.dump(2) << '\n';
        }
        if (!error.empty()) {
            err << "error: " << error << '\n';
            if (!advice.empty()) err << "hint: " << advice << '\n';
        }
        return code;
    };
    PlannerConfig cfg;
    try {
        if (!o.scenario_path.empty()) {
            if (o.agent_id.empty()) return finish(2, "--agent is required with a scenario", "");
            cfg = load_gateway_config(o.scenario_path, o.agent_id).planner;
            if (cfg.kind != PlannerKind::OpenAi) {
                return finish(2,
                              "agent '" + o.agent_id + "' has a '" + to_string(cfg.kind) +
                                  "' planner; the doctor checks openai endpoints",
                              "");
            }
        } else {
            if (o.base_url.empty() || o.model.empty()) {
                return finish(2, "give a scenario and --agent, or --base-url and --model", "");
            }
            cfg.agent_id = o.agent_id.empty() ? "doctor" : o.agent_id;
            cfg.kind = PlannerKind::OpenAi;
        }
        if (!o.base_url.empty()) cfg.openai.base_url = o.base_url;
        if (!o.model.empty()) cfg.openai.model = o.model;
        if (!o.api_key_env.empty()) cfg.openai.api_key_env = o.api_key_env;
        if (o.timeout.count() > 0) cfg.openai.timeout = o.timeout;
        cfg.openai.retry.max_retries = 0;  // one real request: what the endpoint does, not what a retry hides
        if (cfg.task.empty()) {
            cfg.task = "This is a connection check. Look at the image and give an instruction that names the "
                       "objects you see and where they are.";
        }
    } catch (const ConfigError& e) {
        return finish(2, e.what(), "");
    }

    if (o.scenario_path.empty() && !cfg.openai.api_key_env.empty()) {
        const char* key = std::getenv(cfg.openai.api_key_env.c_str());
        if (key == nullptr || *key == '\0') {
            return finish(2, "--api-key-env: environment variable " + cfg.openai.api_key_env +
                                 " is not set (it should hold the API key)", "");
        }
    }
    std::unique_ptr<OpenAiPlanner> planner;
    try {
        planner = std::make_unique<OpenAiPlanner>(cfg);
    } catch (const ConfigError& e) {
        return finish(2, e.what(), "");
    } catch (const std::exception& e) {
        return finish(1, e.what(), "");
    }
    report["url"] = planner->url();
    report["model"] = cfg.openai.model;
    if (!o.json) {
        out << "endpoint:  " << planner->url() << '\n'
            << "model:     " << cfg.openai.model << '\n'
            << "api key:   " << (cfg.openai.api_key_env.empty() ? "none" : "from $" + cfg.openai.api_key_env) << '\n'
            << "sending:   one request with a 320x240 test frame (" << test_frame_description() << ")\n";
    }
    PlannerContext c;
    c.agent_id = cfg.agent_id;
    c.step = 1;
    c.observation = std::make_shared<const msg::Observation>(test_frame_observation(cfg.agent_id));
    AdvanceResult result;
    try {
        result = planner->advance(c);
    } catch (const std::exception& e) {
        return finish(1, e.what(), "");
    }
    const Exchange ex = planner->last_exchange();
    const PlannerState state = planner->state();
    report["http_status"] = ex.http_status;
    report["latency_ms"] = ex.latency.count();
    report["content"] = ex.content;
    if (!o.json) {
        out << "status:    " << (ex.http_status ? "HTTP " + std::to_string(ex.http_status) : "no HTTP reply") << '\n'
            << "latency:   " << ex.latency.count() << " ms\n"
            << "reply:     " << (ex.content.empty() ? "(none)" : ex.content) << '\n';
    }
    if (ex.failure || !result.updated) {
        const FailureKind kind = ex.failure.value_or(FailureKind::Exception);
        report["failure"] = to_string(kind);
        return finish(1, std::string(to_string(kind)) + ": " + ex.error, hint(kind, ex.http_status));
    }
    report["instruction"] = ex.instruction;
    report["plan"] = state.plan;
    if (!o.json) {
        out << "instruction: " << (ex.instruction.empty() ? "(none: the model drafted no instruction)" : ex.instruction)
            << '\n'
            << "plan:      " << state.plan << '\n'
            << "result:    ok, the endpoint speaks the planner's protocol\n";
    }
    return finish(0, "", "");
}

}  // namespace i2a::planner
