// i2a — the transport benchmark behind `i2a bench transport`: round-trip latency through i2a and,
// in the same run, through each vendor's raw API (the reference), for every vendor pairing.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace i2a::bench {

struct TransportBenchOptions {
    /// The `i2a` executable, started as the pong side: `<exe> pong ...` and `<exe> bench raw-pong ...`.
    std::string self_exe;
    /// (ping vendor, pong vendor); empty = every pairing of the compiled-in vendors.
    std::vector<std::pair<std::string, std::string>> pairs;
    /// 64 B, a 64x64 RGB frame, a 224x224 RGB frame.
    std::vector<std::size_t> sizes{64, 64 * 64 * 3, 224 * 224 * 3};
    int count = 2000;   ///< timed round trips per row and side, split over `rounds`
    int warmup = 100;   ///< untimed round trips at the start of each session
    int rounds = 4;     ///< i2a and raw sessions alternate this many times per row (drift cancels out)
    std::int32_t domain_id = 91;
};

/// Runs every row; returns {"rows": [...], "count": ..., "rounds": ..., ...}. Each row has
/// writer_vendor (the ping side), reader_vendor (the pong side), size_bytes, i2a_median_us,
/// i2a_p99_us, raw_median_us, raw_p99_us (null when no raw reference is compiled in for the pair)
/// and ratio (i2a median / raw median, or null). Progress lines go to `progress` when not null.
/// Throws i2a::Error when a session fails (the message names the row).
nlohmann::json run_transport_bench(const TransportBenchOptions& options, std::ostream* progress);

/// The rows as an aligned text table.
std::string format_transport_bench(const nlohmann::json& result);

/// Whether this build has a raw reference for `vendor`.
bool has_raw_reference(const std::string& vendor);

}  // namespace i2a::bench
