// i2a — coop_switches: the whole puzzle in one process without DDS, in lock-step: the
// environment, one PlannerEngine (real advance and emit threads, one chat message per round) with
// the scripted planner per agent, and one scripted controller per agent.
//
// One step t:
//   1. the step boundary: the instructions the engines issued during step t-1 become due (one
//      issued from here on, in answer to step t, waits for step t+1);
//   2. every agent's observation of step t goes to its planner engine;
//   3. the due instructions are handed to the controllers (a refused one is reported back as a
//      stop event, cause stuck, so that the planner decides again);
//   4. every controller acts on its observation; a completed instruction becomes a stop event;
//   5. the step waits until every engine has advanced on observation t (its chat message, if
//      any, delivered) and has issued the instruction each stop event asked for;
//   6. the environment applies the joint action.
// So a run depends on nothing but its configuration: the same seed gives the same run.
// Chat goes through a ChatRouter: a message written in round t reaches the recipients' engines at
// once, and they hand it to their planners from step t+1 on (the engine's round rule).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/coop_switches/config.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/engine.hpp"

namespace i2a::coop {

/// Chat among in-process planner engines, routed the way the DDS gateway routes it: by partition.
/// An agent writes only to the partitions of its routes, and a partition reaches only the agents
/// that read it (`<room>/to/<id>`: that agent; `<room>/all`: everyone):
///   - decentralised: every agent writes `<room>/to/<peer>` for every peer and `<room>/all`;
///   - centralised: the hub writes those; a spoke writes nothing, or only `<room>/to/<hub>` when
///     replies are on: no route of a spoke leads to another spoke's partition or to `<room>/all`;
///   - off: nobody writes or reads.
/// A message to a recipient without a route, or whose sender is not the sink's agent, is refused
/// (the sink returns false, as a DDS write without a writer would fail).
class ChatRouter {
  public:
    /// Throws i2a::ConfigError for a centralised hub that is not one of `agents` (an empty hub
    /// means agents[0]).
    ChatRouter(planner::ChatConfig chat, std::vector<std::string> agents);
    ChatRouter(const ChatRouter&) = delete;
    ChatRouter& operator=(const ChatRouter&) = delete;

    /// Recipient ("@all" or an agent id) -> partition, for agent `index`.
    const std::map<std::string, std::string>& write_partitions(std::size_t index) const;
    /// The partitions agent `index` reads.
    std::vector<std::string> read_partitions(std::size_t index) const;
    /// Sets the chat fields of `options` (room, peers, may_broadcast, multi_agent) for agent `index`.
    void configure(std::size_t index, planner::EngineOptions& options) const;
    /// Makes `engine` the reader of agent `index`. Call for every agent before any engine starts.
    void attach(std::size_t index, planner::PlannerEngine& engine);
    /// The chat sink of agent `index`'s engine. Thread-safe; the router must outlive the engines.
    planner::PlannerEngine::ChatSink sink(std::size_t index);

    std::uint64_t delivered() const noexcept { return delivered_.load(); }  ///< post_chat calls made
    std::uint64_t refused() const noexcept { return refused_.load(); }      ///< messages with no route
    /// Every message accepted, in the order written.
    std::vector<msg::ChatMessage> transcript() const;

  private:
    bool route(std::size_t index, const msg::ChatMessage& m);

    planner::ChatConfig chat_;
    std::vector<std::string> agents_;
    std::vector<std::map<std::string, std::string>> writes_;
    std::map<std::string, std::vector<std::pair<std::size_t, planner::PlannerEngine*>>> readers_;
    std::atomic<std::uint64_t> delivered_{0};
    std::atomic<std::uint64_t> refused_{0};
    mutable std::mutex transcript_mutex_;
    std::vector<msg::ChatMessage> transcript_;
};

struct LockstepConfig {
    CoopSwitchesConfig environment;
    planner::ChatConfig chat{planner::ChatConfig::Mode::Decentralised, "coop", "", false};
    CoopControllerConfig controller;
    std::uint32_t planner_wait_steps = 2;  ///< CoopPlannerConfig::wait_steps
    /// How long one step may wait for a planner engine before the run fails.
    std::chrono::milliseconds step_timeout{60000};
    /// Makes each agent's planner; empty = make_coop_planner. Another planner must answer every
    /// emit with an instruction, or the step waits for one until step_timeout.
    std::function<std::unique_ptr<planner::Planner>(const CoopPlannerConfig&)> make_planner;
};

struct LockstepResult {
    std::vector<agent::Figure> summary;  ///< the environment's
    bool solved = false;
    std::int64_t steps_to_open = -1;
    std::int64_t steps_to_solve = -1;
    std::uint64_t steps = 0;
    std::uint64_t chat_sent = 0;                   ///< messages the engines sent (sum of GatewayMetrics::chat_sent)
    std::uint64_t chat_delivered = 0;              ///< deliveries to engines (a message to @all counts once per reader)
    std::uint64_t chat_refused = 0;                ///< messages the router had no route for
    std::uint64_t instructions = 0;                ///< instructions the engines issued
    std::uint64_t refusals = 0;                    ///< instructions a controller refused
    std::uint64_t stops = 0;                       ///< stop events (completions and give-ups)
    std::vector<msg::ChatMessage> chat;            ///< the router's transcript
    std::vector<planner::GatewayMetrics> engines;  ///< per agent
};

/// Runs one episode from environment.seed to its end. Throws i2a::ConfigError for a bad
/// configuration and i2a::Error when an engine does not finish a step within step_timeout.
LockstepResult run_lockstep(const LockstepConfig& config);

}  // namespace i2a::coop
