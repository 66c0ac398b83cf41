// Integration: Cyclone DDS processes on a loopback-only host (a fresh network namespace with only
// `lo`, which has no multicast) find each other from the YAML network section alone: unicast
// discovery to 127.0.0.1, with more participants on the host than Cyclone's default index range.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "i2a/middleware/backend_registry.hpp"

namespace {

struct CommandResult {
    int status = -1;
    std::string out;
};

CommandResult run(const std::string& command) {
    CommandResult r;
    FILE* pipe = ::popen(command.c_str(), "r");
    if (pipe == nullptr) return r;
    std::array<char, 4096> buf{};
    std::size_t n = 0;
    while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
    r.status = ::pclose(pipe);
    return r;
}

class CycloneLoopbackOnly : public ::testing::Test {
protected:
    void SetUp() override {
        if (!i2a::mw::has_vendor("cyclonedds")) GTEST_SKIP() << "cyclonedds not compiled in";
        for (const char* u : {"unshare -n", "unshare -rn"}) {
            if (run(std::string(u) + " true 2>/dev/null").status == 0) {
                unshare_ = u;
                break;
            }
        }
        if (unshare_.empty()) GTEST_SKIP() << "cannot create a network namespace here (unshare -n / -rn refused)";
        dir_ = std::filesystem::temp_directory_path() / ("i2a-cyclonedds-netns-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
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
                        peer + " " + scenario + " controller c$i & pids=\"$pids $!\"; done; " + peer + " " +
                        scenario + " planner " + std::to_string(controllers) +
                        "; rc=$?; for p in $pids; do wait $p || rc=1; done; exit $rc";
    const CommandResult r = run(unshare_ + " sh -c '" + inner + "' 2>&1");
    EXPECT_EQ(r.status, 0) << r.out;
}

}  // namespace
