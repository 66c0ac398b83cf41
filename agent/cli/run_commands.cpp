// `i2a run` (a whole scenario in one process), `i2a env SCENARIO` (its environment alone) and
// `i2a agent` (some of its agents alone). Flags and printing only: the work is i2a::agent's.
#include <fstream>
#include <iostream>
#include <mutex>

#include "commands.hpp"
#include "environments.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/core/error.hpp"
#include "plots.hpp"

namespace i2a::cli {

namespace {

struct RunFlags {
    std::string scenario;
    std::vector<std::string> agents;
    std::string vendor;
    int domain = -1;
    bool json = false;
    bool quiet = false;
    bool verbose = false;
    double timeout_s = 0;
    std::string plots;
    std::string record;
};

void add_common(CLI::App& cmd, RunFlags& f) {
    cmd.add_option("scenario", f.scenario, "Scenario YAML")->required()->check(CLI::ExistingFile);
    cmd.add_option("--vendor", f.vendor, "DDS vendor for every participant (overrides the file and agents' vendors)");
    cmd.add_option("--domain", f.domain, "DDS domain id, 0..232 (overrides the file)")->check(CLI::Range(0, mw::max_domain_id));
    cmd.add_flag("--json", f.json, "Print the metrics as JSON on stdout (progress stays on stderr)");
    cmd.add_flag("--quiet", f.quiet, "No progress line and no event log on stderr");
    cmd.add_flag("--verbose", f.verbose, "Also log every instruction, stop event and chat decision on stderr");
    cmd.add_option("--timeout", f.timeout_s, "End the run after this many seconds (0: no limit)")
        ->check(CLI::NonNegativeNumber);
}

std::mutex& err_mutex() {
    static std::mutex m;
    return m;
}

void say(const std::string& tag, const std::string& line) {
    std::lock_guard<std::mutex> lock(err_mutex());
    std::cerr << "[" << tag << "] " << line << std::endl;
}

agent::RunOptions options_for(const RunFlags& f, const std::string& tag) {
    agent::RunOptions o;
    o.vendor = f.vendor;
    o.domain = f.domain;
    o.stop = &stop_requested();
    o.timeout = std::chrono::nanoseconds(static_cast<long long>(f.timeout_s * 1e9));
    if (!f.quiet) {
        o.progress = [tag](const std::string& line) { say(tag, line); };
        o.log = [tag](const std::string& line) { say(tag, line); };
        if (f.verbose) o.events = o.log;
    }
    return o;
}

int finish(const RunFlags& f, const agent::RunReport& report) {
    if (f.json) {
        std::cout << agent::report_json(report) << std::endl;
    } else {
        std::cout << agent::report_table(report);
    }
    if (!report.error.empty()) return 4;
    return report.interrupted ? 130 : 0;
}

void record_after(const RunFlags& f, agent::RunOptions& o) {
    if (f.record.empty()) return;
    const std::string path = f.record;
    o.after = [path](agent::Environment& env) {
        std::string where;
        if (record_episode(env, path, where)) {
            say("run", "episode recorded: " + where);
        } else {
            say("run", "could not record the episode: " + where);
        }
    };
}

int run_whole(const RunFlags& f) {
    const agent::EnvironmentRegistry registry = environments();
    const agent::Scenario scenario = agent::load_scenario(f.scenario, registry);
    agent::RunOptions o = options_for(f, "run");
    record_after(f, o);
    if (!f.quiet) {
        say("run", scenario.file + ": " + scenario.environment_kind + " with " +
                       std::to_string(scenario.agents.size()) + " agent(s), " + to_string(scenario.run.mode) + ", " +
                       std::to_string(scenario.run.episodes) + " episode(s)");
    }
    const agent::RunReport report = agent::run_scenario(scenario, registry, o);
    if (!f.plots.empty()) {
        std::string error;
        if (!write_plots(report, f.plots, error)) say("run", "plots: " + error);
        else if (!f.quiet) say("run", "plots written to " + f.plots);
    }
    return finish(f, report);
}

int run_env(const RunFlags& f) {
    const agent::EnvironmentRegistry registry = environments();
    const agent::Scenario scenario = agent::load_scenario(f.scenario, registry);
    agent::RunOptions o = options_for(f, "env");
    record_after(f, o);
    return finish(f, agent::run_environment(scenario, registry, o));
}

int run_agent(const RunFlags& f) {
    const agent::EnvironmentRegistry registry = environments();
    const agent::Scenario scenario = agent::load_scenario(f.scenario, registry);
    for (const std::string& id : f.agents) (void)scenario.agent(id);
    return finish(f, agent::run_agents(scenario, registry, f.agents, options_for(f, "agent")));
}

}  // namespace

int guarded(const std::function<int()>& body) {
    try {
        return body();
    } catch (const ConfigError& e) {
        std::cerr << "i2a: error: " << e.what() << "\n";
        return 2;
    } catch (const TransportError& e) {
        std::cerr << "i2a: error: " << e.what() << "\n";
        return 3;
    }
}

void add_run_commands(CLI::App& app, CLI::App& env, Action& action) {
    static RunFlags run_f;
    CLI::App* run = app.add_subcommand("run", "Run a whole scenario in this process: its environment, agents and planners");
    add_common(*run, run_f);
    run->add_option("--plots", run_f.plots, "Write PNG plots (throughput, planner latency, staleness) to this folder");
    run->add_option("--record", run_f.record, "Write the last episode as a picture (environments that can) to this file");
    run->callback([&action] { action = [] { return guarded([] { return run_whole(run_f); }); }; });

    static RunFlags env_f;
    add_common(env, env_f);
    env.get_option("scenario")->required(false);
    env.add_option("--record", env_f.record, "Write the last episode as a picture (environments that can) to this file");
    env.callback([&action, &env] {
        if (env.get_subcommands().empty()) {
            if (env_f.scenario.empty()) throw CLI::RequiredError("scenario (or a subcommand: kitchen)");
            action = [] { return guarded([] { return run_env(env_f); }); };
        }
    });

    static RunFlags agent_f;
    CLI::App* agent_cmd = app.add_subcommand(
        "agent", "Run agents of a scenario (controller side and local planner gateways) until the environment ends the run");
    add_common(*agent_cmd, agent_f);
    agent_cmd->add_option("--agent", agent_f.agents, "Agent id in the scenario (repeat for several)")->required();
    agent_cmd->callback([&action] { action = [] { return guarded([] { return run_agent(agent_f); }); }; });
}

}  // namespace i2a::cli
