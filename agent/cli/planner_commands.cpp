// `i2a planner` (one gateway for one or more agents of a scenario) and `i2a doctor planner`
// (one real request to an OpenAI-compatible endpoint). Flags and printing only; the work is the
// planner gateway library's.
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "commands.hpp"
#include "environments.hpp"
#include "i2a/agent/environment_node.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/factory.hpp"
#include "i2a/planner_gateway/gateway.hpp"
#include "i2a/planner_gateway/metrics.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"

namespace i2a::cli {

namespace {

struct PlannerFlags {
    std::string scenario;
    std::vector<std::string> agents;
    std::string vendor;
    int domain = -1;
};

// Collects what one thread writes and hands it to the shared stream whole, under the log's lock,
// on each flush: the human planner and the log lines share one terminal without interleaving.
class LockedLineBuf final : public std::streambuf {
public:
    LockedLineBuf(std::ostream& target, std::mutex& mutex) : target_(target), mutex_(mutex) {}

protected:
    int_type overflow(int_type c) override {
        if (c != traits_type::eof()) pending_.push_back(static_cast<char>(c));
        return c;
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        pending_.append(s, static_cast<std::size_t>(n));
        return n;
    }
    int sync() override {
        std::lock_guard<std::mutex> lock(mutex_);
        target_ << pending_;
        target_.flush();
        pending_.clear();
        return 0;
    }

private:
    std::ostream& target_;
    std::mutex& mutex_;
    std::string pending_;
};

// The planners of the flags' agents. An `environment` planner is the environment's own, so for one
// the whole scenario is loaded (and checked) against the known environments; the other kinds need
// only the agents' planner sections.
std::vector<std::unique_ptr<planner::Planner>> make_planners(const PlannerFlags& f,
                                                             const std::vector<planner::GatewayConfig>& configs,
                                                             std::ostream& human_out) {
    std::vector<std::unique_ptr<planner::Planner>> out;
    std::optional<agent::EnvironmentRegistry> registry;
    std::optional<agent::Scenario> scenario;
    for (const planner::GatewayConfig& gc : configs) {
        if (gc.planner.kind != planner::PlannerKind::Environment) {
            out.push_back(planner::make_planner(gc.planner, human_out));
            continue;
        }
        if (!scenario) {
            registry.emplace(environments());
            scenario.emplace(agent::load_scenario(f.scenario, *registry));
        }
        out.push_back(agent::make_agent_planner(*scenario, *registry, gc.planner.agent_id));
    }
    return out;
}

// The environment node of a split run announces the end of the run with its own status
// (environment_node.hpp); a gateway serving one of that run's agents ends with it.
class EnvironmentEnd {
public:
    EnvironmentEnd(mw::Participant& participant, const mw::QosSet& qos, std::vector<std::string> agents)
        : agents_(std::move(agents)),
          reader_(participant.create_reader<msg::AgentStatus>(qos.for_topic(mw::MessageKind::Status),
                                                              mw::message_traits<msg::AgentStatus>::topic,
                                                              mw::ReaderOptions{{agent::environment_status_id}})) {}

    bool seen() {
        while (reader_.take_one(sample_)) seen_ = seen_ || agent::ends_run_of(sample_, agents_);
        return seen_;
    }

private:
    std::vector<std::string> agents_;
    mw::Reader<msg::AgentStatus> reader_;
    msg::AgentStatus sample_;
    bool seen_ = false;
};

int run_planner(const PlannerFlags& f) {
    std::mutex log_mutex;
    auto say = [&log_mutex](const std::string& line) {
        std::lock_guard<std::mutex> lock(log_mutex);
        std::cerr << "[planner] " << line << std::endl;
    };
    try {
        mw::MiddlewareConfig mc = mw::load_middleware_config(f.scenario);
        mw::override_transport(mc, f.vendor, f.domain, f.scenario);
        // A human planner shares the terminal with the log.
        LockedLineBuf human_buf(std::cerr, log_mutex);
        std::ostream human_out(&human_buf);
        std::vector<planner::GatewayConfig> configs;
        std::string names;
        for (const std::string& id : f.agents) {
            configs.push_back(planner::load_gateway_config(f.scenario, id));
            names += (names.empty() ? "" : "-") + id;
        }
        mc.transport.participant_name = "i2a-planner-" + names;
        mc.transport.security = mc.security.for_participant("gateway");
        mw::Participant participant(mc.transport);
        std::vector<std::unique_ptr<planner::Planner>> impls = make_planners(f, configs, human_out);
        std::vector<planner::GatewayAgent> agents;
        for (std::size_t i = 0; i < configs.size(); ++i) {
            planner::GatewayConfig& gc = configs[i];
            say(std::string(to_string(gc.planner.kind)) + " planner for agent '" + gc.planner.agent_id + "' on " +
                participant.vendor() + " domain " + std::to_string(participant.domain_id()) + ", instruction mode " +
                to_string(gc.planner.mode.kind) + ", chat " + to_string(gc.chat.mode));
            agents.push_back(planner::GatewayAgent{std::move(gc), std::move(impls[i]), 0});
        }
        EnvironmentEnd environment_end(participant, mc.qos, f.agents);
        planner::GatewayOptions options;
        options.log = say;
        planner::Gateway gateway(participant, mc.qos, std::move(agents), options);
        gateway.start();
        say("epoch " + std::to_string(gateway.engine().epoch()) + " (instructions of this run replace those of any "
            "earlier gateway run)");
        auto next_status = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (!stop_requested().load()) {
            if (environment_end.seen()) {
                say("the environment ended the run");
                break;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            if (std::chrono::steady_clock::now() >= next_status) {
                for (const std::string& id : gateway.agents()) say(id + ": " + planner::metrics_summary(gateway.metrics(id)));
                next_status += std::chrono::seconds(30);
            }
        }
        gateway.stop();
        for (const std::string& id : gateway.agents()) {
            const planner::GatewayMetrics m = gateway.metrics(id);
            say(id + ": stopped: " + planner::metrics_summary(m));
            say(id + ": metrics " + planner::metrics_json(m));
        }
        return 0;
    } catch (const ConfigError& e) {
        say(std::string("error: ") + e.what());
        return 2;
    } catch (const TransportError& e) {
        say(std::string("error: ") + e.what());
        return 3;
    }
}

struct DoctorFlags {
    std::string scenario;
    std::string agent;
    std::string base_url;
    std::string model;
    std::string api_key_env;
    double timeout_s = 0;
    bool json = false;
};

// The openai planner configuration the flags describe. Throws ConfigError (exit 2).
planner::PlannerConfig doctor_config(const DoctorFlags& f) {
    planner::PlannerConfig cfg;
    if (!f.scenario.empty()) {
        if (f.agent.empty()) throw ConfigError("", 0, "--agent", "required with a scenario");
        cfg = planner::load_gateway_config(f.scenario, f.agent).planner;
        if (cfg.kind != planner::PlannerKind::OpenAi) {
            throw ConfigError(f.scenario, 0, "--agent",
                              "agent '" + f.agent + "' has a '" + to_string(cfg.kind) +
                                  "' planner; the doctor checks openai endpoints");
        }
    } else if (f.base_url.empty() || f.model.empty()) {
        throw ConfigError("", 0, "--base-url", "give a scenario and --agent, or --base-url and --model");
    }
    cfg.kind = planner::PlannerKind::OpenAi;
    if (!f.agent.empty()) cfg.agent_id = f.agent;
    if (!f.base_url.empty()) cfg.openai.base_url = f.base_url;
    if (!f.model.empty()) cfg.openai.model = f.model;
    if (!f.api_key_env.empty()) cfg.openai.api_key_env = f.api_key_env;
    if (f.timeout_s > 0) cfg.openai.timeout = std::chrono::milliseconds(static_cast<long long>(f.timeout_s * 1000));
    if (f.scenario.empty() && !cfg.openai.api_key_env.empty()) {
        const char* key = std::getenv(cfg.openai.api_key_env.c_str());
        if (key == nullptr || *key == '\0') {
            throw ConfigError("", 0, "--api-key-env",
                              "environment variable " + cfg.openai.api_key_env + " is not set (it should hold the API key)");
        }
    }
    return cfg;
}

int run_doctor(const DoctorFlags& f) {
    nlohmann::json report = {{"ok", false}};
    auto finish = [&](int code, const std::string& error, const std::string& hint) {
        if (f.json) {
            report["ok"] = code == 0;
            if (!error.empty()) report["error"] = error;
            if (!hint.empty()) report["hint"] = hint;
            std::cout << report.dump(2) << '\n';
        }
        if (!error.empty()) {
            std::cerr << "error: " << error << '\n';
            if (!hint.empty()) std::cerr << "hint: " << hint << '\n';
        }
        return code;
    };
    planner::PlannerConfig cfg;
    try {
        cfg = doctor_config(f);
        if (!f.json) {
            std::cout << "endpoint:  " << cfg.openai.base_url << "/chat/completions\n"
                      << "model:     " << cfg.openai.model << '\n'
                      << "api key:   " << (cfg.openai.api_key_env.empty() ? "none" : "from $" + cfg.openai.api_key_env)
                      << '\n'
                      << "sending:   one request with a 320x240 test frame (" << planner::test_frame_description()
                      << ")\n";
        }
        const planner::EndpointCheck c = planner::check_endpoint(cfg);
        report["url"] = c.url;
        report["model"] = c.model;
        report["http_status"] = c.http_status;
        report["latency_ms"] = c.latency.count();
        report["content"] = c.content;
        if (!f.json) {
            std::cout << "status:    " << (c.http_status ? "HTTP " + std::to_string(c.http_status) : "no HTTP reply")
                      << '\n'
                      << "latency:   " << c.latency.count() << " ms\n"
                      << "reply:     " << (c.content.empty() ? "(none)" : c.content) << '\n';
        }
        if (!c.ok) {
            if (c.failure) report["failure"] = planner::to_string(*c.failure);
            return finish(1, c.error, c.hint);
        }
        report["instruction"] = c.instruction;
        report["plan"] = c.plan;
        if (!f.json) {
            std::cout << "instruction: "
                      << (c.instruction.empty() ? "(none: the model drafted no instruction)" : c.instruction) << '\n'
                      << "plan:      " << c.plan << '\n'
                      << "result:    ok, the endpoint speaks the planner's protocol\n";
        }
        return finish(0, "", "");
    } catch (const ConfigError& e) {
        return finish(2, e.what(), "");
    }
}

}  // namespace

void add_planner_commands(CLI::App& app, Action& action) {
    static PlannerFlags pf;
    CLI::App* planner_cmd = app.add_subcommand(
        "planner", "Run the planner gateway of one or more agents over DDS (its own process, possibly another machine)");
    planner_cmd->add_option("scenario", pf.scenario, "Scenario YAML")->required()->check(CLI::ExistingFile);
    planner_cmd->add_option("--agent", pf.agents, "Agent id in the scenario's agents list (repeat for several)")
        ->required();
    planner_cmd->add_option("--vendor", pf.vendor, "DDS vendor: one of the compiled-in backends (overrides the file)");
    planner_cmd->add_option("--domain", pf.domain, "DDS domain id, 0..232 (overrides the file)")
        ->check(CLI::Range(0, mw::max_domain_id));
    planner_cmd->callback([&action] { action = [] { return run_planner(pf); }; });

    CLI::App* doctor = app.add_subcommand("doctor", "Check a piece of the set-up end to end");
    doctor->require_subcommand(1);
    static DoctorFlags df;
    CLI::App* dp = doctor->add_subcommand(
        "planner", "Send one real request with a test frame to a planner endpoint and show what came back");
    dp->add_option("scenario", df.scenario, "Scenario YAML (its openai planner for --agent)")->check(CLI::ExistingFile);
    dp->add_option("--agent", df.agent, "Agent id in the scenario");
    dp->add_option("--base-url", df.base_url, "OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1");
    dp->add_option("--model", df.model, "Model name the endpoint serves");
    dp->add_option("--api-key-env", df.api_key_env, "Name of the environment variable holding the API key");
    dp->add_option("--timeout", df.timeout_s, "Seconds to wait for the reply")->check(CLI::NonNegativeNumber);
    dp->add_flag("--json", df.json, "Print one JSON object");
    dp->callback([&action] { action = [] { return run_doctor(df); }; });
}

}  // namespace i2a::cli
