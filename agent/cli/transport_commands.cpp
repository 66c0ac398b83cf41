// ping, pong, echo, bench transport and the raw-pong helper the benchmark starts.
#include <chrono>
#include <iostream>
#include <limits>
#include <thread>

#include "child_process.hpp"
#include "commands.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/participant.hpp"
#include "json_messages.hpp"
#include "pingpong.hpp"
#include "transport_bench.hpp"

namespace i2a::cli {

namespace {

using namespace std::chrono_literals;

// CLI11 validator for byte counts such as 64, 12KiB, 150KiB, 4MiB.
std::size_t parse_size(const std::string& text) {
    std::size_t pos = 0;
    unsigned long long v = 0;
    try {
        v = std::stoull(text, &pos);
    } catch (const std::exception&) {
        throw CLI::ValidationError("--size", "expected a byte count such as 64, 12KiB or 150KiB, got '" + text + "'");
    }
    const std::string unit = text.substr(pos);
    if (unit.empty() || unit == "B") return v;
    if (unit == "KiB") return v << 10;
    if (unit == "MiB") return v << 20;
    throw CLI::ValidationError("--size", "unknown unit '" + unit + "' (use B, KiB or MiB)");
}

struct PingFlags {
    TransportFlags transport;
    std::string size = "64";
    int count = 2000;
    int warmup = 100;
    bool json = false;
    bool quiet = false;
    double timeout_s = 15;
    bench::PingPongOptions topics;
};

void add_pingpong_flags(CLI::App& cmd, PingFlags& f, bool ping) {
    f.transport.add_to(cmd);
    cmd.add_option("--size", f.size, "Payload bytes per sample (64, 12KiB, 150KiB, ...)")->capture_default_str();
    cmd.add_option("--ping-topic", f.topics.ping_topic, "Topic ping writes and pong reads")->capture_default_str();
    cmd.add_option("--pong-topic", f.topics.pong_topic, "Topic pong writes and ping reads")->capture_default_str();
    cmd.add_flag("--quiet", f.quiet, "Print nothing but errors");
    if (ping) {
        cmd.add_option("--count", f.count, "Timed round trips")->check(CLI::Range(1, 10000000))->capture_default_str();
        cmd.add_option("--warmup", f.warmup, "Untimed round trips first")->check(CLI::Range(0, 1000000))
            ->capture_default_str();
        cmd.add_option("--timeout", f.timeout_s, "Seconds to wait for a pong to answer")->check(CLI::PositiveNumber)
            ->capture_default_str();
        cmd.add_flag("--json", f.json, "Print the result as one JSON object");
    } else {
        cmd.add_option("--timeout", f.timeout_s, "Exit after this many seconds without a ping")
            ->check(CLI::PositiveNumber)->capture_default_str();
    }
}

bench::PingPongOptions pingpong_options(const PingFlags& f, const mw::TransportConfig& t) {
    bench::PingPongOptions o = f.topics;
    o.domain_id = t.domain_id;
    o.payload_bytes = parse_size(f.size);
    o.count = f.count;
    o.warmup = f.warmup;
    const auto timeout = std::chrono::milliseconds(static_cast<long long>(f.timeout_s * 1000));
    o.match_timeout = timeout;
    o.idle_timeout = timeout;
    return o;
}

// The ping-pong profile: the pingpong defaults, with the size limit of the scenario's default
// profile so that an oversized --size is refused as any oversized sample would be.
mw::QosProfile cli_pingpong_qos(const mw::MiddlewareConfig& config) {
    mw::QosProfile q = bench::pingpong_qos(0);
    q.max_sample_bytes = config.qos.profile("default").max_sample_bytes;
    return q;
}

int run_ping(const PingFlags& f) {
    const mw::MiddlewareConfig config = f.transport.resolve();
    const bench::PingPongOptions o = pingpong_options(f, config.transport);
    const bench::RttSummary s = bench::summarize(bench::i2a_ping(config.transport, cli_pingpong_qos(config), o));
    if (f.json) {
        std::cout << nlohmann::json{{"vendor", config.transport.vendor}, {"domain", config.transport.domain_id},
                                    {"size_bytes", o.payload_bytes},     {"count", s.count},
                                    {"median_us", s.median_us},          {"p99_us", s.p99_us},
                                    {"mean_us", s.mean_us},              {"min_us", s.min_us},
                                    {"max_us", s.max_us}}
                         .dump()
                  << std::endl;
    } else if (!f.quiet) {
        std::cout << config.transport.vendor << " ping, " << o.payload_bytes << " B, " << s.count
                  << " round trips: median " << s.median_us << " us, p99 " << s.p99_us << " us, mean " << s.mean_us
                  << " us" << std::endl;
    }
    return 0;
}

int run_pong(const PingFlags& f) {
    const mw::MiddlewareConfig config = f.transport.resolve();
    const bench::PingPongOptions o = pingpong_options(f, config.transport);
    if (!f.quiet) {
        std::cerr << config.transport.vendor << " pong on domain " << config.transport.domain_id << ", '"
                  << o.ping_topic << "' -> '" << o.pong_topic << "'" << std::endl;
    }
    const std::uint64_t n = bench::i2a_pong(config.transport, cli_pingpong_qos(config), o);
    if (!f.quiet) std::cerr << "pong: echoed " << n << " samples" << std::endl;
    return 0;
}

struct EchoFlags {
    TransportFlags transport;
    std::string topic;
    std::vector<std::string> partitions;
    long long count = 0;
    double timeout_s = 0;
    bool with_data = false;
};

template <class T>
int echo_topic(const EchoFlags& f, const mw::MiddlewareConfig& config, const std::string& topic) {
    mw::QosProfile qos = config.qos.for_topic(mw::message_traits<T>::kind);
    if (!f.partitions.empty()) qos.partitions = f.partitions;
    mw::Participant participant(config.transport);
    auto reader = participant.create_reader<T>(qos, topic);
    const auto deadline = f.timeout_s > 0 ? std::chrono::steady_clock::now() +
                                                std::chrono::milliseconds(static_cast<long long>(f.timeout_s * 1000))
                                          : std::chrono::steady_clock::time_point::max();
    long long printed = 0;
    T sample;
    while (!stop_requested().load() && std::chrono::steady_clock::now() < deadline) {
        if (!reader.wait_for_data(100ms)) continue;
        while (reader.take_one(sample)) {
            if constexpr (std::is_same_v<T, msg::Observation>) {
                std::cout << to_json(sample, f.with_data).dump() << "\n";
            } else {
                std::cout << to_json(sample).dump() << "\n";
            }
            std::cout.flush();
            if (f.count > 0 && ++printed >= f.count) return 0;
        }
    }
    return f.count > 0 && printed < f.count ? 2 : 0;
}

int run_echo(const EchoFlags& f) {
    const mw::MiddlewareConfig config = f.transport.resolve();
    std::string name = f.topic;
    if (name.rfind("i2a/", 0) == 0) name = name.substr(4);
    const std::string topic = "i2a/" + name;
    if (name == "observation") return echo_topic<msg::Observation>(f, config, topic);
    if (name == "action") return echo_topic<msg::Action>(f, config, topic);
    if (name == "instruction") return echo_topic<msg::Instruction>(f, config, topic);
    if (name == "stop_event") return echo_topic<msg::StopEvent>(f, config, topic);
    if (name == "chat") return echo_topic<msg::ChatMessage>(f, config, topic);
    if (name == "status") return echo_topic<msg::AgentStatus>(f, config, topic);
    throw ConfigError("", 0, "topic",
                      "unknown i2a topic '" + f.topic +
                          "' (expected observation, action, instruction, stop_event, chat or status)");
}

struct BenchTransportFlags {
    bool json = false;
    int count = 2000;
    int block = 100;
    int domain = 91;
    std::vector<std::string> sizes;
    std::vector<std::string> pairs;
};

std::pair<std::string, std::string> parse_pair(const std::string& text) {
    const auto arrow = text.find(':');
    if (arrow == std::string::npos) {
        throw ConfigError("", 0, "--pair", "expected PING_VENDOR:PONG_VENDOR, e.g. fastdds:cyclonedds, got '" + text + "'");
    }
    std::pair<std::string, std::string> p{text.substr(0, arrow), text.substr(arrow + 1)};
    (void)mw::qos_check_for(p.first, "--pair");
    (void)mw::qos_check_for(p.second, "--pair");
    return p;
}

int run_bench_transport(const BenchTransportFlags& f) {
    bench::TransportBenchOptions o;
    o.self_exe = bench::self_executable();
    o.count = f.count;
    o.block = f.block;
    o.domain_id = f.domain;
    if (!f.sizes.empty()) {
        o.sizes.clear();
        for (const auto& s : f.sizes) o.sizes.push_back(parse_size(s));
    }
    for (const auto& p : f.pairs) o.pairs.push_back(parse_pair(p));
    const nlohmann::json result = bench::run_transport_bench(o, f.json ? &std::cerr : &std::cout);
    if (f.json) std::cout << result.dump(2) << std::endl;
    return 0;
}

struct RawPongFlags {
    std::string vendor;
    int domain = 0;
    std::string size = "64";
    bool quiet = false;
    bench::PingPongOptions topics;
};

int run_raw_pong(const RawPongFlags& f) {
    bench::PingPongOptions o = f.topics;
    o.domain_id = f.domain;
    o.payload_bytes = parse_size(f.size);
#ifdef I2A_BENCH_RAW_FASTDDS
    if (f.vendor == "fastdds") return bench::raw_fastdds_pong(o) > 0 ? 0 : 2;
#endif
#ifdef I2A_BENCH_RAW_CYCLONEDDS
    if (f.vendor == "cyclonedds") return bench::raw_cyclonedds_pong(o) > 0 ? 0 : 2;
#endif
    throw ConfigError("", 0, "--vendor", "no raw reference for vendor '" + f.vendor + "' in this build");
}

}  // namespace

void TransportFlags::add_to(CLI::App& cmd) {
    cmd.add_option("--config", config, "Scenario YAML (its transport: and qos: sections)")->check(CLI::ExistingFile);
    cmd.add_option("--vendor", vendor, "DDS vendor: one of the compiled-in backends (overrides the file)");
    cmd.add_option("--domain", domain, "DDS domain id, 0..232 (overrides the file)")
        ->check(CLI::Range(0, mw::max_domain_id));
    cmd.add_option("--identity", identity,
                   "With DDS Security: this participant of the file's security: section (default: unsecured)");
}

mw::MiddlewareConfig TransportFlags::resolve() const {
    mw::MiddlewareConfig out;
    if (!config.empty()) out = mw::load_middleware_config(config);
    mw::override_transport(out, vendor, domain, config);
    if (!identity.empty()) {
        if (!out.security.enabled()) throw ConfigError(config, 0, "--identity", "needs --config with a security: section");
        out.transport.security = out.security.for_participant(identity);
    }
    return out;
}

void add_transport_commands(CLI::App& app, CLI::App& bench, Action& action) {
    static PingFlags ping;
    CLI::App* ping_cmd = app.add_subcommand("ping", "Measure round-trip latency against an `i2a pong` (any vendor)");
    add_pingpong_flags(*ping_cmd, ping, true);
    ping_cmd->callback([&action] { action = [] { return run_ping(ping); }; });

    static PingFlags pong;
    CLI::App* pong_cmd = app.add_subcommand("pong", "Echo pings back until the ping side finishes");
    add_pingpong_flags(*pong_cmd, pong, false);
    pong_cmd->callback([&action] { action = [] { return run_pong(pong); }; });

    static EchoFlags echo;
    CLI::App* echo_cmd = app.add_subcommand("echo", "Print the samples of an i2a topic as JSON lines");
    echo.transport.add_to(*echo_cmd);
    echo_cmd->add_option("topic", echo.topic, "observation, action, instruction, stop_event, chat or status")
        ->required();
    echo_cmd->add_option("--partition", echo.partitions, "Partition(s) to read from (wildcards allowed)");
    echo_cmd->add_option("--count", echo.count, "Exit after this many samples (exit code 2 if fewer came)");
    echo_cmd->add_option("--timeout", echo.timeout_s, "Exit after this many seconds");
    echo_cmd->add_flag("--with-data", echo.with_data, "Include image bytes as base64");
    echo_cmd->callback([&action] { action = [] { return run_echo(echo); }; });

    static BenchTransportFlags bt;
    CLI::App* bt_cmd = bench.add_subcommand(
        "transport", "RTT through i2a and through each vendor's raw API, every vendor pairing, 64 B / 64x64 / 224x224 RGB");
    bt_cmd->add_flag("--json", bt.json, "Print the result as JSON (progress goes to stderr)");
    bt_cmd->add_option("--count", bt.count, "Timed round trips per row and side")->check(CLI::Range(10, 1000000))
        ->capture_default_str();
    bt_cmd->add_option("--block", bt.block, "Timed round trips per block (i2a and raw blocks alternate)")
        ->check(CLI::Range(10, 100000))->capture_default_str();
    bt_cmd->add_option("--domain", bt.domain, "DDS domain id")->check(CLI::Range(0, mw::max_domain_id))
        ->capture_default_str();
    bt_cmd->add_option("--size", bt.sizes, "Payload sizes (default 64, 12288 = 64x64 RGB, 150528 = 224x224 RGB)");
    bt_cmd->add_option("--pair", bt.pairs, "PING_VENDOR:PONG_VENDOR rows (default: every pairing)");
    bt_cmd->callback([&action] { action = [] { return run_bench_transport(bt); }; });

    static RawPongFlags rp;
    CLI::App* rp_cmd = bench.add_subcommand("raw-pong", "The raw-vendor pong the transport benchmark starts");
    rp_cmd->group("");  // internal: hidden from --help
    rp_cmd->add_option("--vendor", rp.vendor)->required();
    rp_cmd->add_option("--domain", rp.domain)->check(CLI::Range(0, mw::max_domain_id));
    rp_cmd->add_option("--size", rp.size);
    rp_cmd->add_option("--ping-topic", rp.topics.ping_topic);
    rp_cmd->add_option("--pong-topic", rp.topics.pong_topic);
    rp_cmd->add_flag("--quiet", rp.quiet);
    rp_cmd->callback([&action] { action = [] { return run_raw_pong(rp); }; });
}

}  // namespace i2a::cli
