// The agent benchmarks through the `i2a` command line, once per compiled-in vendor, with tiny
// durations: each prints JSON with its keys, and its figures are positive. The figures are not
// compared with their targets (the machine running the tests is not the one they are for).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a_test/temp_dir.hpp"

namespace {

using nlohmann::json;

std::vector<std::string> vendors() {
    std::vector<std::string> v = i2a::mw::compiled_vendors();
    if (v.size() < 2 && std::getenv("CI") != nullptr) ADD_FAILURE() << "CI must build both vendors";
    return v;
}

// Runs `i2a bench <args> --json`; stdout must be one JSON object (progress goes to stderr).
json bench_json(const std::string& args) {
    i2a::test_support::TempDir dir("bench_agent");
    const std::string err = (dir.path() / "stderr.txt").string();
    const i2a::bench::CapturedRun r =
        i2a::bench::run_captured("(" + std::string(I2A_CLI) + " bench " + args + " --json 2>" + err + ")");
    std::ifstream in(err);
    std::stringstream progress;
    progress << in.rdbuf();
    EXPECT_EQ(r.code, 0) << args << "\nstdout: " << r.out << "\nstderr: " << progress.str();
    if (r.code != 0) return json::object();
    try {
        return json::parse(r.out);
    } catch (const std::exception& e) {
        ADD_FAILURE() << args << ": not JSON (" << e.what() << "): " << r.out;
        return json::object();
    }
}

void expect_positive(const json& j, const std::string& key, const std::string& where) {
    ASSERT_TRUE(j.contains(key)) << where << ": no '" << key << "' in " << j.dump();
    ASSERT_TRUE(j[key].is_number()) << where << ": '" << key << "' is not a number";
    EXPECT_GT(j[key].get<double>(), 0.0) << where << ": '" << key << "'";
}

TEST(BenchAgent, AsyncReportsEveryModeAndItsRatios) {
    for (const std::string& vendor : vendors()) {
        // Short latencies and instructions so that the three runs take a few seconds.
        const json j = bench_json("async --vendor " + vendor +
                                  " --domain 220 --instructions 3 --steps-per-instruction 5 --online-latency 60"
                                  " --online-p95 90 --offline-latency 80 --offline-p95 120 --seconds 60");
        for (const char* key : {"online_steps_per_s", "offline_steps_per_s", "controller_only_steps_per_s",
                                "online_over_controller_only", "online_over_offline", "blocking_steps_mean",
                                "target_online_over_controller_only", "target_online_over_offline"}) {
            expect_positive(j, key, vendor);
        }
        ASSERT_TRUE(j.contains("staleness_mean")) << vendor;
        EXPECT_GE(j["staleness_mean"].get<double>(), 0.0) << vendor;
        ASSERT_TRUE(j.contains("notes")) << vendor;
        EXPECT_TRUE(j["notes"].contains("online_steps_per_s")) << vendor;
        // Offline really waited for its planner, online did not.
        EXPECT_GT(j["modes"]["offline"]["blocking_steps"].get<std::uint64_t>(), 0u) << vendor;
        EXPECT_EQ(j["modes"]["online"]["blocking_steps"].get<std::uint64_t>(), 0u) << vendor;
    }
}

TEST(BenchAgent, LockstepHasARowPerVendorAndProcessCount) {
    const json j = bench_json("lockstep --steps 200 --rounds 1 --rtt-count 50 --domain 223 --seconds 60");
    ASSERT_TRUE(j.contains("rows")) << j.dump();
    expect_positive(j, "target_steps_per_s", "lockstep");
    std::size_t raw_vendors = 0;
    for (const std::string& v : vendors()) raw_vendors += (v == "fastdds" || v == "cyclonedds") ? 1 : 0;
    ASSERT_EQ(j["rows"].size(), 2 * raw_vendors);
    for (const json& row : j["rows"]) {
        ASSERT_TRUE(row.contains("vendor") && row.contains("processes")) << row.dump();
        const std::string where = row["vendor"].get<std::string>() + " x" + std::to_string(row["processes"].get<int>());
        expect_positive(row, "steps_per_s", where);
        expect_positive(row, "raw_rtt_us", where);
        EXPECT_EQ(row["steps"].get<std::uint64_t>(), 200u) << where;
    }
}

TEST(BenchAgent, ScalingMeasuresChatDelayInBothModes) {
    for (const std::string& vendor : vendors()) {
        const json j =
            bench_json("scaling --vendor " + vendor + " --agents 2 3 --seconds 0.4 --domain 229 --timeout 60");
        ASSERT_TRUE(j.contains("rows")) << vendor << ": " << j.dump();
        ASSERT_EQ(j["rows"].size(), 4u) << vendor;
        expect_positive(j, "target_chat_p99_rounds", vendor);
        for (const json& row : j["rows"]) {
            ASSERT_TRUE(row.contains("agents") && row.contains("chat_mode")) << row.dump();
            const std::string where =
                vendor + " " + row["chat_mode"].get<std::string>() + " x" + std::to_string(row["agents"].get<int>());
            expect_positive(row, "steps_per_s", where);
            expect_positive(row, "chat_p99_rounds", where);
            expect_positive(row, "chat_messages", where);
        }
    }
}

}  // namespace
