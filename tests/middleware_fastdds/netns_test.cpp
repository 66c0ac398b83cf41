// Integration: two Fast DDS processes on a loopback-only host — a fresh network namespace whose
// only interface, lo, has no multicast — find each other from the YAML network section alone,
// and a reader that joins late gets the transient-local instruction written before it existed
// (its source timestamp proves it came from the writer's history), which a volatile one does not.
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
    const char* network;     // the YAML network section, indented under transport:
    const char* durability;  // of the instruction topic
};

void PrintTo(const Scenario& s, std::ostream* os) { *os << s.name; }

class FastDdsLoopbackOnly : public ::testing::TestWithParam<Scenario> {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR("fastdds");
        dir_ = std::filesystem::temp_directory_path() /
               ("i2a-fastdds-netns-" + std::to_string(::getpid()) + "-" + GetParam().name);
        std::filesystem::create_directories(dir_);
        unshare_ = unshare_command();
        if (unshare_.empty()) I2A_CANNOT_RUN("cannot create a network namespace here (unshare -n / -rn refused)");
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
    }

    std::string unshare_;
    std::filesystem::path dir_;
};

TEST_P(FastDdsLoopbackOnly, OnlyALateTransientLocalReaderGetsTheInstructionInForce) {
    const std::string scenario = (dir_ / "scenario.yaml").string();
    std::ofstream(scenario) << "transport:\n"
                               "  vendor: fastdds\n"
                               "  domain: " << test_domain() << "\n"
                               "  network:\n" << GetParam().network
                            << "qos:\n  topics:\n    instruction: {durability: " << GetParam().durability << "}\n";
    const std::string peer = I2A_NETNS_PEER;
    const std::string topic = test_topic("instruction");
    const std::string flag = (dir_ / "written").string();
    // The receiver starts only once the sender has written (the flag file says so).
    const std::string inner = "ip link set lo up && { " + peer + " send " + scenario + " " + topic + " " + flag +
                              " & } && until [ -f " + flag + " ]; do sleep 0.05; done && " + peer + " receive " +
                              scenario + " " + topic + " && wait $!";
    std::string printed;
    const int code = run_shell(unshare_ + " sh -c '" + inner + "'", dir_ / "output.txt", &printed);
    EXPECT_EQ(code, 0) << printed;
    // The live instruction proves both sides matched and talk, whatever the durability.
    EXPECT_NE(printed.find("received instruction 15 for agent_8, written after the reader existed"), std::string::npos)
        << printed;
    const bool replayed =
        printed.find("received instruction 14 for agent_9, written before the reader existed") != std::string::npos;
    EXPECT_EQ(replayed, std::string(GetParam().durability) == "transient_local") << printed;
}

INSTANTIATE_TEST_SUITE_P(
    Network, FastDdsLoopbackOnly,
    ::testing::Values(Scenario{"unicast_peer", "    multicast: false\n    initial_peers: [127.0.0.1]\n",
                               "transient_local"},
                      Scenario{"unicast_default_peer", "    multicast: false\n", "transient_local"},
                      Scenario{"loopback_interface",
                               "    interfaces: [lo]\n    multicast: false\n    max_participant_index: 4\n",
                               "transient_local"},
                      Scenario{"volatile", "    multicast: false\n", "volatile"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace i2a::test
