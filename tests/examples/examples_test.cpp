// Integration: examples/demo.sh and instructed_agent, run as a user runs them — real processes, real DDS.
//
// Domains 230 and 231 are this file's alone (the other suites hash theirs into 10..219 and use a few fixed
// ones below 230), so these tests can run in parallel with everything else.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <string>

#include "child_process.hpp"
#include "i2a/middleware/backend_registry.hpp"

namespace {

using Result = i2a::bench::CapturedRun;

// Reading the output to EOF also proves that no child outlives the command (see run_captured).
Result run(const std::string& command) { return i2a::bench::run_captured(command); }

std::size_t count(const std::string& text, const std::regex& re) {
    return static_cast<std::size_t>(
        std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

std::size_t find(const std::string& text, const std::string& what) { return text.find(what); }

TEST(Demo, MissionLoopCrossesVendorsAndEndsOnItsOwn) {
    const auto vendors = i2a::mw::compiled_vendors();
    if (vendors.empty()) GTEST_SKIP() << "no DDS vendor compiled in";
    const auto t0 = std::chrono::steady_clock::now();
    const Result r = run("I2A_DEMO_DOMAIN=231 " + std::string(I2A_DEMO_SH) + " " + I2A_BUILD_DIR);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(r.code, 0) << r.out;
    EXPECT_LT(seconds, 60.0) << r.out;  // ~10 s on an idle machine; the bound only catches a hang

    // The planner and the agent run on different vendors when both are compiled in.
    EXPECT_NE(find(r.out, "[planner] replay planner for agent 'rover_0' on " + vendors.front() + " domain 231"),
              std::string::npos)
        << r.out;
    EXPECT_NE(find(r.out, "[agent] agent 'rover_0' on " + vendors.back() + " domain 231"), std::string::npos) << r.out;
    EXPECT_NE(find(r.out, "weights UNTRAINED"), std::string::npos) << r.out;

    // At least two instructions reached the agent, at least one stop event went out, and actions ran meanwhile.
    EXPECT_GE(count(r.out, std::regex(R"(\[agent\] step +\d+  instruction #\d+ ")")), 2u) << r.out;
    EXPECT_GE(count(r.out, std::regex(R"(\[agent\] step +\d+  stop event #\d+ .*cause (head|timer))")), 1u) << r.out;
    EXPECT_GE(count(r.out, std::regex(R"(\[agent\] step +\d+  action \d  p_stop 0\.\d+  instruction #1 )")), 1u)
        << r.out;
    // The next instruction answers the stop event: the planner says so, and the agent gets it after the stop.
    EXPECT_NE(find(r.out, "[planner] instruction #2 at step"), std::string::npos) << r.out;
    const std::size_t stop1 = find(r.out, "stop event #1 ");
    const std::size_t next = find(r.out, "instruction #2 \"Go down until you are level with the goal\"");
    ASSERT_NE(stop1, std::string::npos) << r.out;
    ASSERT_NE(next, std::string::npos) << r.out;
    EXPECT_LT(stop1, next) << r.out;
    EXPECT_NE(find(r.out, "[agent] done: 3 instructions, 3 stop events"), std::string::npos) << r.out;
}

TEST(Demo, AMissingBuildIsNamed) {
    const Result r = run(std::string(I2A_DEMO_SH) + " /nonexistent-i2a-build");
    EXPECT_EQ(r.code, 2) << r.out;
    EXPECT_NE(find(r.out, "'/nonexistent-i2a-build/agent/i2a' is not built"), std::string::npos) << r.out;
}

TEST(InstructedAgent, NoPlannerIsAClearErrorNotAHang) {
    if (i2a::mw::compiled_vendors().empty()) GTEST_SKIP() << "no DDS vendor compiled in";
    const std::string agent = "nobody_" + std::to_string(::getpid());
    const Result r = run(std::string(I2A_INSTRUCTED_AGENT) + " " + I2A_DEMO_SCENARIO + " --agent " + agent +
                         " --vendor " + i2a::mw::compiled_vendors().front() + " --domain 230 --wait 1 --print-every 0");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(find(r.out, "no planner answered: no instruction for agent '" + agent + "' within 1 s"),
              std::string::npos)
        << r.out;
}

TEST(InstructedAgent, BadInputNamesTheFileOrFlag) {
    const std::string exe = I2A_INSTRUCTED_AGENT;
    const Result missing = run(exe + " /nonexistent/scenario.yaml --agent a");
    EXPECT_EQ(missing.code, 2) << missing.out;
    EXPECT_NE(find(missing.out, "/nonexistent/scenario.yaml: cannot open file"), std::string::npos) << missing.out;

    const Result typo = run(exe + " " + I2A_DEMO_SCENARIO + " --agent a --perod 20");
    EXPECT_EQ(typo.code, 2) << typo.out;
    EXPECT_NE(find(typo.out, "'--perod': unknown flag"), std::string::npos) << typo.out;

    const Result value = run(exe + " " + I2A_DEMO_SCENARIO + " --agent a --period fast");
    EXPECT_EQ(value.code, 2) << value.out;
    EXPECT_NE(find(value.out, "'--period': expected an integer"), std::string::npos) << value.out;

    const Result vendor = run(exe + " " + I2A_DEMO_SCENARIO + " --agent a --vendor opendds");
    EXPECT_EQ(vendor.code, 2) << vendor.out;
    EXPECT_NE(find(vendor.out, "'--vendor': unknown DDS vendor 'opendds'"), std::string::npos) << vendor.out;

    const Result no_agent = run(exe + " " + I2A_DEMO_SCENARIO);
    EXPECT_EQ(no_agent.code, 2) << no_agent.out;
    EXPECT_NE(find(no_agent.out, "'--agent': required"), std::string::npos) << no_agent.out;
}

}  // namespace
