// Conformance, Fast DDS only: i2a inside an application that has its own Fast DDS participant,
// topics, writers and readers (fastddsgen's types, the DDS-layer API), log consumers and XML
// defaults. i2a participants next to the application's and on its adopted participant exchange
// samples with the application's entities both ways, and everything the application set up keeps
// working and stays as it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/log/Log.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <filesystem>
#include <fstream>
#include <mutex>

#include <i2a_fastdds_types/actionPubSubTypes.h>
#include <i2a_fastdds_types/observationPubSubTypes.h>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

namespace dds = eprosima::fastdds::dds;
using ReturnCode = eprosima::fastrtps::types::ReturnCode_t;


template <class Q>
Q keep_all_vendor(Q q) {
    q.reliability().kind = dds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = dds::VOLATILE_DURABILITY_QOS;
    q.history().kind = dds::KEEP_ALL_HISTORY_QOS;
    return q;
}

// The application: a participant with fastddsgen's Observation type registered under its i2a
// name, a topic, a writer and a reader, written as any Fast DDS program would.
struct Application {
    Application(std::int32_t domain, const std::string& topic_name) {
        participant = dds::DomainParticipantFactory::get_instance()->create_participant(domain, dds::PARTICIPANT_QOS_DEFAULT);
        EXPECT_NE(participant, nullptr);
        dds::TypeSupport type(new ::i2a::ObservationPubSubType());
        type->auto_fill_type_information(false);  // as the README asks, for Cyclone's sake
        type->auto_fill_type_object(false);
        EXPECT_EQ(type.register_type(participant), ReturnCode::RETCODE_OK);
        topic = participant->create_topic(topic_name, type.get_type_name(), dds::TOPIC_QOS_DEFAULT);
        publisher = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
        subscriber = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
        writer = publisher->create_datawriter(topic, keep_all_vendor(publisher->get_default_datawriter_qos()));
        reader = subscriber->create_datareader(topic, keep_all_vendor(subscriber->get_default_datareader_qos()));
        EXPECT_NE(writer, nullptr);
        EXPECT_NE(reader, nullptr);
    }
    Application(const Application&) = delete;
    Application& operator=(const Application&) = delete;

    void write(const std::string& agent, std::uint64_t step) {
        ::i2a::Observation o;
        o.agent_id(agent);
        o.step(step);
        o.image_data(std::vector<std::uint8_t>(100, static_cast<std::uint8_t>(step)));
        EXPECT_EQ(writer->write(&o), true);
    }
    // The (agent, step) of every sample taken within the timeout, until `want` of them came.
    std::vector<std::pair<std::string, std::uint64_t>> take(std::size_t want) {
        std::vector<std::pair<std::string, std::uint64_t>> got;
        eventually([&] {
            ::i2a::Observation o;
            dds::SampleInfo info;
            while (reader->take_next_sample(&o, &info) == ReturnCode::RETCODE_OK) {
                if (info.valid_data) got.emplace_back(o.agent_id(), o.step());
            }
            return got.size() >= want;
        });
        return got;
    }
    std::int32_t readers_matched() const {
        dds::PublicationMatchedStatus s;
        writer->get_publication_matched_status(s);
        return s.current_count;
    }
    std::int32_t writers_matched() const {
        dds::SubscriptionMatchedStatus s;
        reader->get_subscription_matched_status(s);
        return s.current_count;
    }
    // Deletes everything the way the application would; returns what Fast DDS said.
    ReturnCode close() {
        const ReturnCode contained = participant->delete_contained_entities();
        if (contained != ReturnCode::RETCODE_OK) return contained;
        const ReturnCode rc = dds::DomainParticipantFactory::get_instance()->delete_participant(participant);
        if (rc == ReturnCode::RETCODE_OK) participant = nullptr;
        return rc;
    }
    ~Application() {
        if (participant != nullptr) (void)close();
    }

    dds::DomainParticipant* participant = nullptr;
    dds::Topic* topic = nullptr;
    dds::Publisher* publisher = nullptr;
    dds::Subscriber* subscriber = nullptr;
    dds::DataWriter* writer = nullptr;
    dds::DataReader* reader = nullptr;
};

class FastDdsHost : public ::testing::Test {
protected:
    void SetUp() override { I2A_REQUIRE_VENDOR("fastdds"); }
};

TEST_F(FastDdsHost, SamplesFlowBothWaysNextToAndOnTheApplicationsParticipant) {
    const mw::TransportConfig transport = test_transport("fastdds");
    const std::string topic = test_topic("observation");
    Application app(transport.domain_id, topic);
    {
        mw::Participant next(transport);  // an i2a participant of its own, next to the application's
        // i2a numbers its participants itself: never with the id the application's holds.
        EXPECT_EQ(app.participant->get_domain_id(), transport.domain_id);
        mw::Participant adopted = mw::Participant::adopt("fastdds", reinterpret_cast<std::intptr_t>(app.participant));
        EXPECT_EQ(adopted.domain_id(), transport.domain_id);
        EXPECT_EQ(adopted.vendor(), "fastdds");
        auto next_reader = next.create_reader<msg::Observation>(keep_all_qos(), topic);
        auto next_writer = next.create_writer<msg::Observation>(keep_all_qos(), topic);
        // On the application's participant, on its topic, through its registered type support.
        auto adopted_reader = adopted.create_reader<msg::Observation>(keep_all_qos(), topic);
        auto adopted_writer = adopted.create_writer<msg::Observation>(keep_all_qos(), topic);
        // Each reader sees the three writers: the application's and both of i2a's.
        ASSERT_TRUE(next_reader.wait_for_matched(3, 10s));
        ASSERT_TRUE(adopted_reader.wait_for_matched(3, 10s));
        // And each writer sees the three readers: a volatile sample goes only to the readers its
        // writer has matched itself.
        ASSERT_TRUE(next_writer.wait_for_matched(3, 10s));
        ASSERT_TRUE(adopted_writer.wait_for_matched(3, 10s));
        ASSERT_TRUE(eventually([&] { return app.writers_matched() == 3 && app.readers_matched() == 3; }));

        app.write("app", 1);
        EXPECT_EQ(take_seen(next_reader, 1), (Seen{{"app", 1}}));
        EXPECT_EQ(take_seen(adopted_reader, 1), (Seen{{"app", 1}}));
        (void)app.take(1);  // the application hears itself too

        ASSERT_TRUE(next_writer.write(observation_of("next", 2)));
        ASSERT_TRUE(adopted_writer.write(observation_of("adopted", 3)));
        Seen heard = app.take(2);
        std::sort(heard.begin(), heard.end());
        EXPECT_EQ(heard, (Seen{{"adopted", 3}, {"next", 2}}));
        // Every field crosses the bridge to the application's type support and back.
        const msg::Observation full = observation_of("adopted", 4);
        ASSERT_TRUE(adopted_writer.write(full));
        EXPECT_EQ(app.take(1), (Seen{{"adopted", 4}}));
        msg::Observation got;
        ASSERT_TRUE(eventually([&] {
            while (next_reader.take_one(got)) {
                if (got.step == 4) return true;
            }
            return false;
        }));
        expect_same(got, full);
        ASSERT_TRUE(eventually([&] {
            while (adopted_reader.take_one(got)) {
                if (got.step == 4) return true;
            }
            return false;
        }));
        expect_same(got, full);

        // A type the application did not register: i2a's own type support goes on its participant...
        auto actions_out = adopted.create_writer<msg::Action>(keep_all_qos(), test_topic("action"));
        auto actions_in = next.create_reader<msg::Action>(keep_all_qos(), test_topic("action"));
        ASSERT_TRUE(actions_in.wait_for_matched(1, 10s));
        ASSERT_TRUE(actions_out.write(full_action(1)));
        ASSERT_TRUE(actions_in.wait_for_data(10s));
        const auto action = actions_in.take_one();
        ASSERT_TRUE(action.has_value());
        expect_same(*action, full_action(1));
        // ... and an application that registers fastddsgen's under that name afterwards is told
        // so, instead of having its topics silently bound to i2a's type support.
        dds::TypeSupport late_type(new ::i2a::ActionPubSubType());
        late_type->auto_fill_type_information(false);
        late_type->auto_fill_type_object(false);
        EXPECT_EQ(late_type.register_type(app.participant), ReturnCode::RETCODE_PRECONDITION_NOT_MET);
    }
    // i2a is gone; the application's entities work as before, and it can delete its participant
    // (Fast DDS refuses while entities of someone else remain on it).
    app.write("app", 5);
    EXPECT_EQ(app.take(1), (Seen{{"app", 5}}));
    EXPECT_EQ(app.close(), ReturnCode::RETCODE_OK);
}

// A consumer of the application's that records what Fast DDS logs.
class Recorder final : public dds::LogConsumer {
public:
    struct Shared {
        std::mutex mutex;
        std::vector<std::string> messages;
        bool has(const std::string& text) {
            std::lock_guard<std::mutex> lock(mutex);
            for (const auto& m : messages) {
                if (m.find(text) != std::string::npos) return true;
            }
            return false;
        }
    };
    explicit Recorder(Shared& shared) : shared_(shared) {}
    void Consume(const dds::Log::Entry& entry) override {
        std::lock_guard<std::mutex> lock(shared_.mutex);
        shared_.messages.push_back(entry.message);
    }

private:
    Shared& shared_;
};

class TempDir {
public:
    TempDir() : path_(std::filesystem::temp_directory_path() / ("i2a-fastdds-host-" + std::to_string(::getpid()))) {
        std::filesystem::create_directories(path_);
    }
    ~TempDir() { std::filesystem::remove_all(path_); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(path_ / name) << text;
        return (path_ / name).string();
    }

private:
    std::filesystem::path path_;
};

// The file's default profiles shape i2a's endpoints only; the application's log consumers and the
// defaults of participants it creates afterwards stay as they were; <log> is refused.
TEST_F(FastDdsHost, VendorXmlLeavesTheApplicationsDefaultsAndLogConsumersAlone) {
    Recorder::Shared recorded;
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<Recorder>(recorded));
    TempDir dir;
    mw::TransportConfig t = test_transport("fastdds");
    t.vendor_xml_file = dir.write("profiles.xml", R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <data_writer profile_name="i2a_host_test_writer" is_default_profile="true">
      <qos><ownership><kind>EXCLUSIVE</kind></ownership></qos>
    </data_writer>
  </profiles>
</dds>
)");
    {
        mw::Participant p(t);
        auto w = p.create_writer<msg::Action>(keep_all_qos(), test_topic("action"));
    }
    // A participant the application creates afterwards: its writers' defaults are Fast DDS's own.
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipant* later = factory->create_participant(t.domain_id, dds::PARTICIPANT_QOS_DEFAULT);
    ASSERT_NE(later, nullptr);
    dds::Publisher* publisher = later->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    ASSERT_NE(publisher, nullptr);
    EXPECT_EQ(publisher->get_default_datawriter_qos().ownership().kind, dds::SHARED_OWNERSHIP_QOS)
        << "i2a's vendor XML became the application's default";
    later->delete_contained_entities();
    factory->delete_participant(later);

    t.vendor_xml_file = dir.write("log.xml", R"(<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <log>
    <use_default>FALSE</use_default>
  </log>
</dds>
)");
    try {
        mw::Participant p(t);
        FAIL() << "a vendor XML with <log> was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), t.vendor_xml_file) << e.what();
        EXPECT_EQ(e.line(), 3) << e.what();
        EXPECT_NE(std::string(e.what()).find("<log>"), std::string::npos) << e.what();
    }
    // The application's consumer still gets what Fast DDS logs.
    EPROSIMA_LOG_ERROR(I2A_HOST_TEST, "the application's own log line");
    dds::Log::Flush();
    EXPECT_TRUE(recorded.has("the application's own log line"));
    dds::Log::ClearConsumers();
}

TEST_F(FastDdsHost, AdoptingNothingIsRefused) {
    EXPECT_THROW((void)mw::Participant::adopt("fastdds", 0), ConfigError);
    EXPECT_THROW((void)mw::Participant::adopt("opendds", 1), ConfigError);
}

}  // namespace
}  // namespace i2a::test
