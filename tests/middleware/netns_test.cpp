// Integration: Fast DDS and Cyclone DDS find each other on a loopback-only host (a fresh network
// namespace with only `lo`, which has no multicast) from the YAML network section alone.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "test_support.hpp"

namespace i2a::test {
namespace {

struct CommandResult {
    int status = -1;
    std::string out;
};

CommandResult run(const std::string& command) {
    CommandResult r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    r.status = ::pclose(pipe);
    return r;
}

class LoopbackOnly : public ::testing::TestWithParam<std::pair<std::string, std::string>> {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR(GetParam().first);
        I2A_REQUIRE_VENDOR(GetParam().second);
        unshare_ = unshare_command();
        if (unshare_.empty()) I2A_CANNOT_RUN("cannot create a network namespace here (unshare -n / -rn refused)");
        dir_ = std::filesystem::temp_directory_path() / ("i2a-netns-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
    }

    std::string unshare_;
    std::filesystem::path dir_;
};

TEST_P(LoopbackOnly, PingPongWorksFromTheNetworkSectionAlone) {
    const auto& [ping_vendor, pong_vendor] = GetParam();
    const std::string scenario = (dir_ / "scenario.yaml").string();
    std::ofstream(scenario) << "transport:\n"
                               "  domain: 17\n"
                               "  network:\n"
                               "    interfaces: [lo]\n"
                               "    multicast: false\n"
                               "    initial_peers: [127.0.0.1]\n";
    const std::string cli = I2A_CLI;
    // Inside the namespace: bring lo up (it stays without multicast), start pong, then ping.
    const std::string inner = "ip link set lo up && { " + cli + " pong --config " + scenario + " --vendor " +
                              pong_vendor + " --quiet --timeout 30 & } && " + cli + " ping --config " + scenario +
                              " --vendor " + ping_vendor + " --json --count 50 --warmup 5 --timeout 30; wait";
    const CommandResult r = run(unshare_ + " sh -c '" + inner + "' 2>&1");
    ASSERT_EQ(r.status, 0) << r.out;
    const auto line = r.out.substr(r.out.find('{'));
    const auto result = nlohmann::json::parse(line.substr(0, line.find('\n')));
    EXPECT_EQ(result.at("vendor"), ping_vendor);
    EXPECT_EQ(result.at("count"), 50);
    EXPECT_GT(result.at("median_us").get<double>(), 0.0);
    EXPECT_GE(result.at("p99_us").get<double>(), result.at("median_us").get<double>());
}

INSTANTIATE_TEST_SUITE_P(Vendors, LoopbackOnly,
                         ::testing::Values(std::make_pair(std::string("fastdds"), std::string("cyclonedds")),
                                           std::make_pair(std::string("cyclonedds"), std::string("fastdds"))),
                         [](const auto& param_info) { return param_info.param.first + "_ping_" + param_info.param.second + "_pong"; });

}  // namespace
}  // namespace i2a::test
