// Unit tests of the middleware's YAML configuration (pure parsing; no participant is created).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/middleware/status.hpp"
#include "test_support.hpp"

namespace i2a::mw {
namespace {

using namespace std::chrono_literals;

std::string any_vendor() { return compiled_vendors().empty() ? "none" : compiled_vendors().front(); }

// Expects `text` to be refused with an error naming `line` and containing each of `parts`.
void expect_error(const std::string& text, int line, std::initializer_list<std::string> parts) {
    try {
        (void)parse_middleware_config(text, "scenario.yaml");
        ADD_FAILURE() << "accepted:\n" << text;
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.file(), "scenario.yaml") << what;
        EXPECT_EQ(e.line(), line) << what;
        EXPECT_EQ(what.rfind("scenario.yaml:" + std::to_string(line) + ": ", 0), 0u) << what;
        for (const auto& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "missing '" << p << "' in: " << what;
    }
}

class ConfigYaml : public ::testing::Test {
protected:
    void SetUp() override {
        if (compiled_vendors().empty()) I2A_CANNOT_RUN("no DDS backend compiled in");
    }
};

// The default vendor is one the build has, whichever vendors that is.
TEST_F(ConfigYaml, TheDefaultVendorIsCompiledIn) {
    EXPECT_TRUE(has_vendor(TransportConfig{}.vendor)) << TransportConfig{}.vendor;
    EXPECT_EQ(parse_middleware_config("transport: {domain: 3}\n", "scenario.yaml").transport.vendor,
              TransportConfig{}.vendor);
    if (has_vendor("cyclonedds")) {
        EXPECT_EQ(default_vendor(), "cyclonedds");
    }
}

// A CI build that lost a vendor would register fewer tests, and none of them would fail.
TEST(Build, CiBuildsBothVendors) {
    if (!test::in_ci()) GTEST_SKIP() << "checked in CI (CI=true) only";
    EXPECT_TRUE(has_vendor("cyclonedds")) << "the CI build found no Cyclone DDS";
    EXPECT_TRUE(has_vendor("fastdds")) << "the CI build found no Fast DDS (or no fastddsgen)";
}

TEST_F(ConfigYaml, EmptyFileGivesTheProjectDefaults) {
    const MiddlewareConfig c = parse_middleware_config("", "scenario.yaml");
    EXPECT_EQ(c.transport.domain_id, 0);
    EXPECT_EQ(c.qos.for_topic(MessageKind::Instruction).durability, Durability::TransientLocal);
    EXPECT_EQ(c.qos.for_topic(MessageKind::StopEvent).history, HistoryKind::KeepAll);
    EXPECT_EQ(c.qos.for_topic(MessageKind::Status).reliability, Reliability::BestEffort);
    EXPECT_EQ(c.qos.for_topic(MessageKind::Chat).lifespan, std::optional<std::chrono::nanoseconds>(10s));
    EXPECT_EQ(c.qos.for_topic(MessageKind::Observation).depth, 1);
}

TEST_F(ConfigYaml, FullFileIsParsed) {
    const std::string vendor = any_vendor();
    const std::string text = "name: cooking\n"
                             "agents: [{id: a, controller: {size: tiny}}]\n"  // other components' keys are ignored
                             "transport:\n"
                             "  vendor: " + vendor + "\n"
                             "  domain: 42\n"
                             "  vendor_xml: xml/profiles.xml\n"
                             "  network:\n"
                             "    interfaces: [lo]\n"
                             "    multicast: false\n"
                             "    initial_peers: [127.0.0.1, 10.0.0.2]\n"
                             "    max_participant_index: 40\n"
                             "    shared_memory: true\n"
                             "qos:\n"
                             "  profiles:\n"
                             "    fast_frames:\n"
                             "      base: observation\n"
                             "      reliability: best_effort\n"
                             "      deadline: 50ms\n"
                             "      max_sample_bytes: 256KiB\n"
                             "  topics:\n"
                             "    observation: fast_frames\n"
                             "    chat: {depth: 8, history: keep_last, lifespan: 1.5s, partitions: [kitchen/all]}\n"
                             "    status: {liveliness: manual_by_topic, lease: 2s}\n";
    const MiddlewareConfig c = parse_middleware_config(text, "cfg/scenario.yaml");
    EXPECT_EQ(c.transport.vendor, vendor);
    EXPECT_EQ(c.transport.domain_id, 42);
    EXPECT_EQ(c.transport.vendor_xml_file, "cfg/xml/profiles.xml");  // relative to the YAML file
    EXPECT_EQ(c.transport.network.interfaces, std::vector<std::string>{"lo"});
    EXPECT_FALSE(c.transport.network.multicast);
    EXPECT_EQ(c.transport.network.initial_peers, (std::vector<std::string>{"127.0.0.1", "10.0.0.2"}));
    EXPECT_EQ(c.transport.network.max_participant_index, 40);
    EXPECT_TRUE(c.transport.network.shared_memory);
    EXPECT_FALSE(NetworkConfig{}.shared_memory);

    const QosProfile& obs = c.qos.for_topic(MessageKind::Observation);
    EXPECT_EQ(obs.name, "fast_frames");
    EXPECT_EQ(obs.reliability, Reliability::BestEffort);
    EXPECT_EQ(obs.deadline, std::optional<std::chrono::nanoseconds>(50ms));
    EXPECT_EQ(obs.max_sample_bytes, 256u * 1024u);
    EXPECT_EQ(obs.depth, 1);  // inherited from the observation base

    const QosProfile& chat = c.qos.for_topic(MessageKind::Chat);
    EXPECT_EQ(chat.history, HistoryKind::KeepLast);
    EXPECT_EQ(chat.depth, 8);
    EXPECT_EQ(chat.lifespan, std::optional<std::chrono::nanoseconds>(1500ms));
    EXPECT_EQ(chat.partitions, std::vector<std::string>{"kitchen/all"});
    EXPECT_EQ(chat.reliability, Reliability::Reliable);  // the chat default, not overridden

    const QosProfile& status = c.qos.for_topic(MessageKind::Status);
    EXPECT_EQ(status.liveliness, LivelinessKind::ManualByTopic);
    EXPECT_EQ(status.lease, std::optional<std::chrono::nanoseconds>(2s));
    EXPECT_EQ(status.reliability, Reliability::BestEffort);
    EXPECT_EQ(c.qos.for_topic(MessageKind::Action).name, "action");  // untouched topics keep defaults
}

TEST_F(ConfigYaml, MalformedYamlNamesFileAndLine) {
    expect_error("transport:\n  vendor: [unclosed\n  domain: 1\n", 3, {"malformed YAML"});
}

TEST_F(ConfigYaml, UnknownQosKeyNamesFileLineAndKey) {
    expect_error("qos:\n  topics:\n    chat:\n      depth: 4\n      relyability: reliable\n", 5,
                 {"qos.topics.chat.relyability", "unknown key", "reliability"});
}

TEST_F(ConfigYaml, AnUnknownTopLevelSectionIsNamedNotIgnored) {
    expect_error("agents: []\ntransprot:\n  vendor: fastdds\n", 2, {"'transprot'", "unknown section", "transport"});
}

TEST_F(ConfigYaml, UnknownTopicAndProfileAreNamed) {
    expect_error("qos:\n  topics:\n    telemetry: {depth: 2}\n", 3, {"qos.topics.telemetry", "unknown topic"});
    expect_error("qos:\n  topics:\n    action: turbo\n", 3, {"qos.topics.action", "unknown QoS profile 'turbo'"});
    expect_error("qos:\n  profiles:\n    p: {base: nope}\n", 3, {"qos.profiles.p.base", "unknown base profile 'nope'"});
}

TEST_F(ConfigYaml, BadValuesAreNamed) {
    expect_error("qos:\n  topics:\n    chat: {lifespan: 5}\n", 3, {"qos.topics.chat.lifespan", "duration"});
    expect_error("qos:\n  topics:\n    chat: {depth: 0}\n", 3, {"qos.topics.chat.depth", "out of range"});
    expect_error("qos:\n  topics:\n    chat: {history: keep_some}\n", 3, {"keep_some", "keep_last, keep_all"});
    expect_error("qos:\n  topics:\n    chat: {max_sample_bytes: 2TB}\n", 3, {"max_sample_bytes", "byte count"});
    expect_error("transport:\n  network:\n    multicast: perhaps\n", 3, {"transport.network.multicast", "true or false"});
    expect_error("transport:\n  network:\n    shared_memory: 2\n", 3, {"transport.network.shared_memory", "true or false"});
}

TEST_F(ConfigYaml, DomainOutOfRangeIsRefused) {
    expect_error("transport:\n  domain: 233\n", 2, {"transport.domain", "out of range [0, 232]"});
    expect_error("transport:\n  domain: -1\n", 2, {"transport.domain"});
}

TEST_F(ConfigYaml, UnknownVendorListsTheCompiledInOnes) {
    std::vector<std::string> parts{"transport.vendor", "unknown DDS vendor 'rti'"};
    for (const auto& v : compiled_vendors()) parts.push_back(v);
    try {
        (void)parse_middleware_config("transport:\n  vendor: rti\n", "scenario.yaml");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.line(), 2);
        for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
}

TEST_F(ConfigYaml, QosTheVendorLacksNamesFieldAndVendor) {
    const std::string vendor = any_vendor();
    expect_error("transport: {vendor: " + vendor + "}\nqos:\n  topics:\n    instruction:\n      durability: persistent\n",
                 5, {"qos.topics.instruction", "durability", vendor});
}

TEST_F(ConfigYaml, LoadFileReportsMissingFile) {
    try {
        (void)load_middleware_config("does/not/exist.yaml");
        FAIL();
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("does/not/exist.yaml"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST_F(ConfigYaml, LoadFileReadsARealFile) {
    const auto dir = std::filesystem::temp_directory_path() / ("i2a-config-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto path = (dir / "s.yaml").string();
    std::ofstream(path) << "transport:\n  domain: 7\n  vendor_xml: vendor.xml\n";
    const MiddlewareConfig c = load_middleware_config(path);
    EXPECT_EQ(c.transport.domain_id, 7);
    EXPECT_EQ(c.transport.vendor_xml_file, (dir / "vendor.xml").string());
    std::filesystem::remove_all(dir);
}

TEST(WriteResult, MessagesAreSelfContained) {
    WriteResult r;
    r.status = WriteStatus::TooLarge;
    r.size_bytes = 5000000;
    r.limit_bytes = 4194304;
    EXPECT_FALSE(r);
    EXPECT_EQ(r.message(), "sample of 5000000 bytes exceeds max_sample_bytes 4194304");
    EXPECT_TRUE(WriteResult{});
}

TEST(SizeBound, CoversThePayload) {
    msg::Observation o;
    o.agent_id = "a";
    const std::size_t empty = serialized_size_bound(o);
    o.image_data.resize(150 * 1024);
    o.features.resize(10);
    EXPECT_EQ(serialized_size_bound(o), empty + 150 * 1024 + 40);
    EXPECT_LT(empty, 200u);
}

}  // namespace
}  // namespace i2a::mw
