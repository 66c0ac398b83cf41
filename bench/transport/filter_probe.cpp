// i2a_filter_probe — what a planner gateway serving one agent pays in CPU when several agents
// publish large observations on the one observation topic, with and without ReaderOptions::keys.
//
// Per vendor, three set-ups, each run `--repeats` times in turn (the median is printed):
//   filter: N agents publish; the gateway's reader keeps agent_0 only (ReaderOptions::keys);
//   all:    N agents publish; the gateway takes (deserialises) every sample and keeps agent_0's;
//   alone:  only agent_0 publishes; the gateway takes everything — the floor, what a set-up where
//           only one's own observations reach the gateway (a partition per agent) would cost.
// Publisher and gateway are processes of their own (this program, --role); the gateway measures its
// own CPU time (getrusage) over a steady window and reports it per second of wall time.
#include <sys/resource.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <thread>
#include <unistd.h>

#include "child_process.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/participant.hpp"
#include "pingpong.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace mw = i2a::mw;
namespace msg = i2a::msg;

struct Options {
    std::string role = "drive";  // drive | publish | gateway
    std::string vendor;
    std::string mode = "filter";
    int agents = 8;
    double rate_hz = 30;
    double seconds = 8;
    double warmup_s = 2;
    std::size_t size = 224 * 224 * 3;
    int domain = 93;
    int repeats = 3;
    std::string topic = "i2a/probe/observation";
};

mw::QosProfile qos(std::size_t size) {
    mw::QosProfile q = mw::default_qos(mw::MessageKind::Observation);  // reliable, keep-last 1 per agent
    q.max_sample_bytes = std::max<std::uint64_t>(q.max_sample_bytes, size + 4096);
    return q;
}

mw::TransportConfig transport(const Options& o) {
    mw::TransportConfig t;
    t.vendor = o.vendor;
    t.domain_id = o.domain;
    return t;
}

double cpu_seconds() {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
}

// Every agent's observation at `rate_hz`, until `seconds` passed.
int publish(const Options& o) {
    mw::Participant p(transport(o));
    auto writer = p.create_writer<msg::Observation>(qos(o.size), o.topic);
    std::vector<msg::Observation> frames(static_cast<std::size_t>(o.agents));
    for (int a = 0; a < o.agents; ++a) {
        frames[static_cast<std::size_t>(a)].agent_id = "agent_" + std::to_string(a);
        frames[static_cast<std::size_t>(a)].image_encoding = msg::ImageEncoding::Rgb8;
        frames[static_cast<std::size_t>(a)].image_data.assign(o.size, static_cast<std::uint8_t>(a));
    }
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / o.rate_hz));
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
    auto next = Clock::now();
    for (std::uint64_t step = 1; Clock::now() < end; ++step) {
        for (auto& f : frames) {
            f.step = step;
            if (!writer.write(f)) std::cerr << "filter_probe: write refused\n";
        }
        next += period;
        std::this_thread::sleep_until(next);
    }
    return 0;
}

// Takes observations for `warmup_s + seconds`; prints its CPU use over the last `seconds`.
int gateway(const Options& o) {
    mw::Participant p(transport(o));
    mw::ReaderOptions options;
    if (o.mode == "filter") options.keys = {"agent_0"};
    auto reader = p.create_reader<msg::Observation>(qos(o.size), o.topic, options);
    msg::Observation sample;
    std::uint64_t own = 0;
    std::uint64_t taken = 0;
    if (!reader.wait_for_data(30s)) {
        std::cerr << "filter_probe: no observation arrived\n";
        return 2;
    }
    const auto start = Clock::now();
    const auto window = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.warmup_s));
    const auto end = window + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.seconds));
    bool measuring = false;
    double cpu0 = 0;
    std::uint64_t own0 = 0, taken0 = 0, filtered0 = 0;
    while (Clock::now() < end) {
        if (!measuring && Clock::now() >= window) {
            measuring = true;
            cpu0 = cpu_seconds();
            own0 = own;
            taken0 = taken;
            filtered0 = reader.counters().filtered;
        }
        if (!reader.wait_for_data(100ms)) continue;
        while (reader.take_one(sample)) {
            ++taken;
            if (sample.agent_id == "agent_0") ++own;  // what the gateway's agent needs
        }
    }
    const double cpu = cpu_seconds() - cpu0;
    std::cout << nlohmann::json{{"cpu_ms_per_s", cpu * 1e3 / o.seconds},
                                {"own_per_s", static_cast<double>(own - own0) / o.seconds},
                                {"taken_per_s", static_cast<double>(taken - taken0) / o.seconds},
                                {"filtered_per_s", static_cast<double>(reader.counters().filtered - filtered0) / o.seconds}}
                     .dump()
              << std::endl;
    return 0;
}

nlohmann::json run_once(const Options& o, const std::string& mode) {
    const std::string self = i2a::bench::self_executable();
    const int agents = mode == "alone" ? 1 : o.agents;
    const double total = o.warmup_s + o.seconds + 5;  // publishes past the gateway's window
    auto common = [&](std::vector<std::string> argv) {
        for (const std::string& a : {std::string("--vendor"), o.vendor, std::string("--domain"), std::to_string(o.domain),
                                     std::string("--size"), std::to_string(o.size), std::string("--topic"), o.topic}) {
            argv.push_back(a);
        }
        return argv;
    };
    i2a::bench::ChildProcess publisher(common({self, "--role", "publish", "--agents", std::to_string(agents), "--rate",
                                               std::to_string(o.rate_hz), "--seconds", std::to_string(total)}));
    const std::string out = "/tmp/i2a_filter_probe_" + std::to_string(::getpid()) + ".json";
    const std::string command = [&] {
        std::string c;
        for (const auto& a : common({self, "--role", "gateway", "--mode", mode == "filter" ? "filter" : "all",
                                     "--seconds", std::to_string(o.seconds), "--warmup", std::to_string(o.warmup_s)})) {
            c += "'" + a + "' ";
        }
        return c + "> " + out;
    }();
    const i2a::bench::CapturedRun run = i2a::bench::run_captured(command);
    publisher.terminate(2s);
    std::ifstream in(out);
    std::string line;
    std::getline(in, line);
    std::remove(out.c_str());
    if (run.code != 0 || line.empty()) throw i2a::Error(mode + ": the gateway failed: " + run.out);
    return nlohmann::json::parse(line);
}

int drive(const Options& o) {
    std::vector<std::string> vendors = o.vendor.empty() ? mw::compiled_vendors() : std::vector<std::string>{o.vendor};
    nlohmann::json result = nlohmann::json::array();
    for (const std::string& vendor : vendors) {
        Options v = o;
        v.vendor = vendor;
        std::map<std::string, std::vector<nlohmann::json>> runs;
        for (int r = 0; r < o.repeats; ++r) {
            for (const char* mode : {"filter", "all", "alone"}) runs[mode].push_back(run_once(v, mode));
        }
        for (const char* mode : {"filter", "all", "alone"}) {
            std::vector<double> cpu;
            for (const auto& j : runs[mode]) cpu.push_back(j.at("cpu_ms_per_s").get<double>());
            const nlohmann::json& last = runs[mode].back();
            const nlohmann::json row{{"vendor", vendor},
                                     {"mode", mode},
                                     {"agents_publishing", std::string(mode) == "alone" ? 1 : o.agents},
                                     {"cpu_ms_per_s_median", i2a::bench::quantile(cpu, 0.5)},
                                     {"cpu_ms_per_s_runs", cpu},
                                     {"own_per_s", last.at("own_per_s")},
                                     {"taken_per_s", last.at("taken_per_s")},
                                     {"filtered_per_s", last.at("filtered_per_s")}};
            std::printf("%-10s %-6s %d agents  gateway CPU %7.1f ms/s (runs:", vendor.c_str(), mode,
                        row.at("agents_publishing").get<int>(), row.at("cpu_ms_per_s_median").get<double>());
            for (double c : cpu) std::printf(" %.1f", c);
            std::printf(")  own %.1f/s, taken %.1f/s, filtered %.1f/s\n", row.at("own_per_s").get<double>(),
                        row.at("taken_per_s").get<double>(), row.at("filtered_per_s").get<double>());
            std::fflush(stdout);
            result.push_back(row);
        }
    }
    std::cout << result.dump(2) << std::endl;
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"What a gateway of one agent pays when several agents publish observations"};
    Options o;
    app.add_option("--role", o.role)->check(CLI::IsMember({"drive", "publish", "gateway"}));
    app.add_option("--vendor", o.vendor, "A compiled-in vendor (default: each)");
    app.add_option("--mode", o.mode)->check(CLI::IsMember({"filter", "all"}));
    app.add_option("--agents", o.agents, "Agents publishing")->check(CLI::Range(1, 64));
    app.add_option("--rate", o.rate_hz, "Observations per second and agent")->check(CLI::PositiveNumber);
    app.add_option("--seconds", o.seconds, "Measured seconds per run")->check(CLI::PositiveNumber);
    app.add_option("--warmup", o.warmup_s, "Seconds before the measurement")->check(CLI::NonNegativeNumber);
    app.add_option("--size", o.size, "Image bytes per observation");
    app.add_option("--domain", o.domain)->check(CLI::Range(0, mw::max_domain_id));
    app.add_option("--repeats", o.repeats)->check(CLI::Range(1, 20));
    app.add_option("--topic", o.topic);
    CLI11_PARSE(app, argc, argv);
    try {
        if (o.role == "publish") return publish(o);
        if (o.role == "gateway") return gateway(o);
        return drive(o);
    } catch (const std::exception& e) {
        std::cerr << "filter_probe: " << e.what() << std::endl;
        return 1;
    }
}
