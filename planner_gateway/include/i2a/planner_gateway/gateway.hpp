// i2a — the planner gateway: the DDS node that runs one planner for one agent.
//
// It subscribes to i2a/observation (keyed on agent id; other agents' samples are ignored),
// i2a/stop_event, optionally i2a/action (the live p_stop) and i2a/chat (its own partitions), and
// publishes i2a/instruction (instruction ids monotonic per agent from 1, transient-local per the
// QoS set) and i2a/chat. It can live in the agent's process or in its own (`i2a planner`).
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

struct GatewayOptions {
    /// Subscribe to i2a/action for the controller's live p_stop (otherwise it comes from stop events).
    bool watch_actions = true;
    /// How long a reader thread waits for data before checking for stop() (bounds stop latency only).
    std::chrono::milliseconds poll{100};
    /// Log lines from the planner loop (see EngineOptions::log).
    std::function<void(const std::string&)> log;
};

/// One agent's planner over DDS. Neither copyable nor movable.
class Gateway {
public:
    /// Creates every reader and writer on `participant` with `qos.for_topic(kind)` (chat endpoints
    /// get their partitions). Throws i2a::ConfigError or i2a::TransportError when an endpoint
    /// cannot be made, i2a::Error when `planner` is null.
    Gateway(mw::Participant& participant, const mw::QosSet& qos, const GatewayConfig& config,
            std::unique_ptr<Planner> planner, GatewayOptions options = {});
    ~Gateway();
    Gateway(const Gateway&) = delete;
    Gateway& operator=(const Gateway&) = delete;
    Gateway(Gateway&&) = delete;
    Gateway& operator=(Gateway&&) = delete;

    /// Starts the reader threads and the planner loop. Idempotent.
    void start();
    /// Stops and joins everything. Idempotent; also called by the destructor.
    void stop();

    GatewayMetrics metrics() const;
    const PlannerEngine& engine() const noexcept;
    const ChatRoutes& routes() const noexcept;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace i2a::planner
