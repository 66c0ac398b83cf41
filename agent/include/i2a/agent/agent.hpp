// i2a — an instructable agent: one DDS participant pairing a controller loop with its planner
// gateway (in this process by default, or elsewhere: `i2a planner`).
//
// Threads of the agents of one process: one DDS thread takes their instructions (it applies the
// epoch/id order, embeds each new instruction once and posts a fixed-size setpoint to the agent's
// latest-value mailbox, mailbox.hpp) and publishes their status heartbeats; one controller thread
// per group of agents that share weights wakes on their observations, reads each agent's mailbox
// at the step boundary, steps them all in one batched pass, and writes actions and stop events; each
// in-process gateway has its own waiting thread and its planners' advance and emit threads. The
// controller thread never waits on a planner, never locks a mutex a planner thread holds and, with
// a learned controller, allocates nothing in i2a code after its first steps.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "i2a/agent/guard.hpp"
#include "i2a/agent/scripted_controller.hpp"
#include "i2a/controller/config.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/engine.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::agent {

using planner::PlanningMode;

/// How the environment steps (the agents must know: offline waiting differs).
enum class StepMode : std::uint8_t {
    LockStep,  ///< step t waits for every agent's action for t (or a deadline, then a no-op)
    RealTime,  ///< a fixed rate with each agent's latest action
};

/// "lockstep" or "realtime".
const char* to_string(StepMode mode) noexcept;

/// When the instruction in force ends, besides a new instruction replacing it.
struct StopGating {
    float threshold = 0.5f;         ///< p_stop at or above this ends it (cause head)
    std::uint64_t min_steps = 1;    ///< the stop head is not heeded before this many steps of the instruction
    std::uint64_t max_steps = 0;    ///< after this many steps it ends with cause timer (0 = never)
    std::uint64_t stuck_steps = 0;  ///< this many steps with unchanged features end it with cause stuck (0 = off)
    float stuck_epsilon = 1e-6f;    ///< features whose largest change is below this are "unchanged"
};

/// The controller an agent runs.
struct ControllerSpec {
    enum class Kind : std::uint8_t {
        Learned,   ///< the RSSM controller of `learned` (weights loaded once per process for equal configs)
        Scripted,  ///< an environment's hand-written controller, made by `make_scripted`
    };
    Kind kind = Kind::Learned;
    controller::ControllerConfig learned;
    std::function<std::unique_ptr<ScriptedController>()> make_scripted;
};

/// Everything one agent is made from. Plain data (the factories are called at construction).
struct AgentConfig {
    std::string id;
    mw::TransportConfig transport;
    mw::QosSet qos = mw::QosSet::defaults();
    ControllerSpec controller;
    StopGating stop;
    PlanningMode planning = PlanningMode::Online;
    StepMode step_mode = StepMode::LockStep;
    /// The control period: the environment's step period in real-time mode (and what the chat
    /// lifespan and the observation deadline derive from, unless the QoS set overrides them).
    std::chrono::nanoseconds control_period{std::chrono::milliseconds(50)};
    /// The environment's no-op (sent while an offline agent waits in real-time mode) and action sizes.
    std::int32_t noop_action = 0;
    std::uint32_t continuous_actions = 0;
    std::int32_t discrete_actions = 0;
    /// Limits checked before each action is written (guard.hpp); enabled = false: none.
    ActionGuardLimits guard;
    /// Answer the observation that ends an episode (done) too, with the no-op action. i2a's own
    /// environment node needs no answer to it; a host whose lock-step waits for an answer to every
    /// observation does (examples/existing_dds_app).
    bool answer_final_observation = false;
    /// The planner gateway of this agent in this process; absent = it runs elsewhere (`i2a planner`)
    /// and only the controller side runs here.
    std::optional<planner::GatewayConfig> gateway;
    /// Makes the planner of the in-process gateway (required with `gateway`).
    std::function<std::unique_ptr<planner::Planner>()> make_planner;
    /// How often the agent's status heartbeat goes out (the environment's liveliness check).
    std::chrono::milliseconds status_period{200};
    /// One line per notable event (instructions taken or dropped, stop events). Called from the
    /// agent's threads, never from two at once; may be empty.
    std::function<void(const std::string&)> log;
};

/// Counters of one agent (DESIGN's measures).
struct AgentMetrics {
    std::string id;
    std::uint64_t steps = 0;             ///< control steps taken (actions written)
    double steps_per_s = 0.0;            ///< (steps - 1) / (t_last - t_first)
    std::uint64_t episodes = 0;          ///< episodes seen
    std::uint64_t instructions_received = 0;  ///< instructions taken from the topic and posted to the mailbox
    std::uint64_t instructions = 0;      ///< instructions consumed at a step boundary
    std::uint64_t instructions_dropped = 0;  ///< not newer than the one in force, or unencodable
    std::uint64_t stop_events = 0;
    std::array<std::uint64_t, 3> stops_by_cause{};  ///< indexed by msg::StopCause
    planner::LatencyStats staleness;     ///< steps from a stop event to the next instruction's consumption
    std::vector<double> staleness_series;  ///< the same, per instruction (the last 1024), oldest first
    std::uint64_t blocking_steps = 0;    ///< steps spent waiting for an instruction (offline planning)
    double blocking_ms = 0.0;            ///< wall time spent waiting for an instruction
    std::uint64_t refused_steps = 0;     ///< observations the controller refused (wrong size, not finite)
    std::uint64_t refused_instructions = 0;  ///< instructions a scripted controller did not understand
    std::uint64_t write_failures = 0;    ///< action, stop event or status writes the transport refused
    bool guarded = false;                ///< the agent checks its actions (AgentConfig::guard)
    GuardCounters guard;                 ///< what its guard did
    std::string controller;              ///< "learned tiny fp32 (avx512)", "scripted", ...
    std::optional<planner::GatewayMetrics> planner;  ///< when the gateway runs in this process
};

class Crew;  // the agents of one process (agent/src)

/// One agent. Neither copyable nor movable.
class Agent {
public:
    /// Creates the participant, the endpoints, the controller and (with `config.gateway`) the
    /// planner gateway. Throws i2a::ConfigError for a bad configuration (the key names it) and
    /// i2a::TransportError when DDS refuses.
    explicit Agent(AgentConfig config);
    ~Agent();
    Agent(const Agent&) = delete;
    Agent& operator=(const Agent&) = delete;

    /// Starts the threads. Idempotent.
    void start();
    /// Stops and joins them. Idempotent and safe from several threads; also called by the destructor.
    void stop();

    const std::string& id() const noexcept;
    AgentMetrics metrics() const;

private:
    std::unique_ptr<Crew> crew_;
};

/// Several agents in one process. Agents whose learned controllers have the same configuration
/// share one packed model and step in one batched pass, each with its own recurrent state.
class AgentGroup {
public:
    /// As Agent's constructor, for each; throws i2a::ConfigError when two agents share an id.
    explicit AgentGroup(std::vector<AgentConfig> configs);
    ~AgentGroup();
    AgentGroup(const AgentGroup&) = delete;
    AgentGroup& operator=(const AgentGroup&) = delete;

    void start();
    void stop();

    std::vector<std::string> ids() const;
    std::vector<AgentMetrics> metrics() const;
    /// How many controller passes (models) the group runs: agents sharing weights share one.
    std::size_t controller_groups() const noexcept;

private:
    std::unique_ptr<Crew> crew_;
};

}  // namespace i2a::agent
