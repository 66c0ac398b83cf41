#include "i2a/planner_gateway/commands.hpp"

#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/planner_gateway/factory.hpp"
#include "i2a/planner_gateway/gateway.hpp"

namespace i2a::planner {

namespace {

nlohmann::json stats_json(const LatencyStats& s) {
    return {{"count", s.count}, {"mean", s.mean}, {"p95", s.p95}, {"max", s.max}};
}

std::string summary(const GatewayMetrics& m) {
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
    return out;
}

// Collects what one thread writes and hands it to the shared stream whole, under the log's lock,
// on each flush: the human planner and the log lines share one terminal without interleaving.
class LockedLineBuf final : public std::streambuf {
public:
    LockedLineBuf(std::ostream& target, std::shared_ptr<std::mutex> mutex) : target_(target), mutex_(std::move(mutex)) {}

protected:
    int_type overflow(int_type c) override {
        if (c != traits_type::eof()) pending_.push_back(static_cast<char>(c));
        return c;
    }
    std::streamsize xsputn(const char* s, std::streamsize n) override {
        pending_.append(s, static_cast<std::size_t>(n));
        return n;
    }
    int sync() override {
        std::lock_guard<std::mutex> lock(*mutex_);
        target_ << pending_;
        target_.flush();
        pending_.clear();
        return 0;
    }

private:
    std::ostream& target_;
    std::shared_ptr<std::mutex> mutex_;
    std::string pending_;
};

}  // namespace

std::string metrics_json(const GatewayMetrics& m) {
    nlohmann::json failures = nlohmann::json::object();
    for (std::size_t i = 0; i < failure_kind_count; ++i) {
        failures[to_string(static_cast<FailureKind>(i))] = m.planner.failures[i];
    }
    const PlannerMetrics& p = m.planner;
    nlohmann::json j = {
        {"observations", m.observations},
        {"observations_ignored", m.observations_ignored},
        {"stop_events", m.stop_events},
        {"stale_stop_events", m.stale_stop_events},
        {"instructions_issued", m.instructions_issued},
        {"instructions_rejected", m.instructions_rejected},
        {"publish_failures", m.publish_failures},
        {"emits_without_instruction", m.emits_without_instruction},
        {"chat_received", m.chat_received},
        {"chat_dropped", m.chat_dropped},
        {"chat_sent", m.chat_sent},
        {"chat_rejected", m.chat_rejected},
        {"planner_exceptions", m.planner_exceptions},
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
          {"failures", failures}}},
    };
    return j.dump();
}

int run_planner_command(const PlannerCommandOptions& command, const std::atomic<bool>& stop, std::ostream& log) {
    const std::string& agent_id = command.agent_id;
    auto log_mutex = std::make_shared<std::mutex>();
    auto say = [&log, log_mutex](const std::string& line) {
        std::lock_guard<std::mutex> lock(*log_mutex);
        log << "[planner] " << line << std::endl;
    };
    try {
        mw::MiddlewareConfig mc = mw::load_middleware_config(command.scenario_path);
        mw::override_transport(mc, command.vendor, command.domain_id, command.scenario_path);
        const GatewayConfig gc = load_gateway_config(command.scenario_path, agent_id);
        mc.transport.participant_name = "i2a-planner-" + agent_id;
        mw::Participant participant(mc.transport);
        GatewayOptions options;
        options.log = say;
        // A human planner shares the terminal with the log; both go to `log`.
        LockedLineBuf human_buf(log, log_mutex);
        std::ostream human_out(&human_buf);
        Gateway gateway(participant, mc.qos, gc, make_planner(gc.planner, human_out), options);
        gateway.start();
        say(std::string(to_string(gc.planner.kind)) + " planner for agent '" + agent_id + "' on " +
            participant.vendor() + " domain " + std::to_string(participant.domain_id()) + ", instruction mode " +
            to_string(gc.planner.mode.kind) + ", chat " + to_string(gc.chat.mode));
        auto next_status = std::chrono::steady_clock::now() + std::chrono::seconds(30);
        while (!stop.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
            if (std::chrono::steady_clock::now() >= next_status) {
                say(summary(gateway.metrics()));
                next_status += std::chrono::seconds(30);
            }
        }
        gateway.stop();
        say("stopped: " + summary(gateway.metrics()));
        say("metrics " + metrics_json(gateway.metrics()));
        return 0;
    } catch (const ConfigError& e) {
        say(std::string("error: ") + e.what());
        return 2;
    } catch (const TransportError& e) {
        say(std::string("error: ") + e.what());
        return 3;
    } catch (const std::exception& e) {
        say(std::string("error: ") + e.what());
        return 1;
    }
}

}  // namespace i2a::planner
