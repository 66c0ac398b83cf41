// i2a — the agent-runtime benchmarks behind `i2a bench async`, `i2a bench lockstep` and
// `i2a bench scaling`: whole agents (environment node, controller, planner gateway) over real DDS,
// each figure printed next to its reference and its target. Nothing here asserts on time.
#pragma once

#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "i2a/planner_gateway/config.hpp"

namespace i2a::bench {

/// `i2a bench async`: online against offline planning against no planner at all (the paper's
/// table "async": Minecraft Diamond, 37.5 env steps/s online, 13.4 offline). One point-world agent
/// with the `tiny` learned controller (seeded random weights) runs in lock-step against a point
/// world whose own step takes `env_step` (spent after the actions are in, as algorithm 2's P.step,
/// so it never overlaps a wait of the agent's), so the environment steps at about that rate unless
/// the agent holds it; every
/// instruction ends after `steps_per_instruction` steps (the stop timer; the stop head is never
/// heeded); a replay planner stands in for the VLM with log-normal call latencies (online: advance
/// and emit; offline: the advance of its one serial step). The three runs go at the same time, each
/// on its own DDS domain, so that whatever the shared machine does hits them alike.
struct AsyncBenchOptions {
    std::string vendor;           ///< empty: the first compiled-in vendor
    std::int32_t domain_id = 93;  ///< online on this domain, offline on +1, controller-only on +2
    std::chrono::nanoseconds env_step{26'666'667};  ///< 1 / 37.5 s, the paper's online rate
    std::uint64_t steps_per_instruction = 25;
    /// Offline instructions to wait for; the online and controller-only runs take as many steps as
    /// the offline one (instructions x steps_per_instruction).
    std::uint64_t instructions = 56;
    planner::LatencyModel online_latency{std::chrono::milliseconds(1037), std::chrono::milliseconds(1701)};
    planner::LatencyModel offline_latency{std::chrono::milliseconds(1222), std::chrono::milliseconds(2036)};
    std::uint64_t latency_seed = 1;
    std::chrono::nanoseconds timeout{std::chrono::minutes(10)};  ///< per run; figures are kept when it ends one
};

/// Runs the three modes; returns online_steps_per_s, offline_steps_per_s,
/// controller_only_steps_per_s, their ratios online_over_controller_only and online_over_offline,
/// staleness_mean (online), blocking_steps_mean (offline, per instruction), planner latencies
/// measured, the targets, counts and `notes` (how each figure is computed). Throws i2a::Error when a
/// run cannot be set up or fails.
nlohmann::json run_async_bench(const AsyncBenchOptions& options, std::ostream* progress);
std::string format_async_bench(const nlohmann::json& result);

/// `i2a bench lockstep`: the highest lock-step rate of the environment and one agent (the `tiny`
/// learned controller with seeded random weights, a planner that answers at once), with both in
/// one process and in two (this process runs the environment, a child `i2a agent` the agent), per
/// vendor, next to the raw vendor ping-pong round trip measured in the same run (the bound: a
/// lock-step is one observation out and one action back).
struct LockstepBenchOptions {
    std::string self_exe;              ///< the `i2a` executable (started as `agent` and `bench raw-pong`)
    std::vector<std::string> vendors;  ///< empty: every compiled-in vendor that has a raw reference
    std::uint64_t steps = 10000;       ///< lock-steps per run
    int rounds = 3;                    ///< runs per row (fresh processes each); rows give the median
    int rtt_count = 2000;              ///< raw round trips per vendor
    std::int32_t domain_id = 96;       ///< one domain per row from here
    std::chrono::nanoseconds timeout{std::chrono::seconds(60)};  ///< per row
};

/// Returns {"rows": [{vendor, processes, steps_per_s, raw_rtt_us, raw_rtt_bound_steps_per_s,
/// fraction_of_bound, rounds_steps_per_s, ...}], "target_steps_per_s", "notes"}; figures are medians
/// over the rounds. Throws i2a::Error when a run fails.
nlohmann::json run_lockstep_bench(const LockstepBenchOptions& options, std::ostream* progress);
std::string format_lockstep_bench(const nlohmann::json& result);

/// `i2a bench scaling`: 2..32 point-world agents in one process (`tiny` learned controllers in one
/// batched pass), lock-step with a shortest step of `control_period`, whose planners chat every
/// round: decentralised (each agent writes one message per round to the next agent of a ring) and
/// hub (the hub writes to all each round, every spoke answers the hub each round). The planners are
/// the benchmark's own (the point world's `environment` planner, replaced): one instruction that
/// never ends, a message on every advance, and a log of the rounds between each handed message's
/// round (the sender's step) and the step of the planner call it was handed to.
struct ScalingBenchOptions {
    std::string vendor;  ///< empty: the first compiled-in vendor
    std::vector<int> agents{2, 4, 8, 16, 32};
    std::vector<std::string> chat_modes{"decentralised", "hub"};
    std::chrono::nanoseconds control_period{std::chrono::milliseconds(20)};
    double seconds = 8.0;          ///< stepping time per row at the control period (the horizon)
    std::int32_t domain_id = 100;  ///< one domain per row from here
    std::chrono::nanoseconds timeout{std::chrono::seconds(90)};  ///< per row
};

/// Returns {"rows": [{agents, chat_mode, steps_per_s, chat_p99_rounds, chat_p50_rounds,
/// chat_max_rounds, chat_messages, chat_sent, missed_steps, ...}], "target_chat_p99_rounds", "notes"}.
nlohmann::json run_scaling_bench(const ScalingBenchOptions& options, std::ostream* progress);
std::string format_scaling_bench(const nlohmann::json& result);

}  // namespace i2a::bench
