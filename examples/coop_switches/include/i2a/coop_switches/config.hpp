// i2a — coop_switches: the plain configuration structs from which the runtime makes the puzzle's
// environment, controllers and planners (see README.md for the rules).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "i2a/planner_gateway/config.hpp"

namespace i2a::coop {

/// Agents a puzzle can have.
inline constexpr std::size_t min_agents = 2;
inline constexpr std::size_t max_agents = 32;

/// The environment.
struct CoopSwitchesConfig {
    std::size_t agents = 2;     ///< 2..32; the grid, the door and the default horizon scale with it
    std::uint64_t seed = 1;     ///< layout of the first episode (reset(seed) draws a new one)
    std::uint64_t horizon = 0;  ///< steps per episode; 0 = default_horizon(agents)
    /// The names the text state gives the agents, in index order; empty = "agent_0", "agent_1", ...
    /// The runtime passes the scenario's agent ids so that planners read the names they chat with.
    /// Each is 1..64 characters of [A-Za-z0-9_.-], not ending in '.', all different.
    std::vector<std::string> agent_ids;
};

/// The horizon used when CoopSwitchesConfig::horizon is 0: 60 + 6 * agents steps.
std::uint64_t default_horizon(std::size_t agents) noexcept;

/// The names of the agents of `config` (agent_ids, or the defaults). Throws ConfigError as
/// check_config does.
std::vector<std::string> agent_names(const CoopSwitchesConfig& config);

/// Throws i2a::ConfigError naming the field (`agents`, `agent_ids[3]`, ...) when `config` is
/// out of range: agents outside 2..32, agent_ids of the wrong count, empty, too long, with a
/// character outside [A-Za-z0-9_.-], or repeated.
void check_config(const CoopSwitchesConfig& config);

/// The scripted controller (controller.hpp). Every count is in environment steps.
struct CoopControllerConfig {
    std::uint32_t wait_steps = 4;  ///< length of a plain "wait" (one without "N steps")
    /// "wait on your switch" also ends after this many steps (0 = only when the door is open).
    std::uint32_t hold_steps = 0;
    /// A move ("go to switch K", "go to the exit") gives up (reports stopped) after this many steps
    /// without getting closer to its goal (0 = never).
    std::uint32_t patience = 40;
    /// After this many steps blocked in a row the controller side-steps to a free cell, which breaks
    /// the symmetric blocks of two agents that wait for each other.
    std::uint32_t sidestep_after = 3;
};

/// Throws i2a::ConfigError naming the field when `config` is unusable (wait_steps or
/// sidestep_after of 0).
void check_config(const CoopControllerConfig& config);

/// The scripted planner (planner.hpp).
struct CoopPlannerConfig {
    std::string agent_id;             ///< this agent's id (the chat sender name)
    std::size_t agent_index = 0;      ///< its index in the environment (agents[agent_index] == agent_id)
    std::vector<std::string> agents;  ///< every agent id, in the environment's index order
    /// Decentralised: claims by message; Centralised: the hub assigns; Off: every planner computes
    /// the hub's assignment itself from the observation, without messages.
    planner::ChatConfig::Mode chat = planner::ChatConfig::Mode::Decentralised;
    std::string hub;                      ///< centralised: the hub's id; empty = agents[0]
    std::uint32_t wait_steps = 2;         ///< the "wait N steps" it issues while the switches are not settled
    std::size_t max_message_chars = 500;  ///< the hub splits its assignment into messages of at most this
};

/// Throws i2a::ConfigError naming the field (`agent_index`, `agents[2]`, `hub`, ...) when `config`
/// is inconsistent.
void check_config(const CoopPlannerConfig& config);

}  // namespace i2a::coop
