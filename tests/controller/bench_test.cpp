// The controller benchmark's JSON has every field scripts read, and its figures are consistent.
#include <gtest/gtest.h>

#include <sstream>

#include "controller_bench.hpp"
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
    for (const char* k : {"bandwidth_gbps", "peak_gflops", "rows", "baseline_rows"}) ASSERT_TRUE(r.contains(k)) << k;
    EXPECT_GT(r["bandwidth_gbps"].get<double>(), 0.0);
    EXPECT_GT(r["peak_gflops"].get<double>(), 0.0);
    ASSERT_EQ(r["rows"].size(), 4u);
    for (const auto& row : r["rows"]) {
        for (const char* k : {"preset", "precision", "batch", "ms_per_step", "steps_per_s", "weight_bytes", "flops",
                              "bound_ms", "ratio_to_bound"}) {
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
}

}  // namespace
}  // namespace i2a::bench
