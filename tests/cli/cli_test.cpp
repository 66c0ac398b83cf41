// Integration: the `i2a` command line as a user runs it — real processes, real DDS, real files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "chat_server.hpp"
#include "child_process.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/participant.hpp"

namespace {

using namespace std::chrono_literals;

using Result = i2a::bench::CapturedRun;

Result i2a(const std::string& args) { return i2a::bench::run_captured(std::string(I2A_CLI) + " " + args); }

// A missing vendor skips off CI and fails on it (CI builds both).
#define I2A_CLI_NEEDS(condition, why)                                  \
    do {                                                               \
        if (!(condition)) {                                            \
            if (std::getenv("CI") != nullptr) FAIL() << "CI: " << why; \
            GTEST_SKIP() << why;                                       \
        }                                                              \
    } while (false)

int domain_for(const std::string& what) { return 30 + static_cast<int>(std::hash<std::string>{}(what) % 150); }

class Cli : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() /
               ("i2a-cli-" + std::to_string(::getpid()) + "-" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    std::string write_file(const std::string& name, const std::string& text) {
        const auto path = (dir_ / name).string();
        std::ofstream(path) << text;
        return path;
    }

    std::filesystem::path dir_;
};

bool has_both() { return i2a::mw::has_vendor("fastdds") && i2a::mw::has_vendor("cyclonedds"); }

TEST_F(Cli, VersionAndHelpOnEverySubcommand) {
    const Result v = i2a("--version");
    EXPECT_EQ(v.code, 0);
    EXPECT_EQ(v.out.rfind("i2a ", 0), 0u) << v.out;
    for (const char* cmd : {"ping", "pong", "echo", "bench", "bench transport", "bench controller", "planner", "doctor",
                            "doctor planner"}) {
        const Result h = i2a(std::string(cmd) + " --help");
        EXPECT_EQ(h.code, 0) << cmd;
        EXPECT_NE(h.out.find("Usage:"), std::string::npos) << cmd << ": " << h.out;
    }
}

TEST_F(Cli, PingAgainstPongOfTheOtherVendorPrintsJson) {
    I2A_CLI_NEEDS(has_both(), "needs both vendors");
    const int domain = domain_for("ping-json");
    i2a::bench::ChildProcess pong({I2A_CLI, "pong", "--vendor", "cyclonedds", "--domain", std::to_string(domain),
                                   "--quiet", "--timeout", "60"});
    const Result r = i2a("ping --vendor fastdds --domain " + std::to_string(domain) + " --json --count 200");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("vendor"), "fastdds");
    EXPECT_EQ(j.at("count"), 200);
    EXPECT_GT(j.at("median_us").get<double>(), 0.0);
    EXPECT_GE(j.at("p99_us").get<double>(), j.at("median_us").get<double>());
    EXPECT_EQ(pong.wait(10s), std::optional<int>(0)) << "pong did not exit after ping's done sample";
}

TEST_F(Cli, EchoPrintsSamplesAsJsonLines) {
    const auto vendors = i2a::mw::compiled_vendors();
    I2A_CLI_NEEDS(!vendors.empty(), "no DDS vendor compiled in");
    const std::string vendor = vendors.back();
    const int domain = domain_for("echo");
    const std::string out = (dir_ / "echo.out").string();
    // Transient-local instruction topic: the late-starting echo still gets the instruction.
    i2a::mw::TransportConfig t;
    t.vendor = vendor;
    t.domain_id = domain;
    i2a::mw::Participant p(t);
    auto writer = p.create_writer<i2a::msg::Instruction>(i2a::mw::default_qos(i2a::mw::MessageKind::Instruction));
    i2a::msg::Instruction ins;
    ins.agent_id = "robot_1";
    ins.instruction_id = 4;
    ins.text = "pick up the red block";
    ins.planner = "replay";
    ASSERT_TRUE(writer.write(ins));
    const Result r = i2a("echo instruction --vendor " + vendor + " --domain " + std::to_string(domain) +
                         " --count 1 --timeout 30");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j.at("agent_id"), "robot_1");
    EXPECT_EQ(j.at("instruction_id"), 4);
    EXPECT_EQ(j.at("text"), "pick up the red block");
    EXPECT_EQ(j.at("planner"), "replay");
}

// Two echo processes, one per partition, and a writer per partition: each echo prints only its own
// partition's message. The echo of b proves that writer_b matches and delivers, so that the echo
// of a not printing b's message means something.
TEST_F(Cli, EchoHonoursPartitions) {
    const auto vendors = i2a::mw::compiled_vendors();
    I2A_CLI_NEEDS(!vendors.empty(), "no DDS vendor compiled in");
    const std::string vendor = vendors.front();
    const int domain = domain_for("echo-partition");
    i2a::mw::TransportConfig t;
    t.vendor = vendor;
    t.domain_id = domain;
    i2a::mw::Participant p(t);
    i2a::mw::QosProfile to_b = i2a::mw::default_qos(i2a::mw::MessageKind::Chat);
    to_b.partitions = {"kitchen/to/b"};
    i2a::mw::QosProfile to_a = to_b;
    to_a.partitions = {"kitchen/to/a"};
    auto writer_b = p.create_writer<i2a::msg::ChatMessage>(to_b);
    auto writer_a = p.create_writer<i2a::msg::ChatMessage>(to_a);
    const auto echo = [&](const std::string& partition, const std::string& out) {
        return std::make_unique<i2a::bench::ChildProcess>(std::vector<std::string>{
            "/bin/sh", "-c",
            std::string(I2A_CLI) + " echo chat --vendor " + vendor + " --domain " + std::to_string(domain) +
                " --partition '" + partition + "' --count 1 --timeout 30 > " + (dir_ / out).string()});
    };
    auto echo_a = echo("kitchen/to/a", "a.out");
    auto echo_b = echo("kitchen/to/b", "b.out");
    // Each writer matches its own echo and only that one (same vendor: the writer side is exact).
    ASSERT_TRUE(writer_a.wait_for_matched(1, 20s));
    ASSERT_TRUE(writer_b.wait_for_matched(1, 20s));
    i2a::msg::ChatMessage m;
    m.room = "kitchen";
    m.sender = "hub";
    m.text = "for b only";
    m.recipient = "b";
    ASSERT_TRUE(writer_b.write(m));
    // Acknowledged by every reader writer_b matched: had the echo of a matched it, it would have
    // received this before the message for a is even written.
    ASSERT_TRUE(writer_b.wait_for_acknowledgments(20s));
    m.text = "for a";
    m.recipient = "a";
    ASSERT_TRUE(writer_a.write(m));
    EXPECT_EQ(writer_a.counters().matched, 1);
    EXPECT_EQ(writer_b.counters().matched, 1);
    ASSERT_EQ(echo_b->wait(30s), std::optional<int>(0));
    ASSERT_EQ(echo_a->wait(30s), std::optional<int>(0));
    const auto first_line = [&](const std::string& out) {
        std::ifstream in(dir_ / out);
        std::string line;
        std::getline(in, line);
        return line.empty() ? std::string("(nothing)") : nlohmann::json::parse(line).at("text").get<std::string>();
    };
    EXPECT_EQ(first_line("b.out"), "for b only");
    EXPECT_EQ(first_line("a.out"), "for a");
}

TEST_F(Cli, PlannerRunsAsItsOwnProcess) {
    const auto vendors = i2a::mw::compiled_vendors();
    I2A_CLI_NEEDS(!vendors.empty(), "no DDS vendor compiled in");
    // The planner process uses one vendor, this test (the "controller") the other when both exist.
    const std::string planner_vendor = vendors.front();
    const std::string here_vendor = vendors.back();
    const int domain = domain_for("planner-process");
    write_file("instructions.yaml", "instructions:\n  - Walk to the onion dispenser\n  - Pick up an onion\n");
    const std::string scenario = write_file(
        "scenario.yaml", "transport:\n  vendor: " + planner_vendor + "\n  domain: " + std::to_string(domain) +
                             "\nagents:\n  - id: chef_0\n    planner: {kind: replay, file: instructions.yaml}\n");
    i2a::bench::ChildProcess planner({I2A_CLI, "planner", scenario, "--agent", "chef_0"});

    i2a::mw::TransportConfig t;
    t.vendor = here_vendor;
    t.domain_id = domain;
    i2a::mw::Participant p(t);
    auto instructions =
        p.create_reader<i2a::msg::Instruction>(i2a::mw::default_qos(i2a::mw::MessageKind::Instruction));
    auto observations =
        p.create_writer<i2a::msg::Observation>(i2a::mw::default_qos(i2a::mw::MessageKind::Observation));
    auto stops = p.create_writer<i2a::msg::StopEvent>(i2a::mw::default_qos(i2a::mw::MessageKind::StopEvent));
    ASSERT_TRUE(observations.wait_for_matched(1, 30s)) << "the planner process never subscribed";

    i2a::msg::Observation obs;
    obs.agent_id = "chef_0";
    obs.step = 1;
    std::optional<i2a::msg::Instruction> got;
    for (int i = 0; i < 100 && !got; ++i) {  // resend until the planner's reader has it
        ASSERT_TRUE(observations.write(obs));
        if (instructions.wait_for_data(200ms)) got = instructions.take_one();
    }
    ASSERT_TRUE(got.has_value()) << "no instruction came from the planner process";
    EXPECT_EQ(got->agent_id, "chef_0");
    EXPECT_EQ(got->instruction_id, 1u);
    EXPECT_EQ(got->text, "Walk to the onion dispenser");

    // The controller reports completion; the planner answers with the next instruction.
    i2a::msg::StopEvent stop;
    stop.agent_id = "chef_0";
    stop.epoch = got->epoch;  // the stop ends this gateway run's instruction
    stop.instruction_id = 1;
    stop.step = 5;
    stop.p_stop = 0.9f;
    obs.step = 5;
    ASSERT_TRUE(observations.write(obs));
    ASSERT_TRUE(stops.write(stop));
    got.reset();
    for (int i = 0; i < 100 && !got; ++i) {
        if (instructions.wait_for_data(200ms)) got = instructions.take_one();
    }
    ASSERT_TRUE(got.has_value()) << "no second instruction after the stop event";
    EXPECT_EQ(got->instruction_id, 2u);
    EXPECT_EQ(got->text, "Pick up an onion");
    EXPECT_EQ(planner.terminate(10s), 0) << "i2a planner did not stop cleanly on SIGTERM";
}

// ---- bad input: one clear error, non-zero exit ----

TEST_F(Cli, UnknownVendorNamesTheCompiledInOnes) {
    const Result r = i2a("ping --vendor opendds --count 1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.out.find("unknown DDS vendor 'opendds'"), std::string::npos) << r.out;
    for (const auto& v : i2a::mw::compiled_vendors()) EXPECT_NE(r.out.find(v), std::string::npos) << r.out;
}

TEST_F(Cli, MalformedYamlNamesFileAndLine) {
    const std::string path = write_file("bad.yaml", "transport:\n  vendor: cyclonedds\n  domain: [1,\n");
    const Result r = i2a("ping --config " + path + " --count 1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.out.find(path + ":"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("malformed YAML"), std::string::npos) << r.out;
}

TEST_F(Cli, UnknownQosKeyNamesFileLineAndKey) {
    const std::string path = write_file("qos.yaml", "qos:\n  topics:\n    observation:\n      dept: 3\n");
    const Result r = i2a("echo observation --config " + path + " --count 1 --timeout 1");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.out.find(path + ":4: 'qos.topics.observation.dept': unknown key"), std::string::npos) << r.out;
}

TEST_F(Cli, DomainOutOfRangeIsRefused) {
    const Result flag = i2a("ping --domain 500 --count 1");
    EXPECT_NE(flag.code, 0);
    EXPECT_NE(flag.out.find("--domain"), std::string::npos) << flag.out;
    const std::string path = write_file("domain.yaml", "transport:\n  domain: 999\n");
    const Result file = i2a("ping --config " + path + " --count 1");
    EXPECT_NE(file.code, 0);
    EXPECT_NE(file.out.find(path + ":2: 'transport.domain'"), std::string::npos) << file.out;
}

TEST_F(Cli, OversizedSampleIsRefused) {
    const auto vendors = i2a::mw::compiled_vendors();
    I2A_CLI_NEEDS(!vendors.empty(), "no DDS vendor compiled in");
    const Result r = i2a("ping --vendor " + vendors.front() + " --domain " + std::to_string(domain_for("big")) +
                         " --size 5MiB --count 1 --timeout 2");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.out.find("exceeds max_sample_bytes 4194304"), std::string::npos) << r.out;
}

TEST_F(Cli, VendorXmlThatDoesNotParseIsNamed) {
    const auto vendors = i2a::mw::compiled_vendors();
    I2A_CLI_NEEDS(!vendors.empty(), "no DDS vendor compiled in");
    const std::string xml = write_file("vendor.xml", "<?xml version=\"1.0\"?>\n<profiles>\n  <participant>\n</profiles>\n");
    const std::string path = write_file("xml.yaml", "transport:\n  vendor_xml: vendor.xml\n");
    for (const auto& vendor : vendors) {
        const Result r = i2a("ping --config " + path + " --vendor " + vendor + " --count 1 --timeout 2");
        EXPECT_NE(r.code, 0) << vendor;
        EXPECT_NE(r.out.find(xml + ":"), std::string::npos) << r.out;
        EXPECT_NE(r.out.find("vendor XML does not parse"), std::string::npos) << r.out;
    }
}


}  // namespace
