// `i2a bench lockstep`: the highest lock-step rate of the environment and one agent, in one
// process and in two, next to the raw vendor round trip of the same run.
#include <algorithm>

#include "agent_bench.hpp"
#include "bench_support.hpp"
#include "child_process.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "pingpong.hpp"
#include "transport_bench.hpp"

namespace i2a::bench {

namespace {

using nlohmann::json;
using namespace std::chrono_literals;

constexpr double target_two_process_steps_per_s = 2000.0;

// The raw vendor ping-pong of bench/transport (64 B, a pong process), median round trip in us.
RttSummary raw_round_trip(const LockstepBenchOptions& o, const std::string& vendor, std::int32_t domain) {
    PingPongOptions p;
    p.domain_id = domain;
    p.count = o.rtt_count;
    p.warmup = std::min(200, o.rtt_count);
    ChildProcess pong(
        {o.self_exe, "bench", "raw-pong", "--vendor", vendor, "--domain", std::to_string(domain), "--size",
         std::to_string(p.payload_bytes), "--ping-topic", p.ping_topic, "--pong-topic", p.pong_topic, "--quiet"},
        true);
    std::unique_ptr<Pinger> pinger = make_raw_pinger(vendor, p);
    const RttSummary s = summarize(run_ping(*pinger, p));
    pinger.reset();
    if (!pong.wait(10s)) pong.terminate(2s);
    return s;
}

// One agent `a0` with the tiny learned controller and a replay planner with no latency; its one
// instruction never ends, so the planner has nothing to do after the first step.
std::string scenario_text(const std::string& vendor, std::int32_t domain, std::uint64_t steps,
                          const std::string& replay) {
    PointRun head{vendor, domain, std::chrono::nanoseconds(0), steps, "online", std::chrono::seconds(1)};
    return point_scenario_head(head) + "agents:\n  - id: a0\n    planner: {kind: replay, file: " + replay +
           "}\n    stop: {threshold: 1.0}\n";
}

void check(const agent::RunReport& r, const std::string& what) {
    if (!r.error.empty()) throw Error("bench lockstep: " + what + ": " + r.error);
    if (r.interrupted) throw Error("bench lockstep: " + what + ": did not finish within the timeout");
    if (r.env.steps < 2) throw Error("bench lockstep: " + what + ": fewer than two steps");
}

}  // namespace

json run_lockstep_bench(const LockstepBenchOptions& o, std::ostream* progress) {
    if (o.steps < 2) throw ConfigError("", 0, "--steps", "must be at least 2");
    if (o.rounds < 1) throw ConfigError("", 0, "--rounds", "must be at least 1");
    if (o.self_exe.empty()) throw Error("bench lockstep: the i2a executable is not known");
    std::vector<std::string> vendors = o.vendors;
    if (vendors.empty()) {
        for (const std::string& v : mw::compiled_vendors()) {
            if (has_raw_reference(v)) vendors.push_back(v);
        }
    }
    for (const std::string& v : vendors) {
        (void)resolve_vendor(v);
        if (!has_raw_reference(v))
            throw ConfigError("", 0, "--vendor", "no raw reference for vendor '" + v + "' in this build");
    }
    check_domains(o.domain_id, 3 * static_cast<int>(vendors.size()));
    const agent::EnvironmentRegistry registry = agent::EnvironmentRegistry::builtin();
    ScratchDir dir("lockstep");
    const std::string replay = dir.write("replay.yaml", "loop: true\ninstructions: [go to the goal]\n");
    agent::RunOptions ro;
    ro.timeout = o.timeout;
    json rows = json::array();
    std::int32_t domain = o.domain_id;
    for (const std::string& vendor : vendors) {
        const std::int32_t d = domain;
        domain += 3;
        const std::string one_path = dir.write(vendor + "_one.yaml", scenario_text(vendor, d + 1, o.steps, replay));
        const std::string two_path = dir.write(vendor + "_two.yaml", scenario_text(vendor, d + 2, o.steps, replay));
        const agent::Scenario one_scenario = agent::load_scenario(one_path, registry);
        const agent::Scenario two_scenario = agent::load_scenario(two_path, registry);
        // Per round: the raw round trip, then one process, then two, each with fresh participants.
        std::vector<double> raw_us, raw_p99_us, one_rate, two_rate;
        std::uint64_t missed = 0, resends = 0, unheard_ends = 0;
        std::string controller;
        for (int round = 0; round < o.rounds; ++round) {
            const RttSummary raw = raw_round_trip(o, vendor, d);
            raw_us.push_back(raw.median_us);
            raw_p99_us.push_back(raw.p99_us);

            const agent::RunReport one = agent::run_scenario(one_scenario, registry, ro);
            check(one, vendor + " in one process");
            one_rate.push_back(one.env.steps_per_s);
            controller = one.agents.empty() ? std::string() : one.agents.front().controller;

            ChildProcess agent_process({o.self_exe, "agent", two_path, "--agent", "a0", "--quiet"}, true);
            const agent::RunReport two = agent::run_environment(two_scenario, registry, ro);
            // The environment's end-of-run status (best effort, said five times) ends the agent
            // process; when it missed all five, SIGTERM ends it as Ctrl-C would (exit 130). The
            // figures are the environment's and stand either way; the row counts such ends.
            std::optional<int> code = agent_process.wait(10s);
            const bool heard_end = code.has_value();
            if (!code) code = agent_process.terminate(5s);
            check(two, vendor + " in two processes");
            if (*code != 0 && !(!heard_end && *code == 130)) {
                throw Error("bench lockstep: the agent process exited with code " + std::to_string(*code));
            }
            unheard_ends += heard_end ? 0 : 1;
            two_rate.push_back(two.env.steps_per_s);
            for (const agent::RunReport* r : {&one, &two}) {
                for (std::uint64_t m : r->env.missed_steps) missed += m;
                resends += r->env.resends;
            }
            if (progress != nullptr) {
                *progress << "bench lockstep: " << vendor << " round " << round + 1 << "/" << o.rounds << ": raw "
                          << fixed(raw.median_us, 1) << " us, one process " << fixed(one.env.steps_per_s, 0)
                          << " steps/s, two processes " << fixed(two.env.steps_per_s, 0) << " steps/s" << std::endl;
            }
        }
        const double rtt = quantile(raw_us, 0.5);
        for (int processes : {1, 2}) {
            const std::vector<double>& rates = processes == 1 ? one_rate : two_rate;
            const double rate = quantile(rates, 0.5);
            json row{{"vendor", vendor},
                     {"processes", processes},
                     {"steps_per_s", rate},
                     {"rounds_steps_per_s", rates},
                     {"raw_rtt_us", rtt},
                     {"rounds_raw_rtt_us", raw_us},
                     {"raw_rtt_p99_us", quantile(raw_p99_us, 0.5)},
                     {"raw_rtt_bound_steps_per_s", rtt > 0 ? 1e6 / rtt : 0.0},
                     {"fraction_of_bound", rtt > 0 ? rate * rtt / 1e6 : 0.0},
                     {"steps", o.steps},
                     {"controller", controller}};
            if (processes == 2) {
                row["agent_ends_unheard"] = unheard_ends;
            } else {
                row["missed_steps_all_rows"] = missed;
                row["resends_all_rows"] = resends;
            }
            rows.push_back(std::move(row));
        }
    }
    json j;
    j["rows"] = rows;
    j["steps"] = o.steps;
    j["rounds"] = o.rounds;
    j["target_steps_per_s"] = target_two_process_steps_per_s;
    j["notes"] = json{
        {"steps_per_s",
         "environment steps/s, (N - 1) / (t_last - t_first), of a lock-step run with no shortest step: the "
         "environment publishes the observation, the agent's controller steps and answers, the environment steps"},
        {"agent",
         "one point-world agent, the tiny learned controller with seeded random weights (untrained: the figure is "
         "the runtime's, not a policy's), a replay planner with no latency whose one instruction never ends"},
        {"processes",
         "1: environment node and agent in this process (two participants); 2: the environment here, "
         "the agent in a child `i2a agent` process"},
        {"raw_rtt_us",
         "median round trip of bench/transport's raw vendor ping-pong (64 B, reliable, keep-last 1, a pong process), "
         "measured in the same run; raw_rtt_bound_steps_per_s = 1e6 / raw_rtt_us, since one lock-step is one "
         "observation out and one action back"},
        {"rounds",
         "each figure is the median over `rounds` rounds; a round measures the raw round trip, then one process, "
         "then two, each with fresh participants and processes (rounds_* hold every round's figure)"},
        {"one_process_bound",
         "the raw bound is a cross-process round trip: in one process the vendors deliver without it, so a "
         "one-process row may exceed it"},
        {"target", "two processes >= target_steps_per_s"}};
    return j;
}

std::string format_lockstep_bench(const json& r) {
    std::vector<std::vector<std::string>> rows;
    for (const json& x : r["rows"]) {
        rows.push_back({x["vendor"].get<std::string>(), std::to_string(x["processes"].get<int>()),
                        fixed(x["steps_per_s"].get<double>(), 0), fixed(x["raw_rtt_us"].get<double>(), 1),
                        fixed(x["raw_rtt_bound_steps_per_s"].get<double>(), 0),
                        fixed(x["fraction_of_bound"].get<double>(), 2),
                        std::to_string(x["rounds_steps_per_s"].size())});
    }
    std::string out =
        "i2a bench lockstep (" + std::to_string(r["steps"].get<std::uint64_t>()) +
        " lock-steps per run, medians of rounds, target >= " + fixed(r["target_steps_per_s"].get<double>(), 0) +
        " steps/s across two processes)\n";
    out += text_table({"vendor", "processes", "steps/s", "raw rtt us", "bound steps/s", "of bound", "rounds"}, rows);
    return out;
}

}  // namespace i2a::bench
