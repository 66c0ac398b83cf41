#include "security_bench.hpp"

#include <algorithm>
#include <cstdio>
#include <thread>

#include "i2a/core/error.hpp"
#include "child_process.hpp"
#include "pingpong.hpp"

namespace i2a::bench {

namespace {

constexpr const char* ping_topic = "i2a/bench/secure_ping";
constexpr const char* pong_topic = "i2a/bench/secure_pong";

double median_us(std::vector<std::int64_t> ns) { return summarize(std::move(ns)).median_us; }

struct Path {
    mw::TransportConfig transport;
    PingPongOptions options;
    std::unique_ptr<ChildProcess> pong;
    std::unique_ptr<Pinger> ping;
    std::vector<std::int64_t> rtt;
    std::vector<double> block_medians;
};

}  // namespace

std::vector<std::string> security_bench_topics() { return {ping_topic, pong_topic}; }

nlohmann::json run_security_bench(const SecurityBenchOptions& o, std::ostream* progress) {
    nlohmann::json rows = nlohmann::json::array();
    const mw::QosProfile qos = pingpong_qos(o.payload_bytes);
    for (const SecurityBenchVendor& v : o.vendors) {
        Path off, on;
        for (Path* p : {&off, &on}) {
            const bool secured = p == &on;
            p->transport.vendor = v.vendor;
            p->transport.domain_id = o.domain_id + (secured ? 1 : 0);
            p->transport.participant_name = "i2a-bench-ping";
            p->options.domain_id = p->transport.domain_id;
            p->options.payload_bytes = o.payload_bytes;
            p->options.ping_topic = ping_topic;
            p->options.pong_topic = pong_topic;
            p->options.idle_timeout = std::chrono::milliseconds(60000);
            std::vector<std::string> argv{o.self_exe, "pong", "--vendor", v.vendor, "--domain",
                                          std::to_string(p->options.domain_id), "--size",
                                          std::to_string(o.payload_bytes), "--ping-topic", ping_topic,
                                          "--pong-topic", pong_topic, "--quiet"};
            if (secured) {
                p->transport.security = v.ping;
                argv.insert(argv.end(), {"--config", v.pong_config, "--identity", v.pong_identity});
            }
            p->pong = std::make_unique<ChildProcess>(argv);
            p->ping = make_i2a_pinger(p->transport, qos, p->options);
        }
        for (Path* p : {&off, &on}) {
            p->ping->handshake();
            for (int i = 0; i < o.warmup; ++i) (void)p->ping->round_trip();
        }
        const int blocks = std::max(1, o.count / std::max(1, o.block));
        for (int b = 0; b < blocks; ++b) {
            // off, on, on, off, ...: each path goes first as often as the other.
            Path* order[2] = {&off, &on};
            if (b % 2 == 1) std::swap(order[0], order[1]);
            for (Path* p : order) {
                std::vector<std::int64_t> block;
                for (int i = 0; i < 5; ++i) (void)p->ping->round_trip();  // after the switch of path
                for (int i = 0; i < o.block; ++i) block.push_back(p->ping->round_trip());
                p->block_medians.push_back(median_us(block));
                p->rtt.insert(p->rtt.end(), block.begin(), block.end());
            }
        }
        for (Path* p : {&off, &on}) {
            p->ping->finish();
            if (!p->pong->wait(std::chrono::seconds(10))) p->pong->terminate(std::chrono::seconds(1));
            p->ping.reset();
        }
        std::vector<double> ratios;
        for (std::size_t i = 0; i < off.block_medians.size(); ++i) {
            if (off.block_medians[i] > 0) ratios.push_back(on.block_medians[i] / off.block_medians[i]);
        }
        const RttSummary so = summarize(off.rtt), sn = summarize(on.rtt);
        nlohmann::json row = {{"vendor", v.vendor},
                              {"payload_bytes", o.payload_bytes},
                              {"off_median_us", so.median_us},
                              {"off_p99_us", so.p99_us},
                              {"on_median_us", sn.median_us},
                              {"on_p99_us", sn.p99_us},
                              {"ratio", quantile(ratios, 0.5)},
                              {"ratio_q1", quantile(ratios, 0.25)},
                              {"ratio_q3", quantile(ratios, 0.75)},
                              {"ratio_of_medians", so.median_us > 0 ? sn.median_us / so.median_us : 0.0},
                              {"round_trips", so.count}};
        if (progress != nullptr) *progress << "bench security: " << row.dump() << std::endl;
        rows.push_back(std::move(row));
    }
    return {{"rows", rows}, {"count", o.count}, {"block", o.block}, {"reference", "security off, same run"}};
}

std::string format_security_bench(const nlohmann::json& result) {
    std::string out = "vendor       bytes  off median us  on median us  on/off (block median, IQR)  off p99  on p99\n";
    for (const auto& r : result.at("rows")) {
        char line[256];
        std::snprintf(line, sizeof line, "%-11s %6zu %14.1f %13.1f %8.2f (%.2f..%.2f) %16.1f %7.1f\n",
                      r.at("vendor").get<std::string>().c_str(), r.at("payload_bytes").get<std::size_t>(),
                      r.at("off_median_us").get<double>(), r.at("on_median_us").get<double>(),
                      r.at("ratio").get<double>(), r.at("ratio_q1").get<double>(), r.at("ratio_q3").get<double>(),
                      r.at("off_p99_us").get<double>(), r.at("on_p99_us").get<double>());
        out += line;
    }
    return out;
}

}  // namespace i2a::bench
