// `i2a planner` and `i2a doctor planner`: thin wrappers over the planner gateway's entry points.
#include <iostream>

#include "commands.hpp"
#include "i2a/planner_gateway/commands.hpp"

namespace i2a::cli {

namespace {


struct DoctorFlags {
    planner::DoctorOptions options;
    double timeout_s = 0;
};

}  // namespace

void add_planner_commands(CLI::App& app, Action& action) {
    static planner::PlannerCommandOptions pf;
    CLI::App* planner_cmd = app.add_subcommand(
        "planner", "Run one agent's planner gateway over DDS (its own process, possibly on another machine)");
    planner_cmd->add_option("scenario", pf.scenario_path, "Scenario YAML")->required()->check(CLI::ExistingFile);
    planner_cmd->add_option("--agent", pf.agent_id, "Agent id in the scenario's agents list")->required();
    planner_cmd->add_option("--vendor", pf.vendor, "DDS vendor: one of the compiled-in backends (overrides the file)");
    planner_cmd->add_option("--domain", pf.domain_id, "DDS domain id, 0..232 (overrides the file)")
        ->check(CLI::Range(0, mw::max_domain_id));
    planner_cmd->callback([&action] {
        action = [] { return planner::run_planner_command(pf, stop_requested(), std::cerr); };
    });

    CLI::App* doctor = app.add_subcommand("doctor", "Check a piece of the set-up end to end");
    doctor->require_subcommand(1);
    static DoctorFlags df;
    CLI::App* dp = doctor->add_subcommand(
        "planner", "Send one real request with a test frame to a planner endpoint and show what came back");
    dp->add_option("scenario", df.options.scenario_path, "Scenario YAML (its openai planner for --agent)")
        ->check(CLI::ExistingFile);
    dp->add_option("--agent", df.options.agent_id, "Agent id in the scenario");
    dp->add_option("--base-url", df.options.base_url, "OpenAI-compatible base URL, e.g. http://127.0.0.1:8000/v1");
    dp->add_option("--model", df.options.model, "Model name the endpoint serves");
    dp->add_option("--api-key-env", df.options.api_key_env, "Name of the environment variable holding the API key");
    dp->add_option("--timeout", df.timeout_s, "Seconds to wait for the reply")->check(CLI::NonNegativeNumber);
    dp->add_flag("--json", df.options.json, "Print one JSON object");
    dp->callback([&action] {
        action = [] {
            df.options.timeout = std::chrono::milliseconds(static_cast<long long>(df.timeout_s * 1000));
            return planner::run_doctor_planner(df.options, std::cout, std::cerr);
        };
    });
}

}  // namespace i2a::cli
