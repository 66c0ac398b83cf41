#include <cstdio>
#include <nlohmann/json.hpp>

#include "i2a/planner_gateway/metrics.hpp"

namespace i2a::planner {

namespace {

nlohmann::json stats_json(const LatencyStats& s) {
    return {{"count", s.count}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

}  // namespace

std::string metrics_json(const GatewayMetrics& m) {
    nlohmann::json failures = nlohmann::json::object();
    for (std::size_t i = 0; i < failure_kind_count; ++i) {
        failures[to_string(static_cast<FailureKind>(i))] = m.planner.failures[i];
    }
    const PlannerMetrics& p = m.planner;
    nlohmann::json j = {
        {"epoch", m.epoch},
        {"observations", m.observations},
        {"observations_ignored", m.observations_ignored},
        {"stop_events", m.stop_events},
        {"stale_stop_events", m.stale_stop_events},
        {"instructions_issued", m.instructions_issued},
        {"instructions_rejected", m.instructions_rejected},
        {"publish_failures", m.publish_failures},
        {"publish_retries", m.publish_retries},
        {"instructions_superseded", m.instructions_superseded},
        {"emits_without_instruction", m.emits_without_instruction},
        {"advances_postponed", m.advances_postponed},
        {"budget_exhausted_by", m.budget_exhausted_by},
        {"chat_received", m.chat_received},
        {"chat_dropped", m.chat_dropped},
        {"chat_sent", m.chat_sent},
        {"chat_rejected", m.chat_rejected},
        {"chat_deferred", m.chat_deferred},
        {"chat_replaced", m.chat_replaced},
        {"planner_exceptions", m.planner_exceptions},
        {"call_ms", stats_json(m.call_ms)},
        {"advance_ms", stats_json(m.advance_ms)},
        {"emit_ms", stats_json(m.emit_ms)},
        {"staleness_steps", stats_json(m.staleness_steps)},
        {"planner",
         {{"advance_calls", p.advance_calls},
          {"emit_calls", p.emit_calls},
          {"requests", p.requests},
          {"replies_ok", p.replies_ok},
          {"retries", p.retries},
          {"dropped", p.dropped},
          {"drafts_from_store", p.drafts_from_store},
          {"bad_frames", p.bad_frames},
          {"prompt_tokens", p.prompt_tokens},
          {"completion_tokens", p.completion_tokens},
          {"failures", failures},
          {"fallback",
           {{"switches", p.fallback_switches},
            {"returns", p.fallback_returns},
            {"probes", p.fallback_probes},
            {"over_budget", p.fallback_over_budget},
            {"active", p.fallback_active}}}}},
    };
    return j.dump();
}

std::string metrics_summary(const GatewayMetrics& m) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "instructions %llu, stop events %llu, observations %llu, advance %.1f ms mean / %.1f ms p95 (%llu), "
                  "emit %.1f ms mean / %.1f ms p95 (%llu)",
                  static_cast<unsigned long long>(m.instructions_issued), static_cast<unsigned long long>(m.stop_events),
                  static_cast<unsigned long long>(m.observations), m.advance_ms.mean, m.advance_ms.p95,
                  static_cast<unsigned long long>(m.advance_ms.count), m.emit_ms.mean, m.emit_ms.p95,
                  static_cast<unsigned long long>(m.emit_ms.count));
    std::string out = buf;
    std::string failures;
    for (std::size_t i = 0; i < failure_kind_count; ++i) {
        if (m.planner.failures[i] == 0) continue;
        failures += (failures.empty() ? "" : ", ") + std::string(to_string(static_cast<FailureKind>(i))) + " " +
                    std::to_string(m.planner.failures[i]);
    }
    if (!failures.empty()) out += "; planner failures: " + failures;
    if (m.planner_exceptions > 0) out += "; exceptions " + std::to_string(m.planner_exceptions);
    if (m.publish_failures > 0) out += "; refused instruction writes " + std::to_string(m.publish_failures);
    if (m.planner.fallback_switches > 0) {
        out += "; fallback switches " + std::to_string(m.planner.fallback_switches) + ", returns " +
               std::to_string(m.planner.fallback_returns) + ", in use #" + std::to_string(m.planner.fallback_active);
    }
    if (!m.budget_exhausted_by.empty()) out += "; advance budget spent (" + m.budget_exhausted_by + ")";
    return out;
}

}  // namespace i2a::planner
