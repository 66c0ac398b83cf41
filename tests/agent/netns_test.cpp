// Integration (run once per vendor, I2A_TEST_VENDOR): a run across two hosts. The test makes two
// network namespaces joined by a veth pair (each end called i2a0, 10.77.0.1 and 10.77.0.2), runs
// `i2a env` in one and `i2a agent` with both agents in the other, and the scenario's network
// section alone (interfaces, multicast, peers) lets them find each other: the only way between
// the namespaces is the veth pair (a network interface list without loopback also turns Fast DDS's
// shared memory off). Making namespaces needs CAP_SYS_ADMIN (root); without it the test fails on CI
// and is skipped elsewhere. With the veth pair down the same run finds nobody.
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "i2a_test/cli_process.hpp"
#include "i2a_test/namespace_pair.hpp"
#include "test_support.hpp"

namespace i2a::agent::testing {
namespace {

using test_support::CliProcess;
using Json = nlohmann::json;

using test_support::NamespacePair;

struct Network {
    const char* name;
    const char* section;  // the YAML network section, as a flow mapping
};

void PrintTo(const Network& n, std::ostream* os) { *os << n.name; }

class TwoHosts : public ::testing::TestWithParam<Network> {};

TEST_P(TwoHosts, TheEnvironmentOnOneAndTheAgentsOnTheOtherSolveThePuzzle) {
    I2A_REQUIRE_VENDOR();
    NamespacePair hosts;
    if (!hosts.made()) {
        if (std::getenv("CI") != nullptr) FAIL() << "cannot make network namespaces: " << hosts.error();
        GTEST_SKIP() << "cannot make network namespaces here (needs root): " << hosts.error();
    }
    TempDir dir("netns");
    auto scenario = [&](const std::string& name, const std::string& start_timeout) {
        return dir.write(name,
                         "transport:\n  vendor: " + vendor() + "\n  domain: " + std::to_string(test_domain()) +
                             "\n  network: " + GetParam().section +
                             "\n"
                             "environment: {kind: coop_switches}\n"
                             "run: {mode: lockstep, seed: 1002, deadline: 2s, control_period: 10ms, start_timeout: " +
                             start_timeout +
                             "}\n"
                             "agents:\n"
                             "  - {id: a0, controller: {kind: scripted}, planner: {kind: environment}}\n"
                             "  - {id: a1, controller: {kind: scripted}, planner: {kind: environment}}\n"
                             "chat: {mode: decentralised, room: switches}\n"
                             "qos:\n  topics:\n    chat: {durability: transient_local}\n");
    };
    auto start = [&](const std::string& file, const std::string& stem) {
        return std::make_pair(
            std::make_unique<CliProcess>(hosts.in_a() + I2A_CLI, "env " + file + " --json", dir.path(), stem + "_env"),
            std::make_unique<CliProcess>(hosts.in_b() + I2A_CLI, "agent " + file + " --agent a0 --agent a1 --json",
                                         dir.path(), stem + "_agents"));
    };
    {
        auto [env, agents] = start(scenario("scenario.yaml", "60s"), "run");
        ASSERT_EQ(env->wait(120s), 0) << env->describe("env") << agents->describe("agents");
        ASSERT_EQ(agents->wait(30s), 0) << agents->describe("agents");
        const Json e = Json::parse(env->out());
        EXPECT_EQ(e.at("env").at("solved").get<double>(), 1.0) << e.dump(2);
        EXPECT_EQ(e.at("env").at("missed_steps"), Json::array({0, 0})) << e.dump(2);
        const Json r = Json::parse(agents->out());
        ASSERT_EQ(r.at("agents").size(), 2u) << r.dump(2);
        for (const Json& a : r.at("agents")) {
            EXPECT_GE(a.at("instructions").get<std::uint64_t>(), 2u) << a.dump();
            EXPECT_GE(a.at("chat_received").get<std::uint64_t>(), 1u) << a.dump();
        }
    }
    // The same run with the veth pair down: the environment never hears the agents, so the veth
    // pair was the way between the two.
    ASSERT_TRUE(hosts.set_link(false));
    auto [env, agents] = start(scenario("cut.yaml", "5s"), "cut");
    EXPECT_EQ(env->wait(60s), 4) << env->describe("env");
    EXPECT_NE(env->log().find("no heartbeat from agent(s) a0, a1 within 5 s"), std::string::npos)
        << env->describe("env");
    agents->terminate(10s);
}

INSTANTIATE_TEST_SUITE_P(
    Network, TwoHosts,
    ::testing::Values(Network{"multicast", "{interfaces: [i2a0]}"},
                      Network{"unicast",
                              "{interfaces: [i2a0], multicast: false, initial_peers: [10.77.0.1, 10.77.0.2]}"}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace i2a::agent::testing
