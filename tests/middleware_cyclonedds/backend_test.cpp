// Conformance, Cyclone DDS only: what the backend does beyond the vendor-neutral contract, with
// real participants (living next to the application's own Cyclone entities: host_test.cpp). Each test uses its own domain id (from its name) and topics (from the pid).
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

const std::string cyclone = "cyclonedds";

mw::QosProfile keep_all() {
    mw::QosProfile q;
    q.name = "keep_all";
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

// What constructing a participant from `t` throws, or nullopt when it succeeds.
std::optional<std::string> transport_error(const mw::TransportConfig& t) {
    try {
        mw::Participant p(t);
        return std::nullopt;
    } catch (const TransportError& e) {
        return std::string(e.what());
    }
}

bool contains(const std::string& haystack, const std::string& needle) {
    return haystack.find(needle) != std::string::npos;
}

class CycloneBackend : public ::testing::Test {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR(cyclone);
        dir_ =
            std::filesystem::temp_directory_path() / ("i2a-cyclonedds-" + std::to_string(::getpid()) + "-" +
                                                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
        std::filesystem::create_directories(dir_);
    }
    void TearDown() override {
        if (!dir_.empty()) std::filesystem::remove_all(dir_);
    }

    std::string write_file(const std::string& name, const std::string& text) const {
        const std::string path = (dir_ / name).string();
        std::ofstream(path) << text;
        return path;
    }

    std::filesystem::path dir_;
};

// ---- one Cyclone domain per id and process, shared by participants ----

TEST_F(CycloneBackend, ParticipantsOfOneDomainShareItAndDeliverLocally) {
    const std::string topic = test_topic("observation");
    mw::TransportConfig unicast = test_transport(cyclone);
    unicast.network.multicast = false;
    {
        mw::Participant pub(test_transport(cyclone));
        mw::Participant sub(test_transport(cyclone));
        auto reader = sub.create_reader<msg::Observation>(keep_all(), topic);
        auto writer = pub.create_writer<msg::Observation>(keep_all(), topic);
        ASSERT_TRUE(reader.wait_for_matched(1, 10s));
        ASSERT_TRUE(writer.write(full_observation(1)));
        ASSERT_TRUE(reader.wait_for_data(10s));
        const auto got = reader.take_one();
        ASSERT_TRUE(got.has_value());
        expect_same(*got, full_observation(1));

        // Cyclone runs one configuration per domain and process: a different one is refused.
        const auto refused = transport_error(unicast);
        ASSERT_TRUE(refused.has_value()) << "a second network configuration for a domain in use was accepted";
        EXPECT_TRUE(contains(*refused, "cyclonedds")) << *refused;
        EXPECT_TRUE(contains(*refused, "domain " + std::to_string(unicast.domain_id))) << *refused;
        EXPECT_TRUE(contains(*refused, "already in use")) << *refused;
    }
    // The domain went with its last participant: the other configuration is fine now.
    EXPECT_EQ(transport_error(unicast), std::nullopt);
}

// ---- configuration Cyclone refuses: one error naming the vendor, the source and the reason ----

TEST_F(CycloneBackend, AnUnknownInterfaceNamesVendorDomainAndInterface) {
    mw::TransportConfig t = test_transport(cyclone);
    t.network.interfaces = {"no_such_if0"};
    const auto refused = transport_error(t);
    ASSERT_TRUE(refused.has_value());
    EXPECT_TRUE(contains(*refused, "cyclonedds: cannot create domain " + std::to_string(t.domain_id))) << *refused;
    EXPECT_TRUE(contains(*refused, "transport.network")) << *refused;
    EXPECT_TRUE(contains(*refused, "no_such_if0")) << *refused;
}

TEST_F(CycloneBackend, AWellFormedVendorXmlCycloneRefusesNamesTheFile) {
    mw::TransportConfig t = test_transport(cyclone);
    t.vendor_xml_file =
        write_file("cyclone.xml",
                   "<CycloneDDS><Domain><General><AllowMulticast>sometimes</AllowMulticast></General></Domain>"
                   "</CycloneDDS>\n");
    const auto refused = transport_error(t);
    ASSERT_TRUE(refused.has_value());
    EXPECT_TRUE(contains(*refused, "cyclonedds: cannot create domain " + std::to_string(t.domain_id))) << *refused;
    EXPECT_TRUE(contains(*refused, "vendor XML file '" + t.vendor_xml_file + "'")) << *refused;
    // Which setting is wrong, Cyclone says in its log (the application's sink: see host_test.cpp).
    EXPECT_TRUE(contains(*refused, "log")) << *refused;
    // Nothing is left behind: a good configuration for the same domain works right after.
    EXPECT_EQ(transport_error(test_transport(cyclone)), std::nullopt);
}

// Cyclone traces the configuration it ended up with, one line per setting.
std::string traced_setting(const std::string& trace_file, const std::string& setting) {
    std::ifstream in(trace_file);
    std::string line;
    while (std::getline(in, line)) {
        const auto at = line.find("config: Domain/" + setting + "/#text: ");
        if (at != std::string::npos) return line.substr(at);
    }
    return "";
}

TEST_F(CycloneBackend, VendorXmlAppliesOverTheNetworkSection) {
    const std::string trace = (dir_ / "trace.log").string();
    mw::TransportConfig t = test_transport(cyclone);
    t.network.multicast = true;            // overridden by the file below
    t.network.max_participant_index = 17;  // not in the file: stays
    t.vendor_xml_file = write_file("cyclone.xml",
                                   "<CycloneDDS><Domain><General><AllowMulticast>false</AllowMulticast></General>"
                                   "<Tracing><Verbosity>config</Verbosity><OutputFile>" +
                                       trace + "</OutputFile></Tracing></Domain></CycloneDDS>\n");
    { mw::Participant p(t); }
    EXPECT_TRUE(contains(traced_setting(trace, "General/AllowMulticast"), ": false "))
        << traced_setting(trace, "General/AllowMulticast");
    EXPECT_TRUE(contains(traced_setting(trace, "Discovery/MaxAutoParticipantIndex"), ": 17 "))
        << traced_setting(trace, "Discovery/MaxAutoParticipantIndex");
}

// ---- readers ----

TEST_F(CycloneBackend, DisposeNoticesAreConsumedAndSkipped) {
    mw::Participant sub(test_transport(cyclone));
    const std::string topic = test_topic("instruction");
    auto reader = sub.create_reader<msg::Instruction>(keep_all(), topic);
    std::uint64_t notified = 0;
    {
        mw::Participant pub(test_transport(cyclone));
        auto writer = pub.create_writer<msg::Instruction>(keep_all(), topic);
        ASSERT_TRUE(reader.wait_for_matched(1, 10s));
        ASSERT_TRUE(writer.write(full_instruction(1)));
        ASSERT_TRUE(reader.wait_for_data(10s));
        ASSERT_TRUE(reader.take_one().has_value());
        notified = reader.counters().data_available;
    }
    // The writer left: its instance is disposed and unregistered, which reaches the reader as a
    // sample without data (data-available fires). Neither take, read nor waits may return it.
    ASSERT_TRUE(
        eventually([&] { return reader.counters().matched == 0 && reader.counters().data_available > notified; }));
    EXPECT_TRUE(reader.read().empty());
    EXPECT_FALSE(reader.wait_for_data(100ms));
    EXPECT_FALSE(reader.take_one().has_value());

    // And the reader goes on with the next writer.
    mw::Participant pub(test_transport(cyclone));
    auto writer = pub.create_writer<msg::Instruction>(keep_all(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.write(full_instruction(2)));
    ASSERT_TRUE(reader.wait_for_data(10s));
    const auto got = reader.take_one();
    ASSERT_TRUE(got.has_value());
    expect_same(*got, full_instruction(2));
}

// A Cyclone publisher and subscriber on a topic of observations of their own.
struct ObservationLink {
    mw::Participant pub{test_transport(cyclone)};
    mw::Participant sub{test_transport(cyclone)};
    std::string topic = test_topic("observation");
    mw::Reader<msg::Observation> reader = sub.create_reader<msg::Observation>(keep_all(), topic);
    mw::Writer<msg::Observation> writer = pub.create_writer<msg::Observation>(keep_all(), topic);
};

TEST_F(CycloneBackend, TakeReusesTheCallersBuffers) {
    ObservationLink link;
    auto& reader = link.reader;
    auto& writer = link.writer;
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    msg::Observation frame = full_observation(1);
    frame.image_data.assign(224 * 224 * 3, 7);
    ASSERT_TRUE(writer.write(frame));
    msg::Observation got;
    ASSERT_TRUE(eventually([&] { return reader.take_one(got); }));
    const std::uint8_t* image = got.image_data.data();
    const float* features = got.features.data();
    const char* text = got.text_state.data();

    for (std::uint64_t step = 2; step <= 4; ++step) {
        frame.step = step;
        frame.image_data.assign(frame.image_data.size(), static_cast<std::uint8_t>(step));
        ASSERT_TRUE(writer.write(frame));
        ASSERT_TRUE(eventually([&] { return reader.take_one(got); }));
        expect_same(got, frame);
        EXPECT_EQ(got.image_data.data(), image) << "the image buffer was reallocated";
        EXPECT_EQ(got.features.data(), features) << "the features buffer was reallocated";
        EXPECT_EQ(got.text_state.data(), text) << "the text buffer was reallocated";
    }
}

// Observations are deserialised straight into the caller's image vector (grown to the sample's serialised
// size first, then trimmed): images of every size, and none, arrive intact in one reused sample.
TEST_F(CycloneBackend, TakeDeserialisesImagesInPlaceWhateverTheirSize) {
    ObservationLink link;
    auto& reader = link.reader;
    auto& writer = link.writer;
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    msg::Observation got;
    const std::size_t sizes[] = {224 * 224 * 3, 3, 0, 64 * 64 * 3, 224 * 224 * 3 + 1, 0, 1};
    const std::uint8_t* image = nullptr;
    std::size_t largest = 0;
    std::uint64_t step = 0;
    for (const std::size_t size : sizes) {
        msg::Observation frame = full_observation(++step);
        frame.image_data.resize(size);
        for (std::size_t i = 0; i < size; ++i) frame.image_data[i] = static_cast<std::uint8_t>(i * 31 + step);
        const msg::Observation sent = frame;  // what was sent, kept apart from the lent sample
        ASSERT_TRUE(writer.write(frame));
        ASSERT_TRUE(eventually([&] { return reader.take_one(got); }));
        expect_same(got, sent);
        ASSERT_EQ(got.image_data.size(), size);
        // Only a larger sample than any before may move the buffer.
        if (step == 1 || size > largest) {
            image = got.image_data.data();
            largest = size;
        } else {
            EXPECT_EQ(got.image_data.data(), image) << "image of " << size << " B";
        }
    }
    // A sample lost to nothing: the reader is empty afterwards and the last sample stays as taken.
    EXPECT_FALSE(reader.take_one(got));
    EXPECT_EQ(got.image_data.size(), 1u);
}

TEST_F(CycloneBackend, ReadAndWaitSeeEveryCachedSample) {
    mw::Participant pub(test_transport(cyclone));
    mw::Participant sub(test_transport(cyclone));
    const std::string topic = test_topic("chat");
    auto reader = sub.create_reader<msg::ChatMessage>(keep_all(), topic);
    auto writer = pub.create_writer<msg::ChatMessage>(keep_all(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    constexpr std::uint64_t count = 300;  // more than any fixed batch the backend reads in
    for (std::uint64_t i = 1; i <= count; ++i) ASSERT_TRUE(writer.write(full_chat(i)));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    ASSERT_TRUE(reader.wait_for_data(10s));
    EXPECT_EQ(reader.read().size(), count);
    EXPECT_EQ(reader.read(100).size(), 100u);
    const auto taken = reader.take();
    ASSERT_EQ(taken.size(), count);
    std::set<std::uint64_t> sequence_numbers;
    for (const auto& m : taken) sequence_numbers.insert(m.sequence_number);
    EXPECT_EQ(sequence_numbers.size(), count);
    EXPECT_FALSE(reader.wait_for_data(50ms));
}

// ---- writers ----

TEST_F(CycloneBackend, ConcurrentStatusWritersKeepTheirOwnCounters) {
    mw::Participant pub(test_transport(cyclone));
    mw::Participant sub(test_transport(cyclone));
    const std::string topic = test_topic("status");
    mw::QosProfile qos = keep_all();
    auto reader = sub.create_reader<msg::AgentStatus>(qos, topic);
    auto writer = pub.create_writer<msg::AgentStatus>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));

    // Each thread lays its counters out in the C type while the other does the same.
    constexpr int per_thread = 200;
    std::atomic<int> failed{0};
    auto run = [&](const std::string& agent, std::size_t n_counters) {
        for (int i = 0; i < per_thread; ++i) {
            msg::AgentStatus s;
            s.agent_id = agent;
            s.step = static_cast<std::uint64_t>(i);
            for (std::size_t c = 0; c < n_counters; ++c) {
                s.counters.push_back({agent + "_" + std::to_string(c), static_cast<std::int64_t>(i)});
            }
            if (!writer.write(s)) ++failed;
        }
    };
    std::thread a(run, "a", 2);
    std::thread b(run, "b", 5);
    a.join();
    b.join();
    EXPECT_EQ(failed.load(), 0);
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));

    std::vector<msg::AgentStatus> got;
    ASSERT_TRUE(eventually([&] {
        auto more = reader.take();
        got.insert(got.end(), more.begin(), more.end());
        return got.size() >= 2 * per_thread;
    }));
    ASSERT_EQ(got.size(), 2u * per_thread);
    for (const auto& s : got) {
        ASSERT_EQ(s.counters.size(), s.agent_id == "a" ? 2u : 5u) << s.agent_id << " step " << s.step;
        for (std::size_t c = 0; c < s.counters.size(); ++c) {
            EXPECT_EQ(s.counters[c].name, s.agent_id + "_" + std::to_string(c));
            EXPECT_EQ(s.counters[c].value, static_cast<std::int64_t>(s.step));
        }
    }
}

// ---- QoS the vendor cannot do, found at load time ----

TEST_F(CycloneBackend, QosCheckNamesFieldAndVendor) {
    const mw::QosCheck check = mw::qos_check_for(cyclone);
    for (const auto kind : {mw::MessageKind::Observation, mw::MessageKind::Action, mw::MessageKind::Instruction,
                            mw::MessageKind::StopEvent, mw::MessageKind::Chat, mw::MessageKind::Status}) {
        EXPECT_EQ(check(mw::default_qos(kind)), std::nullopt) << mw::short_name(kind);
    }
    mw::QosProfile q;
    q.durability = mw::Durability::Transient;
    auto problem = check(q);
    ASSERT_TRUE(problem.has_value());
    EXPECT_TRUE(contains(*problem, "cyclonedds")) << *problem;
    EXPECT_TRUE(contains(*problem, "'durability' transient")) << *problem;

    q = mw::QosProfile{};
    q.deadline = 0ms;
    problem = check(q);
    ASSERT_TRUE(problem.has_value());
    EXPECT_TRUE(contains(*problem, "'deadline'")) << *problem;
    q = mw::QosProfile{};
    q.lease = -5ms;
    ASSERT_TRUE(check(q).has_value());
    q = mw::QosProfile{};
    q.max_sample_bytes = std::uint64_t{5} << 30;
    problem = check(q);
    ASSERT_TRUE(problem.has_value());
    EXPECT_TRUE(contains(*problem, "'max_sample_bytes'")) << *problem;
}

}  // namespace
}  // namespace i2a::test
