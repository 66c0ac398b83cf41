// Integration: `i2a eval --env kitchen` prints the task score of the three configurations (text and JSON) with
// the shipped learned controller, skips it on --score-episodes 0, and refuses bad score flags naming them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "child_process.hpp"

namespace {

using Result = i2a::bench::CapturedRun;

const std::string weights = std::string(I2A_KITCHEN_EXAMPLES) + "/controller.safetensors";

Result eval(const std::string& args) {
    return i2a::bench::run_captured(std::string(I2A_CLI) + " eval " + weights + " --env kitchen --trials 2 " + args);
}

// The JSON line of the output (stdout and stderr together).
nlohmann::json json_of(const std::string& out) {
    std::istringstream in(out);
    for (std::string line; std::getline(in, line);) {
        if (!line.empty() && line.front() == '{') return nlohmann::json::parse(line);
    }
    ADD_FAILURE() << "no JSON line in:\n" << out;
    return {};
}

TEST(KitchenEvalScore, JsonAndTextCarryTheThreeRowsOnTheSameSeeds) {
    const Result r = eval("--score-episodes 3 --horizon 120 --planner-period 6 --seed 5 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = json_of(r.out);
    ASSERT_TRUE(j.contains("score")) << j.dump();
    const nlohmann::json& s = j["score"];
    for (const char* row : {"planner_controller", "controller_only", "planner_only"}) {
        ASSERT_TRUE(s.contains(row)) << row;
        EXPECT_TRUE(s[row].is_number()) << row;
        const nlohmann::json& d = s["rows"][row];
        for (const char* key : {"meaning", "score", "soups_served", "shaped_score", "episode_scores", "planner_answers",
                                "instructions", "stops"}) {
            EXPECT_TRUE(d.contains(key)) << row << " lacks " << key;
        }
        EXPECT_EQ(d["episode_scores"].size(), 3u) << row;
        EXPECT_EQ(d["score"], s[row]) << row;
        EXPECT_NE(r.out.find("  " + std::string(row) + " "), std::string::npos) << "text row " << row << ":\n" << r.out;
    }
    EXPECT_EQ(s["episodes"], 3);
    EXPECT_EQ(s["horizon"], 120);
    EXPECT_EQ(s["planner_period"], 6);
    EXPECT_EQ(s["seeds"], nlohmann::json::array({5, 6, 7}));
    // 120 steps, an answer every 6: 20 per chef per episode.
    EXPECT_EQ(s["rows"]["planner_only"]["planner_answers"], 3 * 2 * 20);
    EXPECT_TRUE(j.contains("instruction_accuracy"));  // the instruction-following figures stay
}

TEST(KitchenEvalScore, ZeroEpisodesSkipsTheScore) {
    const Result with = eval("--score-episodes 1 --horizon 20 --json");
    ASSERT_EQ(with.code, 0) << with.out;
    EXPECT_TRUE(json_of(with.out).contains("score"));
    const Result r = eval("--score-episodes 0 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_FALSE(json_of(r.out).contains("score"));
    EXPECT_NE(r.out.find("task score skipped"), std::string::npos) << r.out;
}

TEST(KitchenEvalScore, BadScoreFlagsAreRefusedNamingTheFlag) {
    ASSERT_EQ(eval("--score-episodes 1 --horizon 10 --planner-period 2").code, 0);
    for (const auto& [args, flag] :
         {std::pair{"--score-episodes -1", "--score-episodes"}, std::pair{"--score-episodes many", "--score-episodes"},
          std::pair{"--planner-period 0", "--planner-period"}, std::pair{"--planner-period 1.5", "--planner-period"},
          std::pair{"--horizon 0", "--horizon"}, std::pair{"--horizon x", "--horizon"}}) {
        const Result r = eval(std::string("--score-episodes 1 --horizon 10 --planner-period 2 ") + args);
        EXPECT_NE(r.code, 0) << args << ":\n" << r.out;
        EXPECT_NE(r.out.find(flag), std::string::npos) << args << ":\n" << r.out;
        EXPECT_EQ(r.out.find("task score:"), std::string::npos) << args << " ran anyway:\n" << r.out;
    }
}

}  // namespace
