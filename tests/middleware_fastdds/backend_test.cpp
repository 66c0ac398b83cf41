// Conformance, Fast DDS only: what the Fast DDS backend promises beyond the common contract —
// takes that reuse the caller's buffers, concurrent writes on one writer, no false "nothing
// available" after read(), more instances and samples than Fast DDS's defaults allow, the network
// section, vendor XML, and errors that name the vendor (the application's own entities next to
// i2a's: host_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

mw::TransportConfig fast() { return test_transport("fastdds"); }

mw::QosProfile keep_all() {
    mw::QosProfile q;
    q.name = "test_keep_all";
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

// A temporary folder for files the test writes, removed at the end.
class TempDir {
public:
    TempDir() : path_(std::filesystem::temp_directory_path() / ("i2a-fastdds-" + std::to_string(::getpid()))) {
        std::filesystem::create_directories(path_);
    }
    ~TempDir() { std::filesystem::remove_all(path_); }
    std::string write(const std::string& name, const std::string& text) const {
        const auto file = path_ / name;
        std::ofstream(file) << text;
        return file.string();
    }

private:
    std::filesystem::path path_;
};

// A Fast DDS writer participant and reader participant with one endpoint each on `topic`.
template <class T>
struct Link {
    Link(const mw::QosProfile& qos, const std::string& topic, const mw::TransportConfig& transport = fast())
        : pub(transport),
          sub(transport),
          reader(sub.create_reader<T>(qos, topic)),
          writer(pub.create_writer<T>(qos, topic)) {}
    /// Both sides see each other.
    bool matched() const { return reader.wait_for_matched(1, 10s) && writer.wait_for_matched(1, 10s); }
    /// One stop event of `step` goes from the writer to the reader unchanged.
    void expect_stop_event_delivered(std::uint64_t step) {
        ASSERT_TRUE(writer.write(full_stop_event(step)));
        ASSERT_TRUE(reader.wait_for_data(10s));
        msg::StopEvent got;
        ASSERT_TRUE(reader.take_one(got));
        expect_same(got, full_stop_event(step));
    }

    mw::Participant pub;
    mw::Participant sub;
    mw::Reader<T> reader;
    mw::Writer<T> writer;
};

class FastDds : public ::testing::Test {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR("fastdds");
    }
};

TEST_F(FastDds, TakeReusesTheCallersBuffers) {
    Link<msg::Observation> link(keep_all(), test_topic("obs"));
    ASSERT_TRUE(link.matched());
    msg::Observation frame = full_observation(1);
    frame.image_data.assign(150 * 1024, 1);
    for (std::uint64_t step = 1; step <= 3; ++step) {
        frame.step = step;
        frame.image_data[0] = static_cast<std::uint8_t>(step);
        ASSERT_TRUE(link.writer.write(frame));
    }
    msg::Observation out;
    const std::uint8_t* buffer = nullptr;
    for (std::uint64_t step = 1; step <= 3; ++step) {
        ASSERT_TRUE(eventually([&] { return link.reader.take_one(out); })) << "step " << step;
        EXPECT_EQ(out.step, step);
        EXPECT_EQ(out.image_data.size(), 150u * 1024);
        EXPECT_EQ(out.image_data[0], step);
        if (buffer != nullptr) {
            EXPECT_EQ(out.image_data.data(), buffer) << "take reallocated the image at step " << step;
        }
        buffer = out.image_data.data();
    }
}

// Each thread writes its own agent; a late joiner of a transient-local keep-last 1 writer then
// finds exactly one instance per agent, holding that agent's last sample. A key computed from a
// buffer shared between threads would scatter samples over extra, garbled instances.
TEST_F(FastDds, ConcurrentWritesOnOneWriterKeepTheirInstances) {
    mw::Participant pub(fast());
    mw::QosProfile q;
    q.name = "test_latched";
    q.durability = mw::Durability::TransientLocal;
    auto writer = pub.create_writer<msg::Instruction>(q, test_topic("latched"));
    constexpr int threads = 4;
    constexpr int per_thread = 300;
    std::vector<std::thread> workers;
    std::atomic<int> refused{0};
    for (int t = 0; t < threads; ++t) {
        workers.emplace_back([&, t] {
            msg::Instruction s = full_instruction(static_cast<std::uint64_t>(t));
            s.agent_id = "agent_" + std::string(40, static_cast<char>('a' + t));  // distinct keys, same length
            for (int i = 1; i <= per_thread; ++i) {
                s.instruction_id = static_cast<std::uint64_t>(i);
                if (!writer.write(s)) ++refused;
            }
        });
    }
    for (auto& w : workers) w.join();
    EXPECT_EQ(refused.load(), 0);

    mw::Participant sub(fast());
    auto reader = sub.create_reader<msg::Instruction>(q, test_topic("latched"));
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    std::vector<msg::Instruction> got;
    ASSERT_TRUE(eventually([&] {
        auto more = reader.take();
        got.insert(got.end(), more.begin(), more.end());
        return got.size() >= static_cast<std::size_t>(threads);
    }));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    auto more = reader.take();
    got.insert(got.end(), more.begin(), more.end());
    ASSERT_EQ(got.size(), static_cast<std::size_t>(threads));
    std::set<std::string> agents;
    for (const auto& s : got) {
        agents.insert(s.agent_id);
        EXPECT_EQ(s.instruction_id, static_cast<std::uint64_t>(per_thread)) << s.agent_id;
        EXPECT_EQ(s.embedding, full_instruction(0).embedding) << s.agent_id;
    }
    EXPECT_EQ(agents.size(), static_cast<std::size_t>(threads));
}

TEST_F(FastDds, ReadNeverHidesSamplesFromWaitForData) {
    Link<msg::ChatMessage> link(keep_all(), test_topic("chat"));
    ASSERT_TRUE(link.matched());
    for (std::uint64_t i = 1; i <= 3; ++i) {
        msg::ChatMessage m = full_chat(i);
        ASSERT_TRUE(link.writer.write(m));
    }
    ASSERT_TRUE(eventually([&] { return link.reader.read().size() == 3; }));
    // read() marked them as read; they are still there, so waiting must not block.
    EXPECT_TRUE(link.reader.wait_for_data(0s));
    EXPECT_EQ(link.reader.take().size(), 3u);
    EXPECT_FALSE(link.reader.wait_for_data(0s));
}

// Fast DDS's defaults cap a reader at 10 instances and one read at 32 samples.
TEST_F(FastDds, ManyAgentsAndLongHistoriesAreAllReadable) {
    Link<msg::Observation> obs(mw::default_qos(mw::MessageKind::Observation), test_topic("obs"));
    Link<msg::ChatMessage> chat(keep_all(), test_topic("chat"));
    ASSERT_TRUE(obs.matched());
    ASSERT_TRUE(chat.matched());
    constexpr std::size_t agents = 40;
    constexpr std::size_t messages = 100;
    for (std::size_t i = 0; i < agents; ++i) ASSERT_TRUE(obs.writer.write(full_observation(i)));
    for (std::size_t i = 0; i < messages; ++i) ASSERT_TRUE(chat.writer.write(full_chat(i)));
    ASSERT_TRUE(obs.writer.wait_for_acknowledgments(10s));
    ASSERT_TRUE(chat.writer.wait_for_acknowledgments(10s));
    EXPECT_EQ(obs.reader.read().size(), agents);
    EXPECT_EQ(chat.reader.read().size(), messages);
    EXPECT_EQ(obs.reader.take().size(), agents);
    EXPECT_EQ(chat.reader.take().size(), messages);
}

TEST_F(FastDds, LongAgentIdsAreDistinctInstances) {
    Link<msg::Action> link(mw::default_qos(mw::MessageKind::Action), test_topic("action"));  // keyed, keep-last 1
    ASSERT_TRUE(link.matched());
    msg::Action a = full_action(1);
    msg::Action b = full_action(2);
    a.agent_id = std::string(600, 'z') + "a";
    b.agent_id = std::string(600, 'z') + "b";
    ASSERT_TRUE(link.writer.write(a));
    ASSERT_TRUE(link.writer.write(b));
    std::set<std::string> ids;
    EXPECT_TRUE(eventually([&] {
        for (const auto& s : link.reader.take()) ids.insert(s.agent_id);
        return ids.size() >= 2;
    }));
    EXPECT_EQ(ids, (std::set<std::string>{a.agent_id, b.agent_id}));
}

TEST_F(FastDds, OneTopicNameCannotCarryTwoTypes) {
    mw::Participant p(fast());
    auto w = p.create_writer<msg::Action>(keep_all(), test_topic("shared"));
    try {
        auto r = p.create_reader<msg::Observation>(keep_all(), test_topic("shared"));
        FAIL() << "a second type on the same topic was accepted";
    } catch (const TransportError& e) {
        EXPECT_NE(std::string(e.what()).find("fastdds"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("i2a::Action"), std::string::npos) << e.what();
    }
}

TEST_F(FastDds, QosTheBackendLacksIsNamed) {
    const mw::QosCheck check = mw::qos_check_for("fastdds");
    mw::QosProfile q;
    q.durability = mw::Durability::Persistent;
    ASSERT_TRUE(check(q).has_value());
    EXPECT_NE(check(q)->find("durability"), std::string::npos) << *check(q);
    EXPECT_NE(check(q)->find("fastdds"), std::string::npos) << *check(q);
    q = mw::QosProfile{};
    q.deadline = 0ms;
    ASSERT_TRUE(check(q).has_value());
    EXPECT_NE(check(q)->find("deadline"), std::string::npos) << *check(q);
    EXPECT_FALSE(check(mw::default_qos(mw::MessageKind::Status)).has_value());
}

// ---- network section ----

TEST_F(FastDds, LoopbackUnicastOnlyWorks) {
    mw::TransportConfig t = fast();
    t.network.interfaces = {"lo"};
    t.network.multicast = false;
    t.network.max_participant_index = 8;
    Link<msg::StopEvent> link(keep_all(), test_topic("stop"), t);
    ASSERT_TRUE(link.matched());
    link.expect_stop_event_delivered(5);
}

// Fast DDS's shared-memory segments this process has mapped.
std::size_t shared_memory_mappings() {
    std::ifstream maps("/proc/self/maps");
    std::size_t n = 0;
    for (std::string line; std::getline(maps, line);) n += line.find("/dev/shm/fastrtps_") != std::string::npos;
    return n;
}

TEST_F(FastDds, SharedMemoryIsUsedOnlyWhenTheNetworkSectionAsksForIt) {
    const std::size_t before = shared_memory_mappings();
    for (const bool shm : {false, true}) {
        mw::TransportConfig t = fast();
        t.network.shared_memory = shm;
        Link<msg::StopEvent> link(keep_all(), test_topic(shm ? "stop_shm" : "stop_udp"), t);
        ASSERT_TRUE(link.matched());
        link.expect_stop_event_delivered(5);
        if (shm) {
            EXPECT_GT(shared_memory_mappings(), before) << "shared_memory: true maps Fast DDS's segments";
        } else {
            EXPECT_EQ(shared_memory_mappings(), before) << "the default, shared_memory: false, maps none";
        }
    }
}

TEST_F(FastDds, UnknownInterfaceIsNamed) {
    mw::TransportConfig t = fast();
    t.network.interfaces = {"nosuch0"};
    try {
        mw::Participant p(t);
        FAIL() << "an unknown interface was accepted";
    } catch (const TransportError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("fastdds"), std::string::npos) << what;
        EXPECT_NE(what.find("nosuch0"), std::string::npos) << what;
        EXPECT_NE(what.find("interfaces"), std::string::npos) << what;
    }
}

TEST_F(FastDds, UnresolvablePeerIsNamed) {
    mw::TransportConfig t = fast();
    t.network.initial_peers = {"peer.invalid"};
    try {
        mw::Participant p(t);
        FAIL() << "an unresolvable peer was accepted";
    } catch (const TransportError& e) {
        EXPECT_NE(std::string(e.what()).find("peer.invalid"), std::string::npos) << e.what();
    }
}

// ---- vendor XML ----

TEST_F(FastDds, VendorXmlFastDdsRejectsIsOneClearError) {
    TempDir dir;
    mw::TransportConfig t = fast();
    // Well-formed XML, but not a Fast DDS profiles file.
    t.vendor_xml_file = dir.write("bad.xml",
                                  "<dds><profiles><participant profile_name=\"p\"><rtps><no_such_setting>1"
                                  "</no_such_setting></rtps></participant></profiles></dds>\n");
    try {
        mw::Participant p(t);
        FAIL() << "Fast DDS accepted an invalid profiles file";
    } catch (const TransportError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("fastdds"), std::string::npos) << what;
        EXPECT_NE(what.find(t.vendor_xml_file), std::string::npos) << what;
    }
}

// The file's default data_writer / data_reader profiles are the base of every endpoint, under the
// YAML fields. Exclusive ownership and its strength are not YAML fields: from the XML, a reader
// hears only the stronger of two writers of the same agent; without the files it hears both.
TEST_F(FastDds, VendorXmlDefaultProfilesApply) {
    TempDir dir;
    const auto profiles = [&](const std::string& name, int strength) {
        return dir.write(name + ".xml", R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <participant profile_name="i2a_test_)" + name + R"(_participant" is_default_profile="true">
      <rtps><name>from-xml</name></rtps>
    </participant>
    <data_writer profile_name="i2a_test_)" + name + R"(_writer" is_default_profile="true">
      <qos>
        <ownership><kind>EXCLUSIVE</kind></ownership>
        <ownershipStrength><value>)" + std::to_string(strength) + R"(</value></ownershipStrength>
      </qos>
    </data_writer>
    <data_reader profile_name="i2a_test_)" + name + R"(_reader" is_default_profile="true">
      <qos><ownership><kind>EXCLUSIVE</kind></ownership></qos>
    </data_reader>
  </profiles>
</dds>
)");
    };
    // The strong writer speaks first, then the weak one: exclusive ownership keeps the strong one.
    const auto senders_heard = [&](const mw::TransportConfig& strong, const mw::TransportConfig& weak,
                                   const std::string& topic) {
        mw::Participant a(strong);
        mw::Participant b(weak);
        mw::Participant sub(strong);
        auto reader = sub.create_reader<msg::Instruction>(keep_all(), topic);
        auto wa = a.create_writer<msg::Instruction>(keep_all(), topic);
        auto wb = b.create_writer<msg::Instruction>(keep_all(), topic);
        EXPECT_TRUE(reader.wait_for_matched(2, 10s));
        EXPECT_TRUE(wa.wait_for_matched(1, 10s));
        EXPECT_TRUE(wb.wait_for_matched(1, 10s));
        msg::Instruction s = full_instruction(1);
        s.planner = "strong";
        for (int i = 0; i < 5; ++i) EXPECT_TRUE(wa.write(s));
        EXPECT_TRUE(wa.wait_for_acknowledgments(10s));
        s.planner = "weak";
        for (int i = 0; i < 5; ++i) EXPECT_TRUE(wb.write(s));
        EXPECT_TRUE(wb.wait_for_acknowledgments(10s));
        std::set<std::string> heard;
        for (const auto& got : reader.take()) heard.insert(got.planner);
        return heard;
    };
    EXPECT_EQ(senders_heard(fast(), fast(), test_topic("shared")), (std::set<std::string>{"strong", "weak"}));
    mw::TransportConfig strong = fast();
    strong.vendor_xml_file = profiles("strong", 10);
    mw::TransportConfig weak = fast();
    weak.vendor_xml_file = profiles("weak", 1);
    EXPECT_EQ(senders_heard(strong, weak, test_topic("exclusive")), (std::set<std::string>{"strong"}));
}

}  // namespace
}  // namespace i2a::test
