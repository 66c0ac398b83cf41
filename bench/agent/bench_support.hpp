// i2a — what the agent benchmarks share: a scratch folder for their scenario files, the scenario
// text of a point-world run, and an aligned text table. Internal to bench/agent.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "i2a/planner_gateway/config.hpp"

namespace i2a::bench {

/// A fresh folder under the system's temporary directory, removed at destruction.
class ScratchDir {
  public:
    explicit ScratchDir(const std::string& tag);
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;

    /// Writes `text` to `name` in the folder; returns its path. Throws i2a::Error when it cannot.
    std::string write(const std::string& name, const std::string& text) const;

  private:
    std::filesystem::path path_;
};

/// `vendor`, or the first compiled-in vendor when it is empty. Throws i2a::ConfigError naming
/// `--vendor` when the vendor is not compiled in (or none is).
std::string resolve_vendor(const std::string& vendor);

/// Throws i2a::ConfigError naming `--domain` unless domains first .. first + count - 1 are all valid.
void check_domains(std::int32_t first, int count);

/// A duration as the scenario YAML writes it ("26666667ns").
std::string duration_yaml(std::chrono::nanoseconds d);
/// A replay latency as the replay file writes it ("{mean: 1037ms, p95: 1701ms}").
std::string latency_yaml(const planner::LatencyModel& m);

/// The top of a point-world scenario: transport, environment, a lock-step `run:` section with
/// `period` as its shortest step and `horizon` steps in one episode, and the `tiny` learned
/// controller (seeded random weights) as every agent's default. `agents:` and `chat:` follow.
struct PointRun {
    std::string vendor;
    std::int32_t domain_id = 0;
    std::chrono::nanoseconds period{0};
    std::uint64_t horizon = 100;
    std::string planning = "online";
    std::chrono::nanoseconds deadline{std::chrono::seconds(1)};
    double env_step_ms = 0.0;  ///< the point world's own work per step (`step_ms`), after the actions are in
};
std::string point_scenario_head(const PointRun& run);

/// Rows of cells as a table with aligned columns, a header line first.
std::string text_table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows);

/// `value` with `digits` digits after the point.
std::string fixed(double value, int digits);

}  // namespace i2a::bench
