// i2a — the planner gateway's command-line entry points, called by the `i2a` program.
#pragma once

#include <atomic>
#include <chrono>
#include <ostream>
#include <string>

#include "i2a/planner_gateway/engine.hpp"

namespace i2a::planner {

/// What `i2a planner` runs: one agent of a scenario, optionally on another vendor or domain than
/// the scenario's (the same scenario file can then serve planners on several machines or vendors).
struct PlannerCommandOptions {
    std::string scenario_path;
    std::string agent_id;
    std::string vendor;  ///< overrides `transport.vendor` when not empty
    int domain_id = -1;  ///< overrides `transport.domain_id` when >= 0
};

/// `i2a planner <scenario.yaml> --agent ID [--vendor V] [--domain D]`: loads the scenario
/// (middleware and planner parts), creates the participant and the gateway for the agent, and runs
/// until `stop` becomes true. Progress and a final metrics summary go to `log`. Never throws.
/// Returns 0 on a clean stop, 2 for a configuration error (the message names file, line and key,
/// or the flag), 3 when DDS refused, 1 for anything else.
int run_planner_command(const PlannerCommandOptions& options, const std::atomic<bool>& stop, std::ostream& log);

/// What `i2a doctor planner` checks: a scenario agent's openai planner, or an endpoint given
/// directly. Non-empty fields override the scenario's.
struct DoctorOptions {
    std::string scenario_path;
    std::string agent_id;
    std::string base_url;
    std::string model;
    std::string api_key_env;
    std::chrono::milliseconds timeout{0};  ///< 0 = the scenario's (default 20 s)
    bool json = false;                     ///< print one JSON object instead of text
};

/// `i2a doctor planner`: sends one real request with a rendered test frame and prints what came
/// back, the parsed instruction and the latency. Never throws. Returns 0 when the endpoint gave a
/// usable reply; 1 with a clear message on `err` (and in the JSON) when it is unreachable, times
/// out, answers with an error status or with something that is not the expected JSON; 2 for a
/// configuration problem (no endpoint given, API-key variable unset, bad scenario).
int run_doctor_planner(const DoctorOptions& options, std::ostream& out, std::ostream& err);

/// The metrics of one gateway as one JSON object (the same names as the struct fields; failure
/// counters by FailureKind name).
std::string metrics_json(const GatewayMetrics& metrics);

}  // namespace i2a::planner
