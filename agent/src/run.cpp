// Running a scenario in one process or in parts.
#include "i2a/agent/run.hpp"

#include <optional>
#include <thread>

#include "crew.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"

namespace i2a::agent {

namespace {

using Clock = std::chrono::steady_clock;

void apply_overrides(Scenario& s, const RunOptions& o) {
    mw::override_transport(s.middleware, o.vendor, o.domain, s.file);
    if (!o.vendor.empty()) {
        for (ScenarioAgent& a : s.agents) a.vendor.clear();
    }
}

// Cyclone DDS 0.10 keeps one permissions document per domain and process (the first secured
// participant's): a process that runs several of a secured scenario's participants on it runs them
// all as `gateway`, whose permissions are the union of the agents' (the process holds every one
// of their keys anyway). Fast DDS keeps each participant's own.
void one_identity_per_process(Scenario& s, std::size_t participants) {
    if (!s.middleware.security.enabled() || participants < 2 || s.middleware.transport.vendor != "cyclonedds") return;
    const auto gateway = s.middleware.security.participants.find("gateway");
    if (gateway == s.middleware.security.participants.end()) return;  // for_participant names what is missing
    const mw::SecurityConfig::Identity shared = gateway->second;
    for (auto& [name, identity] : s.middleware.security.participants) identity = shared;
}

EnvironmentNodeOptions node_options(const Scenario& s, const RunOptions& o) {
    EnvironmentNodeOptions n;
    n.transport = s.middleware.transport;
    n.transport.security = s.middleware.security.for_participant("environment");
    n.qos = s.middleware.qos;
    n.agents = s.agent_ids();
    n.mode = s.run.mode;
    n.period = s.run.control_period;
    n.deadline = s.run.deadline;
    n.max_hold = s.run.max_hold;
    n.start_timeout = s.run.start_timeout;
    n.observers = s.run.observers;
    n.episodes = s.run.episodes;
    n.horizon = s.run.horizon;
    n.seed = s.run.seed;
    for (const ScenarioAgent& a : s.agents) n.guards.push_back(a.guard);
    n.log = o.log;
    return n;
}

std::string figure_text(const std::vector<Figure>& figures) {
    std::string out;
    for (const auto& [name, value] : figures) {
        char buf[64];
        std::snprintf(buf, sizeof buf, "%s %g", name.c_str(), value);
        out += (out.empty() ? "" : ", ") + std::string(buf);
    }
    return out;
}

// Waits for `done` while printing progress; returns whether it was interrupted (stop or timeout).
bool supervise(const RunOptions& o, const std::function<bool()>& done, const std::function<std::string()>& line) {
    const auto start = Clock::now();
    auto next = start + std::chrono::seconds(1);
    for (;;) {
        if (done()) return false;
        if (o.stop != nullptr && o.stop->load()) return true;
        if (o.timeout.count() > 0 && Clock::now() - start >= o.timeout) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
        if (o.progress && Clock::now() >= next) {
            o.progress(line());
            next += std::chrono::seconds(1);
        }
    }
}

// The environment's end of the run, seen by a process that runs only agents or planners.
class EndWatch {
public:
    EndWatch(const mw::TransportConfig& transport, const mw::QosSet& qos, std::vector<std::string> agents)
        : agents_(std::move(agents)),
          participant_([&] {
              mw::TransportConfig t = transport;
              t.participant_name = "i2a-end-watch";
              return t;
          }()),
          reader_(participant_.create_reader<msg::AgentStatus>(qos.for_topic(mw::MessageKind::Status))) {}

    bool ended() {
        while (reader_.take_one(sample_)) {
            if (ends_run_of(sample_, agents_)) ended_ = true;
        }
        return ended_;
    }

private:
    std::vector<std::string> agents_;
    mw::Participant participant_;
    mw::Reader<msg::AgentStatus> reader_;
    msg::AgentStatus sample_;
    bool ended_ = false;
};

std::vector<AgentConfig> configs_for(const Scenario& s, const EnvironmentRegistry& registry,
                                     const std::vector<std::string>& ids, const RunOptions& o) {
    std::vector<AgentConfig> out;
    for (const std::string& id : ids) {
        AgentConfig c = agent_config(s, registry, id);
        c.log = o.events;
        out.push_back(std::move(c));
    }
    return out;
}

}  // namespace

namespace {

// The environment node, and with `with_agents` every agent and local gateway, in this process.
RunReport run_with_environment(const Scenario& original, const EnvironmentRegistry& registry, const RunOptions& o,
                               bool with_agents) {
    Scenario s = original;
    apply_overrides(s, o);
    one_identity_per_process(s, with_agents ? s.agents.size() + 1 : 1);
    RunReport report;
    report.scenario = s.file;
    report.environment = s.environment_kind;
    const EnvironmentKind& kind = registry.at(s.environment_kind, s.file, s.environment_line);
    std::optional<AgentGroup> agents;
    if (with_agents) agents.emplace(configs_for(s, registry, s.agent_ids(), o));
    EnvironmentNode node(kind.make(s.environment), node_options(s, o));
    const auto t0 = Clock::now();
    if (agents) agents->start();
    node.start();
    const std::uint64_t horizon = s.run.horizon;
    report.interrupted = supervise(o, [&] { return node.finished(); }, [&] {
        const EnvironmentMetrics m = node.metrics();
        if (!m.started) return std::string("waiting for the agents");
        return "episode " + std::to_string(std::min(m.episodes + 1, s.run.episodes)) + "/" +
               std::to_string(s.run.episodes) + ", steps " + std::to_string(m.steps) +
               (horizon ? " (horizon " + std::to_string(horizon) + ")" : "") + ", " +
               std::to_string(static_cast<long long>(m.steps_per_s)) + " steps/s";
    });
    node.stop();
    if (agents) agents->stop();
    report.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    report.env = node.metrics();
    if (agents) report.agents = agents->metrics();
    report.error = report.env.error;
    if (o.after) o.after(node.environment());
    return report;
}

}  // namespace

RunReport run_scenario(const Scenario& scenario, const EnvironmentRegistry& registry, const RunOptions& o) {
    return run_with_environment(scenario, registry, o, true);
}

RunReport run_environment(const Scenario& scenario, const EnvironmentRegistry& registry, const RunOptions& o) {
    return run_with_environment(scenario, registry, o, false);
}

RunReport run_agents(const Scenario& original, const EnvironmentRegistry& registry, const std::vector<std::string>& ids,
                     const RunOptions& o) {
    Scenario s = original;
    apply_overrides(s, o);
    one_identity_per_process(s, ids.size());
    RunReport report;
    report.scenario = s.file;
    report.environment = s.environment_kind;
    AgentGroup agents(configs_for(s, registry, ids, o));
    // The watch reads status only: it runs as the process's first agent.
    mw::TransportConfig watch = s.middleware.transport;
    if (!ids.empty()) watch.security = s.middleware.security.for_participant(ids.front());
    EndWatch end(watch, s.middleware.qos, ids);
    const auto t0 = Clock::now();
    agents.start();
    report.interrupted = supervise(o, [&] { return end.ended(); }, [&] {
        std::string line;
        for (const AgentMetrics& m : agents.metrics()) {
            line += (line.empty() ? "" : "; ") + m.id + " steps " + std::to_string(m.steps) + ", instructions " +
                    std::to_string(m.instructions);
        }
        return line;
    });
    agents.stop();
    report.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    report.agents = agents.metrics();
    return report;
}

std::string report_table(const RunReport& r) {
    std::string out;
    char buf[512];
    std::snprintf(buf, sizeof buf, "%-14s %8s %10s %9s %10s %9s %8s %8s %8s %7s %7s\n", "agent", "steps", "steps/s",
                  "instr.", "plan ms", "p95 ms", "stale", "blocked", "chat out", "in", "missed");
    out += buf;
    for (std::size_t i = 0; i < r.agents.size(); ++i) {
        const AgentMetrics& a = r.agents[i];
        const planner::LatencyStats none;
        const planner::LatencyStats& calls = a.planner ? a.planner->call_ms : none;
        std::uint64_t missed = 0;
        for (std::size_t k = 0; k < r.env.missed_steps.size() && k < r.agents.size(); ++k) {
            if (k == i) missed = r.env.missed_steps[k];
        }
        std::snprintf(buf, sizeof buf, "%-14s %8llu %10.1f %9llu %10.1f %9.1f %8.1f %8llu %8llu %7llu %7llu\n",
                      a.id.c_str(), static_cast<unsigned long long>(a.steps), a.steps_per_s,
                      static_cast<unsigned long long>(a.instructions), calls.mean, calls.p95, a.staleness.mean,
                      static_cast<unsigned long long>(a.blocking_steps),
                      static_cast<unsigned long long>(a.planner ? a.planner->chat_sent : 0),
                      static_cast<unsigned long long>(a.planner ? a.planner->chat_received : 0),
                      static_cast<unsigned long long>(missed));
        out += buf;
    }
    if (!r.env.kind.empty()) {
        std::snprintf(buf, sizeof buf, "%s: %llu episode(s), %llu steps, %.1f steps/s; ", r.env.kind.c_str(),
                      static_cast<unsigned long long>(r.env.episodes), static_cast<unsigned long long>(r.env.steps),
                      r.env.steps_per_s);
        out += buf + figure_text(r.env.last_episode) + "\n";
    }
    if (!r.error.empty()) out += "error: " + r.error + "\n";
    if (r.interrupted) out += "interrupted before the run ended\n";
    return out;
}

}  // namespace i2a::agent
