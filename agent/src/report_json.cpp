#include <nlohmann/json.hpp>

#include "i2a/agent/run.hpp"
#include "i2a/planner_gateway/metrics.hpp"

namespace i2a::agent {

namespace {

nlohmann::json stats(const planner::LatencyStats& s) {
    return {{"count", s.count}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

nlohmann::json figures(const std::vector<Figure>& f) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [name, value] : f) j[name] = value;
    return j;
}

nlohmann::json guard_json(const GuardCounters& g) {
    nlohmann::json causes = nlohmann::json::object();
    for (std::size_t k = 0; k < GuardCounters::causes; ++k) {
        causes[to_string(static_cast<GuardCounters::Cause>(k))] = g.violations[k];
    }
    return {{"actions", g.actions}, {"clamped", g.clamped}, {"rejected", g.rejected}, {"violations", causes}};
}

}  // namespace

std::string report_json(const RunReport& r) {
    nlohmann::json agents = nlohmann::json::array();
    for (std::size_t i = 0; i < r.agents.size(); ++i) {
        const AgentMetrics& a = r.agents[i];
        nlohmann::json j = {
            {"id", a.id},
            {"controller", a.controller},
            {"steps", a.steps},
            {"steps_per_s", a.steps_per_s},
            {"episodes", a.episodes},
            {"instructions", a.instructions},
            {"instructions_dropped", a.instructions_dropped},
            {"stop_events", a.stop_events},
            {"stops_by_cause", {{"head", a.stops_by_cause[0]}, {"timer", a.stops_by_cause[1]}, {"stuck", a.stops_by_cause[2]}}},
            {"staleness_mean", a.staleness.mean},
            {"staleness", stats(a.staleness)},
            {"blocking_steps", a.blocking_steps},
            {"blocking_ms", a.blocking_ms},
            {"refused_steps", a.refused_steps},
            {"refused_instructions", a.refused_instructions},
            {"write_failures", a.write_failures},
        };
        if (a.planner) {
            const planner::GatewayMetrics& p = *a.planner;
            j["planner_latency_ms"] = {{"mean", p.call_ms.mean}, {"p95", p.call_ms.p95}, {"count", p.call_ms.count}};
            j["advance_ms"] = stats(p.advance_ms);
            j["emit_ms"] = stats(p.emit_ms);
            j["chat_sent"] = p.chat_sent;
            j["chat_received"] = p.chat_received;
            j["chat_deferred"] = p.chat_deferred;
            j["instructions_issued"] = p.instructions_issued;
            j["planner_failures"] = p.planner.total_failures();
            j["gateway"] = nlohmann::json::parse(planner::metrics_json(p));  // every counter, failures by kind
        } else {
            j["planner_latency_ms"] = {{"mean", nullptr}, {"p95", nullptr}, {"count", 0}};
            j["chat_sent"] = nullptr;
            j["chat_received"] = nullptr;
        }
        j["guard"] = a.guarded ? guard_json(a.guard) : nlohmann::json(nullptr);
        if (i < r.env.missed_steps.size()) {
            j["guard_env"] = r.env.guarded[i] ? guard_json(r.env.guard[i]) : nlohmann::json(nullptr);
            j["missed_steps"] = r.env.missed_steps[i];
            j["lost"] = r.env.lost[i];
        } else {
            j["missed_steps"] = nullptr;
        }
        agents.push_back(std::move(j));
    }
    nlohmann::json out = {
        {"scenario", r.scenario},
        {"environment", r.environment},
        {"wall_s", r.wall_s},
        {"ok", r.ok()},
        {"interrupted", r.interrupted},
        {"agents", agents},
    };
    if (!r.error.empty()) out["error"] = r.error;
    if (!r.env.kind.empty()) {
        nlohmann::json env = figures(r.env.last_episode);
        env["kind"] = r.env.kind;
        env["episodes"] = r.env.episodes;
        env["steps"] = r.env.steps;
        env["steps_per_s"] = r.env.steps_per_s;
        env["holds"] = r.env.holds;
        env["hold_ms"] = r.env.hold_ms;
        env["resends"] = r.env.resends;
        // Per agent, in the scenario's order (an environment-only process runs no agents of its own).
        env["missed_steps"] = r.env.missed_steps;
        env["lost"] = r.env.lost;
        env["refused_actions"] = {{"unknown_agent", r.env.refused_unknown_agent},
                                  {"stale_step", r.env.refused_stale_step},
                                  {"other_episode", r.env.refused_other_episode}};
        nlohmann::json guards = nlohmann::json::array();
        for (std::size_t i = 0; i < r.env.guard.size(); ++i) {
            guards.push_back(r.env.guarded[i] ? guard_json(r.env.guard[i]) : nlohmann::json(nullptr));
        }
        env["guard"] = guards;  // per agent, in the scenario's order; null: no guard
        nlohmann::json per_episode = nlohmann::json::array();
        for (const auto& f : r.env.episode_figures) per_episode.push_back(figures(f));
        env["per_episode"] = per_episode;
        out["env"] = env;
    }
    return out.dump(2);
}

}  // namespace i2a::agent
