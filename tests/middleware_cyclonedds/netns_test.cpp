// Integration: Cyclone DDS processes on a loopback-only host (a fresh network namespace with only
// `lo`, which has no multicast) find each other from the YAML network section alone: unicast
// discovery to 127.0.0.1, with more participants on the host than Cyclone's default index range.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "i2a/middleware/backend_registry.hpp"
#include "test_support.hpp"

namespace {

class CycloneLoopbackOnly : public ::testing::Test {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR("cyclonedds");
        unshare_ = i2a::test::unshare_command();
        if (unshare_.empty()) I2A_CANNOT_RUN("cannot create a network namespace here (unshare -n / -rn refused)");
        dir_ = std::filesystem::temp_directory_path() / ("i2a-cyclonedds-netns-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
    }

    // Runs `script` with sh inside a fresh network namespace; returns its exit status, and its
    // output in `output`.
    int in_namespace(const std::string& script, std::string& output) const {
        const std::string log = (dir_ / "output.txt").string();
        const int status = std::system((unshare_ + " sh -c '" + script + "' > " + log + " 2>&1").c_str());
        std::ifstream in(log);
        output.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
        return status;
    }

    std::string unshare_;
    std::filesystem::path dir_;
};

TEST_F(CycloneLoopbackOnly, TwelveControllersAndAPlannerMeetByUnicast) {
    const std::string scenario = (dir_ / "scenario.yaml").string();
    std::ofstream(scenario) << "transport:\n"
                               "  vendor: cyclonedds\n"
                               "  domain: 23\n"
                               "  network:\n"
                               "    multicast: false\n"
                               "    initial_peers: [127.0.0.1]\n"
                               "    max_participant_index: 32\n";
    constexpr int controllers = 12;  // Cyclone alone probes indices 0..9 only
    const std::string peer = I2A_CYCLONEDDS_PEER;
    std::string inner = "ip link set lo up && pids= && for i in $(seq " + std::to_string(controllers) + "); do " +
                        peer + " " + scenario + " controller c$i & pids=\"$pids $!\"; done; " + peer + " " + scenario +
                        " planner " + std::to_string(controllers) +
                        "; rc=$?; for p in $pids; do wait $p || rc=1; done; exit $rc";
    std::string output;
    EXPECT_EQ(in_namespace(inner, output), 0) << output;
}

}  // namespace
