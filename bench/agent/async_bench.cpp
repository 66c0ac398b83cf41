// `i2a bench async`: online against offline planning against the controller alone.
#include <algorithm>
#include <functional>
#include <thread>

#include "agent_bench.hpp"
#include "bench_support.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/core/error.hpp"

namespace i2a::bench {

namespace {

using nlohmann::json;

// The paper's table "async" (Minecraft Diamond): online 37.5 env steps/s, offline 13.4.
constexpr double paper_online_over_offline = 2.8;
constexpr double target_online_over_controller_only = 0.95;

struct ModeRun {
    std::string name;
    std::string yaml;
    agent::RunReport report;
    std::string error;
};

// One agent `a0`: the tiny learned controller, a replay planner from `replay_file` and the stop timer.
std::string agent_yaml(const std::string& replay_file, const std::string& stop) {
    return "agents:\n  - id: a0\n    planner: {kind: replay, file: " + replay_file + "}\n    stop: " + stop + "\n";
}

std::string replay_text(const planner::LatencyModel& advance, const planner::LatencyModel& emit, std::uint64_t seed) {
    return "loop: true\nadvance_latency: " + latency_yaml(advance) + "\nemit_latency: " + latency_yaml(emit) +
           "\nlatency_seed: " + std::to_string(seed) + "\ninstructions: [go to the goal, go right, go up, go left]\n";
}

json latency_json(const planner::LatencyStats& s) {
    return json{{"count", s.count}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

json mode_json(const ModeRun& m) {
    const agent::RunReport& r = m.report;
    json j{{"steps", r.env.steps}, {"steps_per_s", r.env.steps_per_s}, {"wall_s", r.wall_s},
           {"holds", r.env.holds}, {"hold_ms", r.env.hold_ms},         {"interrupted", r.interrupted}};
    j["missed_steps"] = r.env.missed_steps.empty() ? 0 : r.env.missed_steps.front();
    if (!r.agents.empty()) {
        const agent::AgentMetrics& a = r.agents.front();
        j["instructions"] = a.instructions;
        j["stop_events"] = a.stop_events;
        j["staleness_steps"] = latency_json(a.staleness);
        j["blocking_steps"] = a.blocking_steps;
        j["blocking_ms"] = a.blocking_ms;
        j["controller"] = a.controller;
        if (a.planner) {
            j["planner_advance_ms"] = latency_json(a.planner->advance_ms);
            j["planner_emit_ms"] = latency_json(a.planner->emit_ms);
        }
    }
    return j;
}

}  // namespace

json run_async_bench(const AsyncBenchOptions& o, std::ostream* progress) {
    if (o.instructions < 2) throw ConfigError("", 0, "--instructions", "must be at least 2");
    if (o.steps_per_instruction < 1) throw ConfigError("", 0, "--steps-per-instruction", "must be at least 1");
    check_domains(o.domain_id, 3);
    const std::string vendor = resolve_vendor(o.vendor);
    const std::uint64_t horizon = o.instructions * o.steps_per_instruction;
    const std::string n = std::to_string(o.steps_per_instruction);
    const std::string timer_stop = "{threshold: 1.0, min_steps: " + n + ", max_steps: " + n + "}";

    ScratchDir dir("async");
    // Online, every call is a model call (the background advance and the emit a stop asks for);
    // offline, the one serial planner step per instruction is (advance, then an emit from its draft).
    const std::string online_file =
        dir.write("online.yaml", replay_text(o.online_latency, o.online_latency, o.latency_seed));
    const std::string offline_file =
        dir.write("offline.yaml", replay_text(o.offline_latency, planner::LatencyModel{}, o.latency_seed));
    const std::string only_file = dir.write("controller_only.yaml", "loop: true\ninstructions: [go to the goal]\n");

    // No shortest step: the environment's own work paces it, and a held step costs the wait plus
    // that work, as in algorithm 2's serial loop (a shortest step would overlap the two).
    PointRun head{vendor, o.domain_id, std::chrono::nanoseconds(0), horizon, "online", std::chrono::seconds(1)};
    const double env_step_ms = static_cast<double>(o.env_step.count()) / 1e6;
    head.env_step_ms = env_step_ms;
    std::vector<ModeRun> runs(3);
    runs[0].name = "online";
    runs[0].yaml = point_scenario_head(head) + agent_yaml(online_file, timer_stop);
    head.domain_id = o.domain_id + 1;
    head.planning = "offline";
    runs[1].name = "offline";
    runs[1].yaml = point_scenario_head(head) + agent_yaml(offline_file, timer_stop);
    head.domain_id = o.domain_id + 2;
    head.planning = "online";
    runs[2].name = "controller_only";
    // One instruction that never ends: the controller never waits and never goes without one.
    runs[2].yaml = point_scenario_head(head) + agent_yaml(only_file, "{threshold: 1.0}");

    const agent::EnvironmentRegistry registry = agent::EnvironmentRegistry::builtin();
    std::vector<agent::Scenario> scenarios;
    for (ModeRun& m : runs)
        scenarios.push_back(agent::load_scenario(dir.write(m.name + ".scenario.yaml", m.yaml), registry));

    if (progress != nullptr) {
        *progress << "bench async: " << vendor << ", online, offline and controller-only at once, " << horizon
                  << " lock-steps each (" << o.instructions << " instructions of " << o.steps_per_instruction
                  << " steps), environment step " << fixed(env_step_ms, 3) << " ms"
                  << std::endl;
    }
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        threads.emplace_back([&, i] {
            try {
                agent::RunOptions ro;
                ro.timeout = o.timeout;
                runs[i].report = agent::run_scenario(scenarios[i], registry, ro);
                if (!runs[i].report.error.empty()) runs[i].error = runs[i].report.error;
            } catch (const std::exception& e) {
                runs[i].error = e.what();
            }
        });
    }
    for (std::thread& t : threads) t.join();
    for (const ModeRun& m : runs) {
        if (!m.error.empty()) throw Error("bench async: the " + m.name + " run failed: " + m.error);
        if (m.report.agents.empty() || m.report.env.steps < 2) {
            throw Error("bench async: the " + m.name + " run made fewer than two steps");
        }
        if (progress != nullptr) {
            *progress << "  " << m.name << ": " << m.report.env.steps << " steps, "
                      << fixed(m.report.env.steps_per_s, 2) << " steps/s, " << fixed(m.report.wall_s, 1) << " s"
                      << std::endl;
        }
    }

    const agent::AgentMetrics& on = runs[0].report.agents.front();
    const agent::AgentMetrics& off = runs[1].report.agents.front();
    const double online = runs[0].report.env.steps_per_s;
    const double offline = runs[1].report.env.steps_per_s;
    const double only = runs[2].report.env.steps_per_s;
    json j;
    j["vendor"] = vendor;
    j["online_steps_per_s"] = online;
    j["offline_steps_per_s"] = offline;
    j["controller_only_steps_per_s"] = only;
    j["online_over_controller_only"] = only > 0 ? online / only : 0.0;
    j["online_over_offline"] = offline > 0 ? online / offline : 0.0;
    j["staleness_mean"] = on.staleness.mean;
    j["staleness_count"] = on.staleness.count;
    j["blocking_steps_mean"] = off.instructions > 0 ? static_cast<double>(off.blocking_steps) / off.instructions : 0.0;
    j["blocking_ms_mean"] = off.instructions > 0 ? off.blocking_ms / static_cast<double>(off.instructions) : 0.0;
    j["blocking_periods_mean"] =
        j["blocking_ms_mean"].get<double>() / env_step_ms;
    j["target_online_over_controller_only"] = target_online_over_controller_only;
    j["target_online_over_offline"] = paper_online_over_offline;
    j["paper"] = json{{"online_steps_per_s", 37.5},
                      {"offline_steps_per_s", 13.4},
                      {"staleness_mean", 51.2},
                      {"blocking_steps_mean", 35.4}};
    j["env_step_ms"] = env_step_ms;
    j["steps_per_instruction"] = o.steps_per_instruction;
    j["instructions"] = o.instructions;
    j["latency_model_ms"] =
        json{{"online", {{"mean", o.online_latency.mean.count()}, {"p95", o.online_latency.p95.count()}}},
             {"offline", {{"mean", o.offline_latency.mean.count()}, {"p95", o.offline_latency.p95.count()}}}};
    j["modes"] =
        json{{"online", mode_json(runs[0])}, {"offline", mode_json(runs[1])}, {"controller_only", mode_json(runs[2])}};
    j["notes"] = json{
        {"setup",
         "one point-world agent, the tiny learned controller with seeded random weights (its stop head is never "
         "heeded: threshold 1), lock-step against a point world whose own step takes env_step_ms (1/37.5 s, slept "
         "after the joint action is in, as algorithm 2's P.step; no shortest step), so the environment steps at "
         "about 37.5/s unless the agent holds a step; each instruction ends after steps_per_instruction steps "
         "(stop timer). The three runs go at the same time, each on its own DDS domain."},
        {"online_steps_per_s",
         "environment steps/s, (N - 1) / (t_last - t_first), of the run with online planning: a replay planner "
         "whose advance (in the background) and emit (on a stop event) each sleep a log-normal latency "
         "(latency_model_ms.online, whole milliseconds: the latency model takes milliseconds)"},
        {"offline_steps_per_s",
         "the same with offline planning: when an instruction is due the planner runs advance (log-normal "
         "latency_model_ms.offline) then emit (no latency of its own) while the agent waits and the environment "
         "holds the step; the planner's step starts on the observation of the held step (algorithm 2: the planner "
         "step follows the environment's), so a held step costs the planner's latency plus env_step_ms"},
        {"controller_only_steps_per_s",
         "the same agent and environment with one instruction that never ends: no stop, no planner wait"},
        {"staleness_mean", "online: mean steps from a stop event to the step that consumes the next instruction"},
        {"blocking_steps_mean",
         "offline: the runtime's blocking_steps (steps at which the controller waited for an instruction) divided by "
         "instructions consumed; in lock-step the environment holds the step, so this is 1 per instruction, and "
         "blocking_periods_mean = (wait time per instruction, blocking_ms_mean) / env_step_ms is the number of "
         "environment steps the wait would have taken (the paper's 35.4); the wait is counted from the stop event, "
         "so it includes the stopped step's own environment step"},
        {"ratios",
         "online_over_controller_only = online / controller-only (target >= 0.95); online_over_offline = "
         "online / offline (the paper's 2.8)"},
        {"stability",
         "each run takes instructions x steps_per_instruction steps; the offline time per instruction is dominated "
         "by the latency draw (coefficient of variation about 0.36), so over 56 instructions the mean wait, and "
         "with it the ratio, has a sampling error of about 3%"}};
    return j;
}

std::string format_async_bench(const json& r) {
    std::vector<std::vector<std::string>> rows;
    for (const char* m : {"online", "offline", "controller_only"}) {
        const json& x = r["modes"][m];
        rows.push_back(
            {m, fixed(x["steps_per_s"].get<double>(), 2), std::to_string(x.value("instructions", 0ull)),
             fixed(x["staleness_steps"]["mean"].get<double>(), 1),
             std::to_string(x["blocking_steps"].get<std::uint64_t>()),
             x.contains("planner_advance_ms") ? fixed(x["planner_advance_ms"]["mean"].get<double>(), 1) : "-",
             std::to_string(x["steps"].get<std::uint64_t>())});
    }
    std::string out = "i2a bench async (" + r["vendor"].get<std::string>() + ", lock-step, environment step " +
                      fixed(r["env_step_ms"].get<double>(), 2) + " ms, " +
                      std::to_string(r["steps_per_instruction"].get<std::uint64_t>()) + " steps per instruction)\n";
    out += text_table({"mode", "steps/s", "instructions", "staleness", "blocking steps", "advance ms", "steps"}, rows);
    out += "online / controller-only " + fixed(r["online_over_controller_only"].get<double>(), 3) +
           " (target >= " + fixed(r["target_online_over_controller_only"].get<double>(), 2) + ")\n";
    out += "online / offline         " + fixed(r["online_over_offline"].get<double>(), 3) + " (paper " +
           fixed(r["target_online_over_offline"].get<double>(), 1) + ")\n";
    out += "staleness mean " + fixed(r["staleness_mean"].get<double>(), 1) +
           " steps (paper 51.2), blocking steps mean " + fixed(r["blocking_steps_mean"].get<double>(), 1) +
           ", blocking wait " + fixed(r["blocking_ms_mean"].get<double>(), 0) +
           " ms = " + fixed(r["blocking_periods_mean"].get<double>(), 1) +
           " environment steps per instruction (paper: 35.4 blocking steps)\n";
    return out;
}

}  // namespace i2a::bench
