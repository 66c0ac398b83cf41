// i2a — a scenario: one YAML file that describes a run and is shared by every process of it.
//
//   name: four switches
//   transport: {vendor: cyclonedds, domain: 7, network: {...}}   # the middleware's sections
//   qos: {...}
//   environment:
//     kind: coop_switches                # a kind the registry knows (point, coop_switches, kitchen, ...)
//     params: {size: 9}                  # the kind's own settings
//   run:
//     mode: lockstep                     # lockstep | realtime
//     control_period: 50ms               # realtime: the step period; lockstep: the shortest step (0s: none)
//     deadline: 1s                       # lockstep: wait this long for an action, then apply the no-op
//     max_hold: 60s                      # lockstep: hold a step this long at most for an agent waiting offline
//     episodes: 1
//     horizon: 0                         # steps per episode; 0 = the environment's own
//     seed: 7
//     planning: online                   # the agents' default: online | offline
//     start_timeout: 60s                 # how long the environment waits for every agent
//     observers: 0                       # readers of the observations besides the agents' (an `i2a record`
//                                        #   started first) that must match before the first step
//   controller: {preset: tiny, observation: {dim: 4}, actions: {discrete: 5}}   # learned default
//   agents:
//     - id: a0
//       vendor: fastdds                  # optional: this agent's participant on another vendor
//       controller: {kind: scripted}     # or learned (the default), with any controller keys on top
//       planner: {kind: replay, file: r.yaml}   # the planner gateway's section; kind environment = the
//                                        #   environment's own planner
//       planning: offline
//       gateway: local                   # local (in the agent's process) | remote (`i2a planner`)
//       stop: {threshold: 0.5, min_steps: 1, max_steps: 200, stuck_steps: 0}
//       guard:                           # optional actuation limits (guard.hpp), enforced by the agent
//         continuous: [-0.5, 0.5]        #   and again by the environment node: one [low, high] for
//         discrete: [0, 1, 2]            #   every dimension or a list of them; an allowlist;
//         max_change: 0.2                #   the largest change per step; actions per second;
//         max_rate: 40                   #   clamp | reject (reject: the no-op instead)
//         on_violation: clamp
//   chat: {mode: decentralised, room: switches, hub: a0}
//
// Every error names the file, the line and the key.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "i2a/agent/agent.hpp"
#include "i2a/agent/guard.hpp"
#include "i2a/agent/registry.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/planner_gateway/config.hpp"

namespace i2a::agent {

/// The `run:` section.
struct RunSettings {
    StepMode mode = StepMode::LockStep;
    std::chrono::nanoseconds control_period{0};
    std::chrono::nanoseconds deadline{std::chrono::seconds(1)};
    std::chrono::nanoseconds max_hold{std::chrono::seconds(60)};
    std::chrono::nanoseconds start_timeout{std::chrono::seconds(60)};
    std::uint32_t observers = 0;
    std::uint64_t episodes = 1;
    std::uint64_t horizon = 0;
    std::uint64_t seed = 0;
    PlanningMode planning = PlanningMode::Online;
};

/// One entry of `agents:`.
struct ScenarioAgent {
    std::string id;
    int line = 0;
    std::string vendor;  ///< empty: the scenario's transport.vendor
    ControllerSpec::Kind controller = ControllerSpec::Kind::Learned;
    controller::ControllerConfig learned;  ///< the scenario's `controller:` with this agent's keys on top
    planner::GatewayConfig gateway;        ///< its planner, the chat set-up and the agent list
    bool remote_gateway = false;           ///< its planner runs in another process (`i2a planner`)
    PlanningMode planning = PlanningMode::Online;
    StopGating stop;
    ActionGuardLimits guard;               ///< enabled = false: no `guard:` section
};

struct Scenario {
    std::string file;
    std::string name;
    mw::MiddlewareConfig middleware;
    std::string environment_kind;
    int environment_line = 0;
    EnvironmentSetup environment;  ///< agents, seed, horizon and params
    RunSettings run;
    planner::ChatConfig chat;
    std::vector<ScenarioAgent> agents;

    const ScenarioAgent& agent(const std::string& id) const;  ///< throws ConfigError naming the agents
    std::vector<std::string> agent_ids() const;
};

/// Reads and checks a scenario: every section, the environment kind against `registry` (and the
/// planner and controller kinds against what that environment provides), controller weights
/// files, replay and rules files. Throws i2a::ConfigError naming the file, the line and the key.
Scenario load_scenario(const std::string& path, const EnvironmentRegistry& registry);

/// The configuration of agent `id` of the scenario, ready for Agent / AgentGroup: its transport
/// (with its vendor override and `vendor`/`domain` overrides given here, empty / -1 = none), its
/// controller (a scripted one from the environment's kind), its planner gateway in this process
/// unless the scenario runs it remotely or `with_gateway` is false. Throws i2a::ConfigError.
AgentConfig agent_config(const Scenario& scenario, const EnvironmentRegistry& registry, const std::string& id,
                         bool with_gateway = true);

/// Makes the planner of agent `id` (any kind: the gateway's factory, or the environment's own).
std::unique_ptr<planner::Planner> make_agent_planner(const Scenario& scenario, const EnvironmentRegistry& registry,
                                                     const std::string& id);

}  // namespace i2a::agent
