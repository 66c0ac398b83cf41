#include "transport_bench.hpp"

#include <sched.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <sstream>

#include "child_process.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "pingpong.hpp"
#include "sched_stats.hpp"

namespace i2a::bench {

namespace {

using namespace std::chrono_literals;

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

std::string pair_name(const std::string& a, const std::string& b) { return a + "->" + b; }

double median_us(std::vector<std::int64_t> rtt_ns) { return summarize(std::move(rtt_ns)).median_us; }

// One path of a row: its pong process, its pinger here, what it measured.
struct Path {
    Path(bool is_raw, PingPongOptions o) : raw(is_raw), name(is_raw ? "raw" : "i2a"), options(std::move(o)) {}

    bool raw;
    const char* name;
    PingPongOptions options;
    std::unique_ptr<ChildProcess> pong;
    std::unique_ptr<Pinger> pinger;
    std::vector<std::int64_t> rtt;          // every timed round trip
    std::vector<double> block_medians_us;   // one per block
    std::uint64_t round_trips = 0;          // timed and per-block warm-up, while diagnostics count
    ThreadSched thread;                     // the ping thread, summed over this path's blocks
    std::uint64_t ping_run_ns = 0;          // this process, over this path's blocks
    std::uint64_t pong_run_ns = 0;          // the pong processes, during all blocks (both paths': it idles in the other's)

    void run_block(int warmup, int count) {
        const ThreadSched before = this_thread_sched();
        const std::uint64_t self_before = process_run_ns(::getpid());
        for (int i = 0; i < warmup; ++i) (void)pinger->round_trip();
        std::vector<std::int64_t> block;
        block.reserve(static_cast<std::size_t>(count));
        for (int i = 0; i < count; ++i) block.push_back(pinger->round_trip());
        const std::uint64_t self_after = process_run_ns(::getpid());
        const ThreadSched after = this_thread_sched();
        thread.voluntary_switches += after.voluntary_switches - before.voluntary_switches;
        thread.involuntary_switches += after.involuntary_switches - before.involuntary_switches;
        thread.migrations += after.migrations - before.migrations;
        thread.wait_ns += after.wait_ns - before.wait_ns;
        ping_run_ns += self_after - self_before;
        round_trips += static_cast<std::uint64_t>(warmup + count);
        block_medians_us.push_back(median_us(block));
        rtt.insert(rtt.end(), block.begin(), block.end());
    }

    nlohmann::json diagnostics() const {
        const double n = std::max<double>(1, static_cast<double>(round_trips));
        return {{"ping_cpu_us_per_rtt", static_cast<double>(ping_run_ns) / 1e3 / n},
                {"pong_cpu_us_per_rtt", static_cast<double>(pong_run_ns) / 1e3 / n},
                {"ping_thread_sleeps_per_rtt", static_cast<double>(thread.voluntary_switches) / n},
                {"ping_thread_preemptions_per_rtt", static_cast<double>(thread.involuntary_switches) / n},
                {"ping_thread_migrations_per_rtt", static_cast<double>(thread.migrations) / n},
                {"ping_thread_runqueue_us_per_rtt", static_cast<double>(thread.wait_ns) / 1e3 / n}};
    }
};

PingPongOptions path_options(const TransportBenchOptions& options, std::size_t size, const std::string& suffix) {
    PingPongOptions o;
    o.domain_id = options.domain_id;
    o.payload_bytes = size;
    o.warmup = options.warmup;
    o.ping_topic += suffix;
    o.pong_topic += suffix;
    return o;
}

// The calling thread's CPU set; what threads and processes it starts afterwards inherit.
class Placement {
public:
    explicit Placement(bool pin) {
        cpu_set_t all;
        CPU_ZERO(&all);
        if (!pin || sched_getaffinity(0, sizeof all, &all) != 0 || CPU_COUNT(&all) < 2) return;
        original_ = all;
        int found = 0;
        for (int cpu = 0; cpu < CPU_SETSIZE && found < 2; ++cpu) {
            if (!CPU_ISSET(cpu, &all)) continue;
            (found == 0 ? ping_ : pong_) = cpu;
            ++found;
        }
        active_ = true;
    }
    ~Placement() {
        if (active_) (void)sched_setaffinity(0, sizeof original_, &original_);
    }
    Placement(const Placement&) = delete;
    Placement& operator=(const Placement&) = delete;

    void for_pongs() const { set(pong_); }
    void for_ping() const { set(ping_); }
    bool active() const noexcept { return active_; }
    int ping_cpu() const noexcept { return ping_; }
    int pong_cpu() const noexcept { return pong_; }

private:
    void set(int cpu) const {
        if (!active_) return;
        cpu_set_t one;
        CPU_ZERO(&one);
        CPU_SET(cpu, &one);
        (void)sched_setaffinity(0, sizeof one, &one);
    }

    bool active_ = false;
    cpu_set_t original_{};
    int ping_ = 0;
    int pong_ = 1;
};

// One round of a row: fresh pong processes and pingers, `blocks` blocks per path. Appends to `paths`'
// measurements (which keep their pongs and pingers only for the round).
void run_round(const TransportBenchOptions& options, const std::string& ping_vendor, const std::string& pong_vendor,
               std::vector<Path>& paths, int blocks) {
    const Placement placement(options.pin);
    placement.for_pongs();  // the children inherit it
    for (Path& p : paths) {
        p.pong = std::make_unique<ChildProcess>(pong_argv(options.self_exe, p.raw, pong_vendor, p.options));
    }
    placement.for_ping();  // this thread, and every vendor thread the pingers start
    // i2a first: on Cyclone the raw participant then joins the domain i2a created in this process,
    // so both paths share its configuration and its receive threads.
    mw::TransportConfig t;
    t.vendor = ping_vendor;
    t.domain_id = options.domain_id;
    t.participant_name = "i2a-bench-ping";
    paths[0].pinger = make_i2a_pinger(t, pingpong_qos(paths[0].options.payload_bytes), paths[0].options);
    if (paths.size() > 1) paths[1].pinger = make_raw_pinger(ping_vendor, paths[1].options);
    std::vector<std::uint64_t> pong_start(paths.size());
    for (std::size_t i = 0; i < paths.size(); ++i) {
        Path& p = paths[i];
        try {
            p.pinger->handshake();
            for (int k = 0; k < options.warmup; ++k) (void)p.pinger->round_trip();
        } catch (const Error& e) {
            throw Error(std::string(p.name) + ": " + e.what());
        }
        pong_start[i] = process_run_ns(p.pong->pid());
    }
    const int block = std::max(1, options.block);
    for (int b = 0; b < blocks; ++b) {
        // i2a, raw, raw, i2a, ...: a linear drift within a pair of blocks cancels over two pairs.
        for (std::size_t k = 0; k < paths.size(); ++k) {
            Path& p = paths[b % 2 == 0 ? k : paths.size() - 1 - k];
            try {
                p.run_block(options.block_warmup, block);
            } catch (const Error& e) {
                throw Error(std::string(p.name) + ": " + e.what());
            }
        }
    }
    for (std::size_t i = 0; i < paths.size(); ++i) paths[i].pong_run_ns += process_run_ns(paths[i].pong->pid()) - pong_start[i];
    // Last made, first gone: the raw Cyclone participant lives in the domain i2a's made.
    for (std::size_t i = paths.size(); i-- > 0;) {
        paths[i].pinger->finish();
        paths[i].pinger.reset();
    }
    for (Path& p : paths) {
        if (!p.pong->wait(10s)) p.pong->terminate(1s);
        p.pong.reset();
    }
}

// The ratios of neighbouring blocks' medians, i2a over raw, from block `from` on.
std::vector<double> block_ratios(const std::vector<Path>& paths, std::size_t from) {
    std::vector<double> ratios;
    for (std::size_t b = from; b < paths[0].block_medians_us.size(); ++b) {
        const double raw_us = paths[1].block_medians_us[b];
        if (raw_us > 0) ratios.push_back(paths[0].block_medians_us[b] / raw_us);
    }
    return ratios;
}

nlohmann::json run_row(const TransportBenchOptions& options, const std::string& ping_vendor,
                       const std::string& pong_vendor, std::size_t size, bool with_raw, int serial) {
    const int rounds = std::max(1, options.rounds);
    const int blocks = std::max(1, options.count / (std::max(1, options.block) * rounds));
    std::vector<Path> paths;
    paths.emplace_back(false, PingPongOptions{});
    if (with_raw) paths.emplace_back(true, PingPongOptions{});
    std::vector<double> round_ratios;
    for (int r = 0; r < rounds; ++r) {
        // Topics of their own per round, so that nothing of an earlier round's processes is heard.
        const std::string suffix = "/" + std::to_string(::getpid()) + "/" + std::to_string(serial) + "/" + std::to_string(r);
        for (Path& p : paths) p.options = path_options(options, size, suffix + "/" + p.name);
        const std::size_t first_block = paths[0].block_medians_us.size();
        run_round(options, ping_vendor, pong_vendor, paths, blocks);
        if (with_raw) round_ratios.push_back(quantile(block_ratios(paths, first_block), 0.5));
    }

    const RttSummary a = summarize(paths[0].rtt);
    nlohmann::json row{{"writer_vendor", ping_vendor}, {"reader_vendor", pong_vendor},
                       {"size_bytes", size},          {"count", a.count},
                       {"i2a_median_us", a.median_us}, {"i2a_p99_us", a.p99_us},
                       {"i2a_mean_us", a.mean_us}};
    nlohmann::json diagnostics{{"i2a", paths[0].diagnostics()}};
    if (with_raw) {
        const RttSummary raw = summarize(paths[1].rtt);
        const std::vector<double> ratios = block_ratios(paths, 0);
        row["raw_median_us"] = raw.median_us;
        row["raw_p99_us"] = raw.p99_us;
        row["raw_mean_us"] = raw.mean_us;
        row["ratio"] = quantile(ratios, 0.5);
        row["ratio_q1"] = quantile(ratios, 0.25);
        row["ratio_q3"] = quantile(ratios, 0.75);
        row["ratio_iqr"] = quantile(ratios, 0.75) - quantile(ratios, 0.25);
        row["blocks"] = ratios.size();
        row["round_ratios"] = round_ratios;
        row["ratio_of_medians"] = raw.median_us > 0 ? nlohmann::json(a.median_us / raw.median_us) : nlohmann::json(nullptr);
        diagnostics["raw"] = paths[1].diagnostics();
    } else {
        for (const char* key : {"raw_median_us", "raw_p99_us", "raw_mean_us", "ratio", "ratio_q1", "ratio_q3",
                                "ratio_iqr", "ratio_of_medians"}) {
            row[key] = nullptr;
        }
        row["blocks"] = paths[0].block_medians_us.size();
        row["round_ratios"] = nlohmann::json::array();
    }
    row["diagnostics"] = diagnostics;
    return row;
}

}  // namespace

std::unique_ptr<Pinger> make_raw_pinger([[maybe_unused]] const std::string& vendor,
                                        [[maybe_unused]] const PingPongOptions& o) {
#ifdef I2A_BENCH_RAW_FASTDDS
    if (vendor == "fastdds") return make_raw_fastdds_pinger(o);
#endif
#ifdef I2A_BENCH_RAW_CYCLONEDDS
    if (vendor == "cyclonedds") return make_raw_cyclonedds_pinger(o);
#endif
    throw Error("no raw reference for vendor '" + vendor + "' in this build");
}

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
    nlohmann::json rows = nlohmann::json::array();
    int serial = 0;
    for (const auto& [ping_vendor, pong_vendor] : pairs) {
        const bool raw = has_raw_reference(ping_vendor) && has_raw_reference(pong_vendor);
        for (const std::size_t size : options.sizes) {
            nlohmann::json row;
            try {
                row = run_row(options, ping_vendor, pong_vendor, size, raw, serial++);
            } catch (const Error& e) {
                throw Error(pair_name(ping_vendor, pong_vendor) + " " + std::to_string(size) + " B: " + e.what());
            }
            if (progress) *progress << format_transport_bench({{"rows", {row}}}) << std::flush;
            rows.push_back(std::move(row));
        }
    }
    return {{"rows", rows},
            {"count", options.count},
            {"block", options.block},
            {"block_warmup", options.block_warmup},
            {"rounds", options.rounds},
            {"pinned", options.pin ? "ping process on one CPU, both pong processes on another" : "no"},
            {"warmup", options.warmup},
            {"qos", "reliable, volatile, keep-last 1"},
            {"ping_side", "writer_vendor"},
            {"rtt", "round trip, microseconds"},
            {"ratio", "median over block pairs of (i2a block median / raw block median); q1, q3 their quartiles"}};
}

namespace {

// ", rounds 0.98 1.01 0.99" from a row's per-round ratios (empty without them).
std::string rounds_text(const nlohmann::json& row) {
    if (!row.contains("round_ratios") || row.at("round_ratios").empty()) return "";
    std::string out = ", rounds";
    char buf[16];
    for (const auto& r : row.at("round_ratios")) {
        std::snprintf(buf, sizeof buf, " %.3f", r.get<double>());
        out += buf;
    }
    return out;
}

}  // namespace

std::string format_transport_bench(const nlohmann::json& result) {
    std::ostringstream out;
    const auto num = [](const nlohmann::json& v, const char* format) {
        if (v.is_null()) return std::string("-");
        char buf[32];
        std::snprintf(buf, sizeof buf, format, v.get<double>());
        return std::string(buf);
    };
    char line[320];
    for (const auto& row : result.at("rows")) {
        std::snprintf(line, sizeof line,
                      "%-24s %7zu B   i2a %8s / %8s us   raw %8s / %8s us   ratio %s [%s, %s] over %zu blocks%s\n",
                      pair_name(row.at("writer_vendor"), row.at("reader_vendor")).c_str(),
                      row.at("size_bytes").get<std::size_t>(), num(row.at("i2a_median_us"), "%.1f").c_str(),
                      num(row.at("i2a_p99_us"), "%.1f").c_str(), num(row.at("raw_median_us"), "%.1f").c_str(),
                      num(row.at("raw_p99_us"), "%.1f").c_str(), num(row.at("ratio"), "%.3f").c_str(),
                      num(row.at("ratio_q1"), "%.3f").c_str(), num(row.at("ratio_q3"), "%.3f").c_str(),
                      row.at("blocks").get<std::size_t>(), rounds_text(row).c_str());
        out << line;
    }
    return out.str();
}

}  // namespace i2a::bench
