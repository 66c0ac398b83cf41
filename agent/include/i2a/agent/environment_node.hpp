// i2a — an Environment as a DDS node: the clock of a run.
//
// At step t of episode e it publishes one i2a/observation per agent (agent id, episode, step, the
// environment's features, image, text state, reward, done), then
//  - lock-step: waits for every live agent's i2a/action for (e, t), or for the deadline, after
//    which it applies the no-op for that agent and counts a missed step. An agent whose status says
//    Waiting for step t (offline planning) holds the step, up to `max_hold`;
//  - real-time: steps at a fixed rate with each agent's latest action of the episode.
// Actions from unknown agents, for another step or another episode are counted and never applied;
// the others pass the agent's actuation guard (clamped, or replaced by the no-op, and counted).
// An agent whose heartbeats (i2a/status) stop for the status lease is lost: the others go on and
// it is not waited for until it is heard again. Episodes reset the environment and count up from
// 0; the last observation of an episode has done = true. When the run ends the node publishes its
// own status (agent id "@environment", state Stopped), which ends the agent and planner processes
// of a split run.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "i2a/agent/agent.hpp"
#include "i2a/agent/environment.hpp"
#include "i2a/agent/guard.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/msg/messages.hpp"

namespace i2a::agent {

/// The agent id of the environment node's own status. At the end of a run the node writes it with
/// state Stopped and one counter "agent:<id>" (value 1) per agent of its run.
inline constexpr const char* environment_status_id = "@environment";

/// Whether `status` is an environment's end of a run that `agents` belong to: processes of one
/// split run end with it, while another run's environment on the same domain ends none of them.
bool ends_run_of(const msg::AgentStatus& status, const std::vector<std::string>& agents);

/// The agent ids of observers' statuses start with this. An observer of a run (`i2a record`) writes, every
/// 200 ms, a status with an id of its own under this prefix, state Running, one counter "agent:<id>" (value 1)
/// per agent it records, and the writers its readers have matched, as the readers see them:
/// "observation_writers" and "action_writers". Waiting on the reader side is what makes a barrier: a writer
/// can count a reader that does not yet know it, and a volatile reader never gets what was written before.
inline constexpr const char* observer_status_prefix = "@observer:";

/// Whether `status` is an observer of a run that `agents` belong to whose readers have matched an observation
/// writer and at least `action_writers` action writers: ready to record it from its first step.
bool observes_run_of(const msg::AgentStatus& status, const std::vector<std::string>& agents,
                     std::int64_t action_writers);

struct EnvironmentNodeOptions {
    mw::TransportConfig transport;
    mw::QosSet qos = mw::QosSet::defaults();
    std::vector<std::string> agents;  ///< ids; agent i of the environment is agents[i]
    StepMode mode = StepMode::LockStep;
    /// Real-time: the step period. Lock-step: the shortest step (0 = as fast as the agents answer).
    std::chrono::nanoseconds period{0};
    std::chrono::nanoseconds deadline{std::chrono::seconds(1)};  ///< lock-step: wait for an action this long
    std::chrono::nanoseconds max_hold{std::chrono::seconds(60)};  ///< lock-step: hold a step for a waiting agent at most this long
    /// Lock-step: publish the step's observations again when an action has not come after this
    /// long (a sample lost in a discovery race costs this, not the whole deadline).
    std::chrono::nanoseconds resend{std::chrono::milliseconds(200)};
    std::chrono::nanoseconds start_timeout{std::chrono::seconds(60)};  ///< wait this long for every agent
    /// Observers (a recorder started before the run) that must have said they are ready (observes_run_of)
    /// before the first step, within start_timeout: without this, a run shorter than discovery takes place
    /// before a recorder sees it. 0: start as soon as the agents are heard.
    std::uint32_t observers = 0;
    std::uint64_t episodes = 1;
    std::uint64_t horizon = 0;  ///< steps per episode; 0 = the environment's own
    std::uint64_t seed = 0;     ///< episode e starts from seed + e
    /// Per agent (empty, or one per agent): the actuation guard this node applies to every action
    /// it takes for that agent, whoever wrote it (guard.hpp). Disabled limits check nothing.
    std::vector<ActionGuardLimits> guards;
    /// Called on the node thread after each step (keep it short).
    std::function<void(std::uint64_t episode, std::uint64_t step)> on_step;
    /// Called on the node thread at the end of each episode with its summary figures.
    std::function<void(std::uint64_t episode, const std::vector<Figure>& figures)> on_episode;
    std::function<void(const std::string&)> log;
};

/// Counters of a run (DESIGN's measures).
struct EnvironmentMetrics {
    std::string kind;
    std::uint64_t episodes = 0;  ///< finished episodes
    std::uint64_t steps = 0;     ///< environment steps in all
    double steps_per_s = 0.0;    ///< (steps - 1) / (t_last - t_first)
    std::vector<std::uint64_t> missed_steps;  ///< per agent: steps that got the no-op
    std::vector<std::uint64_t> lost;          ///< per agent: times it was declared lost
    std::uint64_t holds = 0;                  ///< steps held for a waiting agent
    double hold_ms = 0.0;
    std::uint64_t refused_unknown_agent = 0;
    std::uint64_t refused_stale_step = 0;
    std::uint64_t refused_other_episode = 0;
    std::vector<bool> guarded;                ///< per agent: this node guards its actions
    std::vector<GuardCounters> guard;         ///< per agent: what the node's guard did
    std::uint64_t resends = 0;                ///< observations published again (lock-step)
    std::uint64_t write_failures = 0;
    std::vector<Figure> last_episode;         ///< summary() of the last finished episode
    std::vector<std::vector<Figure>> episode_figures;  ///< of every finished episode
    std::vector<double> step_times_s;         ///< seconds since the first step, of every step (for plots)
    bool started = false;                     ///< every agent was heard before start_timeout
    std::string error;                        ///< why the run ended early, empty when it did not
};

/// The environment's node. Neither copyable nor movable.
class EnvironmentNode {
public:
    /// Creates the participant and the endpoints. Throws i2a::ConfigError when the agent list does
    /// not match the environment's, i2a::TransportError when DDS refuses.
    EnvironmentNode(std::unique_ptr<Environment> environment, EnvironmentNodeOptions options);
    ~EnvironmentNode();
    EnvironmentNode(const EnvironmentNode&) = delete;
    EnvironmentNode& operator=(const EnvironmentNode&) = delete;

    /// Starts the node's thread: it waits for every agent, then runs the episodes. Idempotent.
    void start();
    /// Ends the run early and joins. Idempotent; also called by the destructor.
    void stop();
    /// Blocks until the run ended (all episodes, an error, or stop()) or the timeout passes.
    bool wait(std::chrono::nanoseconds timeout) const;
    bool finished() const;

    EnvironmentMetrics metrics() const;
    /// The environment (for its own API, e.g. recording an episode); do not use it while running.
    Environment& environment() noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::agent
