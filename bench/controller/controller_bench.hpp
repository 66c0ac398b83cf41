// i2a bench controller — step time of the controller against its roofline on this machine.
//
// For each preset, weight precision and batch size: milliseconds per step, agent-steps per second, the
// bytes of weights one step reads and its floating-point operations, and, measured in the same run, the
// STREAM-triad bandwidth over a working set the size of those weights and the single-core peak of the
// arithmetic the kernels use, giving bound = max(bytes / bandwidth, flops / peak) and measured / bound.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace i2a::bench {

/// What to run. Empty vectors mean "all": every preset but size800m (tiny, size1m, size12m, size25m, size50m,
/// size200m), fp32/bf16/int8, batches 1 and 8.
struct ControllerBenchOptions {
    std::vector<std::string> presets;
    std::vector<std::string> precisions;
    std::vector<int> batches;
    /// The kernels' path: "auto" or empty (I2A_SIMD when set, else the fastest), "portable", "avx2" or "avx512". The
    /// roofline's peaks and bandwidth are measured with the same path's instructions.
    std::string simd;
    double seconds_per_row = 1.0;  ///< time spent timing each row (split over 5 repeats; the median is kept)
    std::uint64_t seed = 1;        ///< weights and observations
    bool eigen_baseline = true;    ///< also time the step's products as plain Eigen fp32 GEMV (`baseline_rows`)
};

/// Runs the rows and returns {"rows": [...], "simd", "simd_requested", "cpu_model", "cpu_flags", "bandwidth_gbps",
/// "peak_gflops", ...}; each row has preset, precision, simd, kernel, batch, ms_per_step, steps_per_s (agent-steps),
/// weight_bytes, flops, peak_gflops, peak_kind, bound_ms and ratio_to_bound. Writes one line per row to `progress`
/// when it is not null. Throws i2a::Error on an unknown preset, precision, SIMD path (or one this machine cannot run)
/// or a batch outside [1, 64]. Single-threaded; run nothing else heavy meanwhile.
nlohmann::json run_controller_bench(const ControllerBenchOptions& options, std::ostream* progress);

/// A human-readable table of a run_controller_bench result.
std::string format_controller_bench(const nlohmann::json& result);

}  // namespace i2a::bench
