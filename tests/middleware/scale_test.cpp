// Integration: 32 participants of both vendors, one process each, on a loopback-only host with
// multicast off, all discovered through the YAML network section (unicast peers probed up to
// max_participant_index) by an observer of each vendor.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "test_support.hpp"

namespace i2a::test {
namespace {

int run_shell(const std::string& command) { return std::system(command.c_str()); }

TEST(Scale, ThirtyTwoParticipantsMeetByUnicastDiscovery) {
    I2A_REQUIRE_VENDOR("fastdds");
    I2A_REQUIRE_VENDOR("cyclonedds");
    const std::string unshare = unshare_command();
    if (unshare.empty()) I2A_CANNOT_RUN("cannot create a network namespace here (unshare -n / -rn refused)");

    const auto dir = std::filesystem::temp_directory_path() / ("i2a-scale-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string scenario = (dir / "scenario.yaml").string();
    std::ofstream(scenario) << "transport:\n"
                               "  domain: 23\n"
                               "  network:\n"
                               "    interfaces: [lo]\n"
                               "    multicast: false\n"
                               "    initial_peers: [127.0.0.1]\n"
                               "    max_participant_index: 40\n";
    constexpr int peers = 32;
    std::ostringstream script;
    script << "ip link set lo up\n";
    for (int i = 0; i < peers; ++i) {
        script << I2A_SCALE_PEER << " --config " << scenario << " --vendor " << (i % 2 ? "cyclonedds" : "fastdds")
               << " --id peer_" << i << " --seconds 14 2>>" << (dir / "peers.err").string() << " &\n";
    }
    for (const char* vendor : {"fastdds", "cyclonedds"}) {
        script << I2A_CLI << " echo status --config " << scenario << " --vendor " << vendor
               << " --timeout 12 > " << (dir / (std::string(vendor) + ".out")).string() << " 2>&1 &\n";
    }
    script << "wait\n";
    const std::string script_path = (dir / "run.sh").string();
    std::ofstream(script_path) << script.str();
    ASSERT_EQ(run_shell(unshare + " sh " + script_path), 0);

    for (const char* vendor : {"fastdds", "cyclonedds"}) {
        std::ifstream in(dir / (std::string(vendor) + ".out"));
        std::set<std::string> seen;
        std::string line;
        while (std::getline(in, line)) {
            if (line.empty() || line[0] != '{') continue;
            seen.insert(nlohmann::json::parse(line).at("agent_id").get<std::string>());
        }
        EXPECT_EQ(seen.size(), static_cast<std::size_t>(peers)) << vendor << " observer saw " << seen.size();
    }
    std::ifstream errors(dir / "peers.err");
    const std::string err((std::istreambuf_iterator<char>(errors)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(err.empty()) << err;
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace i2a::test
