// Integration: two Fast DDS processes on a loopback-only host — a fresh network namespace whose
// only interface, lo, has no multicast — find each other from the YAML network section alone,
// and a reader that joins late gets the transient-local instruction written before it existed.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "child_process.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

// Runs a shell script with a time bound; returns its exit code (-1 on timeout) and its output.
int run_shell(const std::string& script, const std::filesystem::path& output, std::string* printed) {
    bench::ChildProcess child({"/bin/sh", "-c", "{ " + script + " ; } > '" + output.string() + "' 2>&1"});
    std::optional<int> code = child.wait(90s);
    if (!code) {
        child.terminate(1s);
        code = -1;
    }
    std::ifstream in(output);
    printed->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    return *code;
}

struct Scenario {
    const char* name;
    const char* network;  // the YAML network section, indented under transport:
};

void PrintTo(const Scenario& s, std::ostream* os) { *os << s.name; }

class FastDdsLoopbackOnly : public ::testing::TestWithParam<Scenario> {
protected:
    void SetUp() override {
        if (!mw::has_vendor("fastdds")) GTEST_SKIP() << "fastdds not compiled in";
        dir_ = std::filesystem::temp_directory_path() /
               ("i2a-fastdds-netns-" + std::to_string(::getpid()) + "-" + GetParam().name);
        std::filesystem::create_directories(dir_);
        // Root may create a network namespace directly; others through a user namespace.
        std::string ignored;
        for (const char* u : {"unshare -n", "unshare -rn"}) {
            if (run_shell(std::string(u) + " true", dir_ / "probe.txt", &ignored) == 0) {
                unshare_ = u;
                break;
            }
        }
        if (unshare_.empty()) GTEST_SKIP() << "cannot create a network namespace here (unshare -n / -rn refused)";
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
    }

    std::string unshare_;
    std::filesystem::path dir_;
};

TEST_P(FastDdsLoopbackOnly, LateReaderGetsTheInstruction) {
    const std::string scenario = (dir_ / "scenario.yaml").string();
    std::ofstream(scenario) << "transport:\n"
                               "  vendor: fastdds\n"
                               "  domain: " << test_domain() << "\n"
                               "  network:\n" << GetParam().network;
    const std::string peer = I2A_NETNS_PEER;
    const std::string topic = test_topic("instruction");
    // The sender writes first; the receiver joins a moment later and must still get it.
    const std::string inner = "ip link set lo up && { " + peer + " send " + scenario + " " + topic +
                              " & } && sleep 0.5 && " + peer + " receive " + scenario + " " + topic + " && wait $!";
    std::string printed;
    const int code = run_shell(unshare_ + " sh -c '" + inner + "'", dir_ / "output.txt", &printed);
    EXPECT_EQ(code, 0) << printed;
    EXPECT_NE(printed.find("received instruction 14 for agent_9"), std::string::npos) << printed;
}

INSTANTIATE_TEST_SUITE_P(
    Network, FastDdsLoopbackOnly,
    ::testing::Values(Scenario{"unicast_peer", "    multicast: false\n    initial_peers: [127.0.0.1]\n"},
                      Scenario{"unicast_default_peer", "    multicast: false\n"},
                      Scenario{"loopback_interface", "    interfaces: [lo]\n    multicast: false\n"
                                                     "    max_participant_index: 4\n"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace i2a::test
