// What the agent benchmarks share (see bench_support.hpp).
#include "bench_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <random>
#include <system_error>

#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/config.hpp"

namespace i2a::bench {

ScratchDir::ScratchDir(const std::string& tag) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            ("i2a_bench_" + tag + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
             std::to_string(std::random_device{}()));
    std::error_code ec;
    std::filesystem::create_directories(path_, ec);
    if (ec) throw Error("cannot create the scratch folder " + path_.string() + ": " + ec.message());
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
}

std::string ScratchDir::write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream out(p, std::ios::binary);
    out << text;
    out.close();
    if (!out) throw Error("cannot write " + p.string());
    return p.string();
}

std::string resolve_vendor(const std::string& vendor) {
    const std::vector<std::string> vendors = mw::compiled_vendors();
    if (vendor.empty()) {
        if (vendors.empty()) throw ConfigError("", 0, "--vendor", "no DDS vendor is compiled in");
        return vendors.front();
    }
    if (std::find(vendors.begin(), vendors.end(), vendor) == vendors.end()) {
        std::string known;
        for (const std::string& v : vendors) known += (known.empty() ? "" : ", ") + v;
        throw ConfigError("", 0, "--vendor", "vendor '" + vendor + "' is not compiled in (known: " + known + ")");
    }
    return vendor;
}

void check_domains(std::int32_t first, int count) {
    if (first < 0 || first + count - 1 > mw::max_domain_id) {
        throw ConfigError("", 0, "--domain",
                          "the benchmark uses " + std::to_string(count) + " domains from " + std::to_string(first) +
                              "; domains go up to " + std::to_string(mw::max_domain_id));
    }
}

std::string duration_yaml(std::chrono::nanoseconds d) { return std::to_string(d.count()) + "ns"; }

std::string latency_yaml(const planner::LatencyModel& m) {
    return "{mean: " + std::to_string(m.mean.count()) + "ms, p95: " + std::to_string(m.p95.count()) + "ms}";
}

std::string point_scenario_head(const PointRun& r) {
    const std::string horizon = std::to_string(r.horizon);
    return "transport: {vendor: " + r.vendor + ", domain: " + std::to_string(r.domain_id) + "}\n" +
           "environment: {kind: point, params: {horizon: " + horizon +
           (r.env_step_ms > 0 ? ", step_ms: " + fixed(r.env_step_ms, 6) : std::string()) + "}}\n" +
           "run: {mode: lockstep, control_period: " + duration_yaml(r.period) +
           ", deadline: " + duration_yaml(r.deadline) + ", episodes: 1, horizon: " + horizon +
           ", seed: 1, planning: " + r.planning + "}\n" +
           "controller: {preset: tiny, observation: {dim: 4}, actions: {discrete: 5}, init_seed: 7}\n";
}

std::string text_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    std::vector<std::size_t> width(header.size(), 0);
    auto measure = [&width](const std::vector<std::string>& cells) {
        for (std::size_t i = 0; i < cells.size() && i < width.size(); ++i)
            width[i] = std::max(width[i], cells[i].size());
    };
    measure(header);
    for (const auto& r : rows) measure(r);
    auto line = [&width](const std::vector<std::string>& cells) {
        std::string out;
        for (std::size_t i = 0; i < cells.size() && i < width.size(); ++i) {
            if (i > 0) out += "  ";
            out += cells[i] + std::string(width[i] - cells[i].size(), ' ');
        }
        while (!out.empty() && out.back() == ' ') out.pop_back();
        return out + "\n";
    };
    std::string out = line(header);
    for (const auto& r : rows) out += line(r);
    return out;
}

std::string fixed(double value, int digits) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, value);
    return buf;
}

}  // namespace i2a::bench
