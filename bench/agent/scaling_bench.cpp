// `i2a bench scaling`: throughput and chat delivery delay of 2..32 agents, decentralised and hub.
#include <algorithm>
#include <atomic>
#include <mutex>
#include <set>
#include <utility>

#include "agent_bench.hpp"
#include "bench_support.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/core/error.hpp"
#include "pingpong.hpp"

namespace i2a::bench {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

constexpr double target_chat_p99_rounds = 1.0;

// Every chat delay seen in one row, in rounds.
class DelayLog {
  public:
    void add(std::uint64_t rounds) {
        std::lock_guard<std::mutex> lock(mutex_);
        rounds_.push_back(static_cast<double>(rounds));
    }
    std::vector<double> take() {
        std::lock_guard<std::mutex> lock(mutex_);
        return std::move(rounds_);
    }

  private:
    std::mutex mutex_;
    std::vector<double> rounds_;
};

// The benchmark's planner: one instruction that never ends, and a chat message to `to` on every
// advance (the engine lets one out per round, the sender's step). Each message it is handed is
// logged once with its delay: the step of the call that was handed it minus the message's round.
class ChatProbePlanner final : public planner::Planner {
  public:
    ChatProbePlanner(std::string to, DelayLog& log) : to_(std::move(to)), log_(log) {}

    std::string_view kind() const noexcept override { return "chat-probe"; }

    planner::AdvanceResult advance(const planner::PlannerContext& c) override {
        advances_.fetch_add(1);
        record(c);
        planner::AdvanceResult r;
        r.updated = true;
        r.message = planner::ChatOut{to_, "round " + std::to_string(c.step)};
        return r;
    }

    planner::EmitResult emit(const planner::PlannerContext& c) override {
        emits_.fetch_add(1);
        record(c);
        planner::EmitResult r;
        r.instruction = "go to the goal";
        return r;
    }

    planner::PlannerMetrics metrics() const override {
        planner::PlannerMetrics m;
        m.advance_calls = advances_.load();
        m.emit_calls = emits_.load();
        return m;
    }
    planner::PlannerState state() const override { return {}; }

  private:
    // advance and emit run on two threads and each is handed every message once: log the first.
    void record(const planner::PlannerContext& c) {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const msg::ChatMessage& m : c.inbox) {
            if (seen_.emplace(m.sender, m.sequence_number).second) log_.add(c.step > m.round ? c.step - m.round : 0);
        }
    }

    std::string to_;
    DelayLog& log_;
    std::atomic<std::uint64_t> advances_{0};
    std::atomic<std::uint64_t> emits_{0};
    std::mutex mutex_;
    std::set<std::pair<std::string, std::uint64_t>> seen_;
};

std::string agent_id(int i) { return "s" + std::to_string(i); }

std::string scenario_text(const ScalingBenchOptions& o, const std::string& vendor, std::int32_t domain, int agents,
                          bool hub, std::uint64_t horizon) {
    PointRun head{vendor, domain, o.control_period, horizon, "online", std::chrono::seconds(1)};
    std::string y = point_scenario_head(head) + "agents:\n";
    for (int i = 0; i < agents; ++i) {
        y += "  - id: " + agent_id(i) + "\n    planner: {kind: environment}\n    stop: {threshold: 1.0}\n";
    }
    const std::string room = "scale" + std::to_string(domain);
    y += hub ? "chat: {mode: centralised, room: " + room + ", hub: " + agent_id(0) + ", replies: true}\n"
             : "chat: {mode: decentralised, room: " + room + "}\n";
    return y;
}

// The point world whose own planner (`planner: {kind: environment}`) is the chat probe: in a ring
// (decentralised) or around the hub, agent 0.
agent::EnvironmentRegistry probe_registry(bool hub, DelayLog& log) {
    agent::EnvironmentKind kind = agent::point_world_kind();
    kind.make_planner = [hub, &log](const agent::EnvironmentSetup& setup, std::size_t i,
                                    const planner::GatewayConfig&) -> std::unique_ptr<planner::Planner> {
        const std::size_t n = setup.agents.size();
        const std::string to = hub ? (i == 0 ? std::string("@all") : setup.agents[0]) : setup.agents[(i + 1) % n];
        return std::make_unique<ChatProbePlanner>(to, log);
    };
    agent::EnvironmentRegistry registry;
    registry.add(std::move(kind));
    return registry;
}

json run_row(const ScalingBenchOptions& o, const std::string& vendor, std::int32_t domain, int agents, bool hub,
             const ScratchDir& dir) {
    const std::uint64_t horizon = std::max<std::uint64_t>(
        10, static_cast<std::uint64_t>(o.seconds * 1e9 /
                                       static_cast<double>(std::max<std::int64_t>(1, o.control_period.count()))));
    DelayLog log;
    const agent::EnvironmentRegistry registry = probe_registry(hub, log);
    const std::string name = std::string(hub ? "hub" : "dec") + std::to_string(agents) + ".yaml";
    const agent::Scenario s =
        agent::load_scenario(dir.write(name, scenario_text(o, vendor, domain, agents, hub, horizon)), registry);
    agent::RunOptions ro;
    ro.timeout = o.timeout;
    const agent::RunReport report = agent::run_scenario(s, registry, ro);
    const agent::EnvironmentMetrics& env = report.env;
    if (!report.error.empty()) throw Error("bench scaling: " + std::to_string(agents) + " agents: " + report.error);
    if (report.interrupted) {
        throw Error("bench scaling: " + std::to_string(agents) + " agents: did not finish within the timeout");
    }

    std::vector<double> delays = log.take();
    std::uint64_t sent = 0;
    std::uint64_t received = 0;
    std::uint64_t deferred = 0;
    std::uint64_t rejected = 0;
    std::uint64_t expected = 0;  // deliveries the sent messages call for: a broadcast reaches every other agent
    for (const agent::AgentMetrics& m : report.agents) {
        if (!m.planner) continue;
        sent += m.planner->chat_sent;
        expected += m.planner->chat_sent * (hub && m.id == agent_id(0) ? static_cast<std::uint64_t>(agents - 1) : 1u);
        received += m.planner->chat_received;
        deferred += m.planner->chat_deferred;
        rejected += m.planner->chat_rejected;
    }
    std::uint64_t missed = 0;
    for (std::uint64_t x : env.missed_steps) missed += x;
    if (delays.empty())
        throw Error("bench scaling: " + std::to_string(agents) + " agents: no chat message was handed to a planner");
    json j{
        {"agents", agents},
        {"chat_mode", hub ? "hub" : "decentralised"},
        {"steps_per_s", env.steps_per_s},
        {"steps", env.steps},
        {"chat_p99_rounds", quantile(delays, 0.99)},
        {"chat_p50_rounds", quantile(delays, 0.5)},
        {"chat_max_rounds", *std::max_element(delays.begin(), delays.end())},
        {"chat_messages", delays.size()},
        {"chat_sent", sent},
        {"chat_handed_share", expected > 0 ? static_cast<double>(delays.size()) / static_cast<double>(expected) : 0.0},
        {"chat_received", received},
        {"chat_deferred", deferred},
        {"chat_rejected", rejected},
        {"missed_steps", missed},
        {"resends", env.resends}};
    return j;
}

}  // namespace

json run_scaling_bench(const ScalingBenchOptions& o, std::ostream* progress) {
    if (!(o.seconds > 0)) throw ConfigError("", 0, "--seconds", "must be positive");
    for (int a : o.agents) {
        if (a < 2 || a > 64)
            throw ConfigError("", 0, "--agents", "each count must be in 2..64, got " + std::to_string(a));
    }
    for (const std::string& m : o.chat_modes) {
        if (m != "decentralised" && m != "hub") {
            throw ConfigError("", 0, "--chat-mode", "expected decentralised or hub, got '" + m + "'");
        }
    }
    check_domains(o.domain_id, static_cast<int>(o.agents.size() * o.chat_modes.size()));
    const std::string vendor = resolve_vendor(o.vendor);
    ScratchDir dir("scaling");
    json rows = json::array();
    std::int32_t domain = o.domain_id;
    for (const std::string& mode : o.chat_modes) {
        for (int agents : o.agents) {
            const auto t0 = Clock::now();
            json row = run_row(o, vendor, domain++, agents, mode == "hub", dir);
            row["wall_s"] = std::chrono::duration<double>(Clock::now() - t0).count();
            if (progress != nullptr) {
                *progress << "bench scaling: " << agents << " agents " << mode << ": "
                          << fixed(row["steps_per_s"].get<double>(), 1) << " steps/s, chat p99 "
                          << fixed(row["chat_p99_rounds"].get<double>(), 2) << " rounds over "
                          << row["chat_messages"].get<std::size_t>() << " messages" << std::endl;
            }
            rows.push_back(std::move(row));
        }
    }
    json j;
    j["vendor"] = vendor;
    j["rows"] = rows;
    j["control_period_ms"] = static_cast<double>(o.control_period.count()) / 1e6;
    j["seconds"] = o.seconds;
    j["target_chat_p99_rounds"] = target_chat_p99_rounds;
    j["notes"] =
        json{{"setup",
              "point-world agents in this process, each its own participant, tiny learned controllers (seeded random "
              "weights) in one batched pass; lock-step with a shortest step of control_period_ms, horizon seconds / "
              "control period; a round is a control step"},
             {"chat",
              "the benchmark's planner sends one message on every advance (one per round at most): decentralised, each "
              "agent to the next of a ring; hub (chat mode centralised, replies on), the hub to @all and every spoke "
              "to the hub"},
             {"chat_p99_rounds",
              "99th percentile over every message handed to a receiving planner of (the step of the planner call that "
              "was handed it) - (the message's round, the sender's step when it spoke); the engine hands a planner the "
              "messages of rounds below its step, so 1 is the least possible"},
             {"chat_handed_share",
              "messages handed to a receiving planner / deliveries the sent messages call for (a broadcast counts once "
              "per other agent); below 1 by the messages of the last rounds, and by any message lost or expired"},
             {"steps_per_s", "environment steps/s, (N - 1) / (t_last - t_first)"}};
    return j;
}

std::string format_scaling_bench(const json& r) {
    std::vector<std::vector<std::string>> rows;
    for (const json& x : r["rows"]) {
        rows.push_back({std::to_string(x["agents"].get<int>()), x["chat_mode"].get<std::string>(),
                        fixed(x["steps_per_s"].get<double>(), 1), fixed(x["chat_p50_rounds"].get<double>(), 1),
                        fixed(x["chat_p99_rounds"].get<double>(), 2), fixed(x["chat_max_rounds"].get<double>(), 0),
                        std::to_string(x["chat_messages"].get<std::size_t>()),
                        fixed(x["chat_handed_share"].get<double>(), 3),
                        std::to_string(x["missed_steps"].get<std::uint64_t>())});
    }
    std::string out = "i2a bench scaling (" + r["vendor"].get<std::string>() + ", lock-step, shortest step " +
                      fixed(r["control_period_ms"].get<double>(), 1) +
                      " ms, target chat p99 <= " + fixed(r["target_chat_p99_rounds"].get<double>(), 0) +
                      " round at 32 agents)\n";
    out += text_table({"agents", "chat", "steps/s", "chat p50", "chat p99", "chat max", "messages", "handed", "missed"},
                      rows);
    return out;
}

}  // namespace i2a::bench
