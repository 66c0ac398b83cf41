// `i2a bench async`, `i2a bench lockstep`, `i2a bench scaling`: the agent runtime's benchmarks.
// Flags and printing only: the work is bench/agent's.
#include <iostream>

#include "agent_bench.hpp"
#include "child_process.hpp"
#include "commands.hpp"

namespace i2a::cli {

namespace {

std::chrono::nanoseconds seconds_to_ns(double s) { return std::chrono::nanoseconds(static_cast<long long>(s * 1e9)); }

// When `cmd` is chosen, runs `bench` and prints its result as JSON (with `json`) or as `format`'s
// table; progress goes to stderr either way.
void on_chosen(CLI::App& cmd, Action& action, bool& json, std::function<nlohmann::json()> bench,
               std::string (*format)(const nlohmann::json&)) {
    cmd.add_flag("--json", json, "Print the result as JSON (progress goes to stderr)");
    cmd.callback([&action, &json, bench, format] {
        action = [&json, bench, format] {
            const nlohmann::json result = bench();
            if (json) {
                std::cout << result.dump(2) << std::endl;
            } else {
                std::cout << format(result) << std::flush;
            }
            return 0;
        };
    });
}

struct AsyncFlags {
    bench::AsyncBenchOptions options;
    bool json = false;
    double timeout_s = 600;
    long long online_mean_ms = 1037, online_p95_ms = 1701, offline_mean_ms = 1222, offline_p95_ms = 2036;
};

struct LockstepFlags {
    bench::LockstepBenchOptions options;
    bool json = false;
    double timeout_s = 60;
};

struct ScalingFlags {
    bench::ScalingBenchOptions options;
    bool json = false;
    double period_ms = 20;
    double timeout_s = 90;
};

void add_async(CLI::App& bench_cmd, Action& action) {
    static AsyncFlags f;
    CLI::App* cmd = bench_cmd.add_subcommand(
        "async", "Env steps/s with online, offline and no planning (replay planner with the paper's latencies)");
    cmd->add_option("--vendor", f.options.vendor, "DDS vendor (default: the first compiled in)");
    cmd->add_option("--domain", f.options.domain_id, "DDS domain of the online run (offline +1, controller-only +2)")
        ->check(CLI::Range(0, mw::max_domain_id))
        ->capture_default_str();
    cmd->add_option("--instructions", f.options.instructions,
                    "Instructions per run (each run takes that many x 25 steps)")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
    cmd->add_option("--steps-per-instruction", f.options.steps_per_instruction,
                    "Steps before the stop timer ends an instruction")
        ->check(CLI::Range(1, 100000))
        ->capture_default_str();
    cmd->add_option("--online-latency", f.online_mean_ms, "Mean advance latency online, ms")
        ->check(CLI::Range(0, 600000))
        ->capture_default_str();
    cmd->add_option("--online-p95", f.online_p95_ms, "95th percentile of it, ms")
        ->check(CLI::Range(0, 600000))
        ->capture_default_str();
    cmd->add_option("--offline-latency", f.offline_mean_ms, "Mean planner latency offline, ms")
        ->check(CLI::Range(0, 600000))
        ->capture_default_str();
    cmd->add_option("--offline-p95", f.offline_p95_ms, "95th percentile of it, ms")
        ->check(CLI::Range(0, 600000))
        ->capture_default_str();
    cmd->add_option("--seconds", f.timeout_s, "At most this many seconds per run (the figures of a cut run are kept)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    on_chosen(
        *cmd, action, f.json,
        [] {
            bench::AsyncBenchOptions o = f.options;
            o.online_latency = {std::chrono::milliseconds(f.online_mean_ms),
                                std::chrono::milliseconds(f.online_p95_ms)};
            o.offline_latency = {std::chrono::milliseconds(f.offline_mean_ms),
                                 std::chrono::milliseconds(f.offline_p95_ms)};
            o.timeout = seconds_to_ns(f.timeout_s);
            return bench::run_async_bench(o, &std::cerr);
        },
        bench::format_async_bench);
}

void add_lockstep(CLI::App& bench_cmd, Action& action) {
    static LockstepFlags f;
    CLI::App* cmd = bench_cmd.add_subcommand(
        "lockstep", "Highest lock-step rate of environment + one agent, one and two processes, next to the raw RTT");
    cmd->add_option("--vendor", f.options.vendors, "Vendors (default: every compiled-in one with a raw reference)");
    cmd->add_option("--steps", f.options.steps, "Lock-steps per run")
        ->check(CLI::Range(2, 100000000))
        ->capture_default_str();
    cmd->add_option("--rounds", f.options.rounds, "Runs per row, fresh processes each (rows give the median)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    cmd->add_option("--rtt-count", f.options.rtt_count, "Raw round trips per vendor")
        ->check(CLI::Range(10, 1000000))
        ->capture_default_str();
    cmd->add_option("--domain", f.options.domain_id, "First DDS domain (three per vendor)")
        ->check(CLI::Range(0, mw::max_domain_id))
        ->capture_default_str();
    cmd->add_option("--seconds", f.timeout_s, "At most this many seconds per run (a run cut short fails)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    on_chosen(
        *cmd, action, f.json,
        [] {
            bench::LockstepBenchOptions o = f.options;
            o.self_exe = bench::self_executable();
            o.timeout = seconds_to_ns(f.timeout_s);
            return bench::run_lockstep_bench(o, &std::cerr);
        },
        bench::format_lockstep_bench);
}

void add_scaling(CLI::App& bench_cmd, Action& action) {
    static ScalingFlags f;
    CLI::App* cmd = bench_cmd.add_subcommand(
        "scaling", "Env steps/s and chat delivery delay (p99 rounds) of 2..32 agents, decentralised and hub");
    cmd->add_option("--vendor", f.options.vendor, "DDS vendor (default: the first compiled in)");
    cmd->add_option("--agents", f.options.agents, "Agent counts (default 2 4 8 16 32)")->check(CLI::Range(2, 64));
    cmd->add_option("--chat-mode", f.options.chat_modes, "decentralised and/or hub (default both)")
        ->check(CLI::IsMember({"decentralised", "hub"}));
    cmd->add_option("--period", f.period_ms, "Shortest lock-step, ms (a round)")
        ->check(CLI::Range(1.0, 1000.0))
        ->capture_default_str();
    cmd->add_option("--seconds", f.options.seconds, "Stepping time per row at the period (sets the horizon)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    cmd->add_option("--domain", f.options.domain_id, "First DDS domain (one per row)")
        ->check(CLI::Range(0, mw::max_domain_id))
        ->capture_default_str();
    cmd->add_option("--timeout", f.timeout_s, "At most this many seconds per row (a row cut short fails)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    on_chosen(
        *cmd, action, f.json,
        [] {
            bench::ScalingBenchOptions o = f.options;
            o.control_period = seconds_to_ns(f.period_ms / 1e3);
            o.timeout = seconds_to_ns(f.timeout_s);
            return bench::run_scaling_bench(o, &std::cerr);
        },
        bench::format_scaling_bench);
}

}  // namespace

void add_agent_bench_commands(CLI::App& bench_cmd, Action& action) {
    add_async(bench_cmd, action);
    add_lockstep(bench_cmd, action);
    add_scaling(bench_cmd, action);
}

}  // namespace i2a::cli
