// i2a — the command line: transport tools, benchmarks, planners, environments.
#include <csignal>
#include <iostream>

#include "commands.hpp"
#include "i2a/core/error.hpp"
#include "i2a/core/version.hpp"
#include "i2a/middleware/backend_registry.hpp"

namespace i2a::cli {

std::atomic<bool>& stop_requested() {
    static std::atomic<bool> flag{false};
    return flag;
}

/// bench async, bench lockstep, bench scaling (bench_agent_commands.cpp).
void add_agent_bench_commands(CLI::App& bench, Action& action);

}  // namespace i2a::cli

namespace {

void on_signal(int) { i2a::cli::stop_requested().store(true); }

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"i2a — middleware for instructable agents: a slow planner instructs a fast controller over DDS"};
    std::string version = std::string("i2a ") + i2a::version_string + " (DDS vendors:";
    for (const std::string& v : i2a::mw::compiled_vendors()) version += " " + v;
    app.set_version_flag("--version", version + ")");
    app.require_subcommand(1);
    CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print figures next to their reference");
    bench->require_subcommand(1);

    i2a::cli::Action action;
    i2a::cli::add_transport_commands(app, *bench, action);
    i2a::cli::add_controller_commands(*bench, action);
    i2a::cli::add_agent_bench_commands(*bench, action);
    i2a::cli::add_planner_commands(app, action);
    CLI::App* env = i2a::cli::add_env_commands(app, action);
    i2a::cli::add_run_commands(app, *env, action);
    i2a::cli::add_security_commands(app, *bench, action);
    i2a::cli::add_train_commands(app, action);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 prints the message (or the help); a bad flag is a configuration error, exit code 2, as for a bad
        // file (CLI11's own codes, 105 and up, are not documented anywhere of ours).
        return app.exit(e) == 0 ? 0 : 2;
    }
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    try {
        return action ? action() : 0;
    } catch (const std::exception& e) {
        std::cerr << "i2a: error: " << e.what() << "\n";
        return 1;
    }
}
