// i2a command line — subcommand registration. Each group adds its subcommands to the app and
// returns the action to run when one of them was chosen.
#pragma once

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <string>

#include "i2a/middleware/config.hpp"

namespace i2a::cli {

/// Set by SIGINT/SIGTERM; long-running commands poll it.
std::atomic<bool>& stop_requested();

/// The flags every DDS command shares: --config (a scenario YAML: its transport and qos
/// sections), --vendor and --domain (which override the file).
struct TransportFlags {
    std::string config;
    std::string vendor;
    int domain = -1;
    std::string identity;  ///< --identity: a participant of the file's security: section

    void add_to(CLI::App& cmd);
    /// The middleware configuration the flags describe. Throws i2a::ConfigError.
    mw::MiddlewareConfig resolve() const;
};

using Action = std::function<int()>;

/// Runs `body`; a configuration error exits 2, a DDS refusal 3 (one line on stderr). Other errors reach main (1).
int guarded(const std::function<int()>& body);

/// ping, pong, echo, and bench transport / raw-pong.
void add_transport_commands(CLI::App& app, CLI::App& bench, Action& action);
/// planner, doctor planner.
void add_planner_commands(CLI::App& app, Action& action);
/// bench controller.
void add_controller_commands(CLI::App& bench, Action& action);
/// env kitchen; returns `env`, to which add_run_commands adds the scenario form.
CLI::App* add_env_commands(CLI::App& app, Action& action);
/// security init, bench security.
void add_security_commands(CLI::App& app, CLI::App& bench, Action& action);
/// run, env SCENARIO, agent.
void add_run_commands(CLI::App& app, CLI::App& env, Action& action);
/// record, replay, annotate, train, eval.
void add_train_commands(CLI::App& app, Action& action);

}  // namespace i2a::cli
