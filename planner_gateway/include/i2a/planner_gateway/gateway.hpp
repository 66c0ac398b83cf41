// i2a — the planner gateway: the DDS node that runs planners for one or more agents.
//
// One participant and one waiting thread serve every agent of the gateway: it subscribes to
// i2a/observation, i2a/stop_event and optionally i2a/action (keyed on agent id; samples of agents it
// does not serve are dropped unread) and to i2a/chat on each agent's own partitions, and
// publishes i2a/instruction (transient-local per the QoS set; ids monotonic within the gateway's
// epoch) and i2a/chat. Each agent's planner runs in its own PlannerEngine (advance and emit
// threads). It can live in the agents' process or in its own (`i2a planner`), on any host.
#pragma once

#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "i2a/middleware/config.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/engine.hpp"
#include "i2a/planner_gateway/planner.hpp"

namespace i2a::planner {

/// Who one agent may hear and address in chat (planner_gateway/README.md, "Chat").
///
/// Decentralised: read `<room>/to/<self>` and `<room>/all`; write to every peer and to all.
/// Centralised: the hub reads `<room>/to/<hub>` and `<room>/all` and writes to every spoke and to
/// all; a spoke reads `<room>/to/<self>` and `<room>/all` and writes only `<room>/to/<hub>`, and
/// only when replies are enabled. Off: nothing.
struct ChatRoutes {
    bool enabled = false;
    std::vector<std::string> read_partitions;
    /// Recipient ("@all" or an agent id) -> the partition its messages are written to.
    std::map<std::string, std::string> write_partitions;
    std::vector<std::string> peers;  ///< recipients addressable by name
    bool may_broadcast = false;
};

/// The routes of `self` among `agents`. Pure; never throws.
ChatRoutes chat_routes(const ChatConfig& chat, const std::vector<std::string>& agents, const std::string& self);

/// One agent a gateway plans for.
struct GatewayAgent {
    GatewayConfig config;              ///< its planner, the scenario's chat set-up and agent list
    std::unique_ptr<Planner> planner;  ///< required (see factory.hpp for making one from the config)
    /// The engine's epoch (EngineOptions::epoch); 0 = the wall-clock time at construction.
    std::uint64_t epoch = 0;
};

struct GatewayOptions {
    /// Subscribe to i2a/action for the controller's live p_stop (otherwise it comes from stop events).
    bool watch_actions = true;
    /// Log lines from the planner loops (see EngineOptions::log); prefixed with "<agent>: " when
    /// the gateway serves more than one agent. Called from several threads, never from two at once.
    std::function<void(const std::string&)> log;
};

/// Planners for one or more agents over DDS. Neither copyable nor movable.
class Gateway {
public:
    /// One agent. Throws i2a::ConfigError or i2a::TransportError when an endpoint cannot be made,
    /// i2a::Error when `planner` is null.
    Gateway(mw::Participant& participant, const mw::QosSet& qos, const GatewayConfig& config,
            std::unique_ptr<Planner> planner, GatewayOptions options = {});
    /// Several agents on one participant, served by one waiting thread. Throws as above, and
    /// i2a::ConfigError when the list is empty or names an agent twice.
    Gateway(mw::Participant& participant, const mw::QosSet& qos, std::vector<GatewayAgent> agents,
            GatewayOptions options = {});
    ~Gateway();
    Gateway(const Gateway&) = delete;
    Gateway& operator=(const Gateway&) = delete;
    Gateway(Gateway&&) = delete;
    Gateway& operator=(Gateway&&) = delete;

    /// Starts the waiting thread and the planner loops. Idempotent.
    void start();
    /// Stops and joins everything. Idempotent and safe from several threads; also called by the destructor.
    void stop();

    /// The agents served, in construction order.
    std::vector<std::string> agents() const;
    /// The metrics of `agent` (the first agent when empty). Throws i2a::Error for an agent not served.
    GatewayMetrics metrics(const std::string& agent = {}) const;
    const PlannerEngine& engine(const std::string& agent = {}) const;
    const ChatRoutes& routes(const std::string& agent = {}) const;
    /// Samples that belong to no served agent: dropped by the readers' key filter before decoding,
    /// or (none expected) taken and then dropped by the waiting thread.
    std::uint64_t foreign_samples() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::planner
