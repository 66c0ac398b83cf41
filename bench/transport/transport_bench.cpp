#include "transport_bench.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include "child_process.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "pingpong.hpp"

namespace i2a::bench {

namespace {

using namespace std::chrono_literals;

std::vector<std::int64_t> raw_ping([[maybe_unused]] const std::string& vendor,
                                   [[maybe_unused]] const PingPongOptions& o) {
#ifdef I2A_BENCH_RAW_FASTDDS
    if (vendor == "fastdds") return raw_fastdds_ping(o);
#endif
#ifdef I2A_BENCH_RAW_CYCLONEDDS
    if (vendor == "cyclonedds") return raw_cyclonedds_ping(o);
#endif
    throw Error("no raw reference for vendor '" + vendor + "' in this build");
}

std::vector<std::string> pong_argv(const std::string& exe, bool raw, const std::string& vendor,
                                   const PingPongOptions& o) {
    std::vector<std::string> argv{exe};
    if (raw) {
        argv.insert(argv.end(), {"bench", "raw-pong"});
    } else {
        argv.emplace_back("pong");
    }
    argv.insert(argv.end(), {"--vendor", vendor, "--domain", std::to_string(o.domain_id), "--size",
                             std::to_string(o.payload_bytes), "--ping-topic", o.ping_topic, "--pong-topic",
                             o.pong_topic, "--quiet"});
    return argv;
}

// One session: a pong child of `pong_vendor`, and the ping here. Returns the RTTs.
std::vector<std::int64_t> session(const TransportBenchOptions& options, bool raw, const std::string& ping_vendor,
                                  const std::string& pong_vendor, std::size_t size, int count, int serial) {
    PingPongOptions o;
    o.domain_id = options.domain_id;
    o.payload_bytes = size;
    o.count = count;
    o.warmup = options.warmup;
    const std::string suffix = "/" + std::to_string(::getpid()) + "/" + std::to_string(serial);
    o.ping_topic += suffix;
    o.pong_topic += suffix;

    ChildProcess pong(pong_argv(options.self_exe, raw, pong_vendor, o));
    std::vector<std::int64_t> rtt;
    if (raw) {
        rtt = raw_ping(ping_vendor, o);
    } else {
        mw::TransportConfig t;
        t.vendor = ping_vendor;
        t.domain_id = options.domain_id;
        t.participant_name = "i2a-bench-ping";
        rtt = i2a_ping(t, pingpong_qos(size), o);
    }
    const auto code = pong.wait(10s);
    if (!code) pong.terminate(1s);
    return rtt;
}

std::string pair_name(const std::string& a, const std::string& b) { return a + "->" + b; }

}  // namespace

bool has_raw_reference([[maybe_unused]] const std::string& vendor) {
#ifdef I2A_BENCH_RAW_FASTDDS
    if (vendor == "fastdds") return true;
#endif
#ifdef I2A_BENCH_RAW_CYCLONEDDS
    if (vendor == "cyclonedds") return true;
#endif
    return false;
}

nlohmann::json run_transport_bench(const TransportBenchOptions& options, std::ostream* progress) {
    auto pairs = options.pairs;
    if (pairs.empty()) {
        const auto vendors = mw::compiled_vendors();
        for (const auto& a : vendors) pairs.emplace_back(a, a);  // same-vendor rows first
        for (const auto& a : vendors) {
            for (const auto& b : vendors) {
                if (a != b) pairs.emplace_back(a, b);
            }
        }
    }
    const int rounds = std::max(1, options.rounds);
    const int per_round = std::max(1, options.count / rounds);

    nlohmann::json rows = nlohmann::json::array();
    int serial = 0;
    for (const auto& [ping_vendor, pong_vendor] : pairs) {
        const bool raw = has_raw_reference(ping_vendor) && has_raw_reference(pong_vendor);
        for (const std::size_t size : options.sizes) {
            std::vector<std::int64_t> i2a_rtt;
            std::vector<std::int64_t> raw_rtt;
            for (int r = 0; r < rounds; ++r) {
                // Alternate which side goes first so slow drift on a shared machine cancels out.
                for (int k = 0; k < 2; ++k) {
                    const bool do_raw = (k == 0) == (r % 2 == 1);
                    if (do_raw && !raw) continue;
                    try {
                        auto rtt = session(options, do_raw, ping_vendor, pong_vendor, size, per_round, serial++);
                        auto& into = do_raw ? raw_rtt : i2a_rtt;
                        into.insert(into.end(), rtt.begin(), rtt.end());
                    } catch (const Error& e) {
                        throw Error(std::string(do_raw ? "raw" : "i2a") + " " + pair_name(ping_vendor, pong_vendor) +
                                    " " + std::to_string(size) + " B: " + e.what());
                    }
                }
            }
            const RttSummary a = summarize(i2a_rtt);
            nlohmann::json row{{"writer_vendor", ping_vendor}, {"reader_vendor", pong_vendor},
                               {"size_bytes", size},          {"count", a.count},
                               {"i2a_median_us", a.median_us}, {"i2a_p99_us", a.p99_us},
                               {"i2a_mean_us", a.mean_us}};
            if (raw) {
                const RttSummary b = summarize(raw_rtt);
                row["raw_median_us"] = b.median_us;
                row["raw_p99_us"] = b.p99_us;
                row["raw_mean_us"] = b.mean_us;
                row["ratio"] = b.median_us > 0 ? nlohmann::json(a.median_us / b.median_us) : nlohmann::json(nullptr);
            } else {
                row["raw_median_us"] = nullptr;
                row["raw_p99_us"] = nullptr;
                row["raw_mean_us"] = nullptr;
                row["ratio"] = nullptr;
            }
            if (progress) *progress << format_transport_bench({{"rows", {row}}}) << std::flush;
            rows.push_back(std::move(row));
        }
    }
    return {{"rows", rows},
            {"count", options.count},
            {"rounds", rounds},
            {"warmup", options.warmup},
            {"qos", "reliable, volatile, keep-last 1"},
            {"ping_side", "writer_vendor"},
            {"rtt", "round trip, microseconds"}};
}

std::string format_transport_bench(const nlohmann::json& result) {
    std::ostringstream out;
    const auto num = [](const nlohmann::json& v, const char* format) {
        if (v.is_null()) return std::string("-");
        char buf[32];
        std::snprintf(buf, sizeof buf, format, v.get<double>());
        return std::string(buf);
    };
    char line[256];
    for (const auto& row : result.at("rows")) {
        std::snprintf(line, sizeof line, "%-24s %7zu B   i2a %8s / %8s us   raw %8s / %8s us   ratio %s\n",
                      pair_name(row.at("writer_vendor"), row.at("reader_vendor")).c_str(),
                      row.at("size_bytes").get<std::size_t>(), num(row.at("i2a_median_us"), "%.1f").c_str(),
                      num(row.at("i2a_p99_us"), "%.1f").c_str(), num(row.at("raw_median_us"), "%.1f").c_str(),
                      num(row.at("raw_p99_us"), "%.1f").c_str(), num(row.at("ratio"), "%.3f").c_str());
        out << line;
    }
    return out.str();
}

}  // namespace i2a::bench
