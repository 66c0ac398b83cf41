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

/// How a row is measured: both paths (i2a and the raw vendor API) are up at once — a pong process
/// each, both pingers in this process — and the ping alternates between them in short blocks
/// (i2a, raw, raw, i2a, ...), so that whatever drifts on a shared machine (clock frequency, other
/// load, cache state) hits both paths alike. This is done in `rounds` rounds, each with fresh
/// processes and participants: what one set of processes happened to get (which CPU each thread
/// sleeps and wakes on, a vendor thread that keeps polling) stays with that set for its whole life,
/// and would otherwise bias a row one way for a whole run. Each pair of neighbouring blocks gives one
/// ratio of block medians; a row reports the median of all its ratios and their interquartile range,
/// which says within one run whether a change moved the ratio, and the median of each round.
struct TransportBenchOptions {
    /// The `i2a` executable, started as the pong side: `<exe> pong ...` and `<exe> bench raw-pong ...`.
    std::string self_exe;
    /// (ping vendor, pong vendor); empty = every pairing of the compiled-in vendors.
    std::vector<std::pair<std::string, std::string>> pairs;
    /// 64 B, a 64x64 RGB frame, a 224x224 RGB frame.
    std::vector<std::size_t> sizes{64, 64 * 64 * 3, 224 * 224 * 3};
    int count = 2000;        ///< timed round trips per row and path, in blocks of `block` over `rounds`
    int block = 100;         ///< timed round trips per block
    int rounds = 3;          ///< sets of fresh processes and participants per row
    /// Every thread of this (ping) process on one CPU and every thread of both pong processes on
    /// another, so that both paths run with the same placement (see the README for why). Needs two
    /// CPUs or more; ignored otherwise.
    bool pin = true;
    int block_warmup = 5;    ///< untimed round trips at the start of each block, after the switch of path
    int warmup = 100;        ///< untimed round trips per path before the first block
    std::int32_t domain_id = 91;
};

/// Runs every row; returns {"rows": [...], "count": ..., "block": ..., ...}. Each row has
/// writer_vendor (the ping side), reader_vendor (the pong side), size_bytes, i2a_median_us,
/// i2a_p99_us, raw_median_us, raw_p99_us (over every timed round trip; null when no raw reference
/// is compiled in for the pair), ratio (the median over block pairs of i2a block median / raw block
/// median, or null), ratio_q1, ratio_q3, ratio_iqr, blocks, round_ratios (each round's median),
/// ratio_of_medians, and per path the
/// scheduler's view (`diagnostics`: CPU per round trip of each side, and how often the ping thread
/// slept, was preempted, moved CPU or waited for one). Progress lines go to `progress` when not
/// null. Throws i2a::Error when a path fails (the message names the row).
nlohmann::json run_transport_bench(const TransportBenchOptions& options, std::ostream* progress);

/// The rows as an aligned text table.
std::string format_transport_bench(const nlohmann::json& result);

/// Whether this build has a raw reference for `vendor`.
bool has_raw_reference(const std::string& vendor);

}  // namespace i2a::bench
