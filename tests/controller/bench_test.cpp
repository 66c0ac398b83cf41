// The controller benchmark's JSON has every field scripts read, and its figures are consistent.
#include <gtest/gtest.h>

#include <sstream>

#include "controller_bench.hpp"
#include "i2a/controller/controller.hpp"
#include "i2a/core/error.hpp"

namespace i2a::bench {
namespace {

TEST(ControllerBench, RowsCarryTheRooflineFields) {
    ControllerBenchOptions o;
    o.presets = {"tiny"};
    o.precisions = {"fp32", "int8"};
    o.batches = {1, 3};
    o.seconds_per_row = 0.05;
    std::ostringstream progress;
    const nlohmann::json r = run_controller_bench(o, &progress);
    for (const char* k : {"bandwidth_gbps", "peak_gflops", "rows", "baseline_rows", "simd", "simd_requested",
                          "cpu_model", "cpu_flags", "peak_kind"}) {
        ASSERT_TRUE(r.contains(k)) << k;
    }
    EXPECT_TRUE(r["cpu_flags"].is_array());
    EXPECT_GT(r["bandwidth_gbps"].get<double>(), 0.0);
    EXPECT_GT(r["peak_gflops"].get<double>(), 0.0);
    ASSERT_EQ(r["rows"].size(), 4u);
    for (const auto& row : r["rows"]) {
        for (const char* k : {"preset", "precision", "simd", "kernel", "batch", "ms_per_step", "steps_per_s",
                              "weight_bytes", "flops", "peak_gflops", "peak_kind", "bound_ms", "ratio_to_bound"}) {
            ASSERT_TRUE(row.contains(k)) << k;
        }
        const double ms = row["ms_per_step"], bound = row["bound_ms"];
        const int batch = row["batch"];
        EXPECT_GT(ms, 0.0);
        EXPECT_NEAR(row["steps_per_s"].get<double>(), batch * 1e3 / ms, 1e-6 * batch * 1e3 / ms);
        EXPECT_NEAR(row["ratio_to_bound"].get<double>(), ms / bound, 1e-9 * ms / bound);
        EXPECT_GT(row["weight_bytes"].get<double>(), 0.0);
    }
    // int8 reads about a quarter of fp32's bytes; batch 3 does three times the work of batch 1.
    EXPECT_LT(r["rows"][2]["weight_bytes"].get<double>(), r["rows"][0]["weight_bytes"].get<double>() / 2.5);
    EXPECT_DOUBLE_EQ(r["rows"][1]["flops"].get<double>(), 3 * r["rows"][0]["flops"].get<double>());
    const std::string table = format_controller_bench(r);
    EXPECT_NE(table.find("tiny"), std::string::npos);
    EXPECT_NE(table.find("ratio"), std::string::npos);
    EXPECT_NE(progress.str().find("int8"), std::string::npos);
}

// Each path this machine runs, chosen by the option: every row runs on it, and the roofline's peaks are that path's.
TEST(ControllerBench, RunsTheRequestedPath) {
    std::vector<std::string> peak_kinds;
    for (const char* path : {"portable", "avx2", "avx512"}) {
        if (!controller::simd_path_available(controller::parse_simd_path(path), controller::Precision::int8)) continue;
        ControllerBenchOptions o;
        o.presets = {"tiny"};
        o.precisions = {"int8"};
        o.batches = {1};
        o.seconds_per_row = 0.02;
        o.eigen_baseline = false;
        o.simd = path;
        const nlohmann::json r = run_controller_bench(o, nullptr);
        EXPECT_EQ(r["simd"], path);
        EXPECT_EQ(r["simd_requested"], path);
        ASSERT_EQ(r["rows"].size(), 1u);
        EXPECT_EQ(r["rows"][0]["simd"], path);
        peak_kinds.push_back(r["rows"][0]["peak_kind"]);
        EXPECT_NE(format_controller_bench(r).find(std::string("simd ") + path), std::string::npos);
    }
    ASSERT_FALSE(peak_kinds.empty());
    for (std::size_t i = 1; i < peak_kinds.size(); ++i) EXPECT_NE(peak_kinds[i], peak_kinds[0]) << "one peak per path";
}

TEST(ControllerBench, BadOptions) {
    ControllerBenchOptions o;
    o.presets = {"size7m"};
    EXPECT_THROW(run_controller_bench(o, nullptr), Error);
    o = {};
    o.precisions = {"fp16"};
    EXPECT_THROW(run_controller_bench(o, nullptr), Error);
    o = {};
    o.batches = {0};
    EXPECT_THROW(run_controller_bench(o, nullptr), Error);
    o = {};
    o.simd = "avx1024";
    EXPECT_THROW(run_controller_bench(o, nullptr), ConfigError);
}

}  // namespace
}  // namespace i2a::bench
