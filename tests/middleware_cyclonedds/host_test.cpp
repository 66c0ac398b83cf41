// Conformance, Cyclone DDS only: i2a inside an application that has its own Cyclone domain,
// participant, topic, writer and reader (idlc's types, the C API) and its own log sink. i2a
// participants in the application's domain and on its adopted participant exchange samples with
// the application's entities both ways; the application's sink is never replaced; a domain i2a
// created stays while the application's participants are in it.
#include <dds/dds.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a_cyclonedds_idl/observation.h"
#include "test_support.hpp"

namespace i2a::test {
namespace {

const std::string cyclone = "cyclonedds";



// The application's own topic, writer and reader on its participant, as any Cyclone C program.
struct Application {
    Application(dds_entity_t pp, const std::string& topic_name) : participant(pp) {
        topic = dds_create_topic(participant, &i2a_Observation_desc, topic_name.c_str(), nullptr, nullptr);
        EXPECT_GT(topic, 0) << dds_strretcode(topic);
        dds_qos_t* qos = dds_create_qos();
        dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
        dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
        writer = dds_create_writer(participant, topic, qos, nullptr);
        reader = dds_create_reader(participant, topic, qos, nullptr);
        dds_delete_qos(qos);
        EXPECT_GT(writer, 0) << dds_strretcode(writer);
        EXPECT_GT(reader, 0) << dds_strretcode(reader);
    }

    void write(const char* agent, std::uint64_t step) {
        i2a_Observation o{};
        o.agent_id = const_cast<char*>(agent);
        o.text_state = const_cast<char*>("");
        o.step = step;
        EXPECT_EQ(dds_write(writer, &o), DDS_RETCODE_OK);
    }
    Seen take(std::size_t want) {
        Seen got;
        eventually([&] {
            void* samples[1] = {nullptr};
            dds_sample_info_t info;
            while (dds_take(reader, samples, &info, 1, 1) > 0) {
                const auto* o = static_cast<const i2a_Observation*>(samples[0]);
                if (info.valid_data) got.emplace_back(o->agent_id, o->step);
                dds_return_loan(reader, samples, 1);
                samples[0] = nullptr;
            }
            return got.size() >= want;
        });
        return got;
    }
    std::uint32_t writers_matched() const {
        dds_subscription_matched_status_t s{};
        dds_get_subscription_matched_status(reader, &s);
        return s.current_count;
    }

    dds_entity_t participant;
    dds_entity_t topic = 0;
    dds_entity_t writer = 0;
    dds_entity_t reader = 0;
};

class CycloneHost : public ::testing::Test {
protected:
    void SetUp() override { I2A_REQUIRE_VENDOR(cyclone); }
};



TEST_F(CycloneHost, SamplesFlowBothWaysInTheApplicationsDomainAndOnItsParticipant) {
    const mw::TransportConfig transport = test_transport(cyclone);
    const std::string topic = test_topic("observation");
    // The application created the domain (implicitly, with its first participant).
    const dds_entity_t host = dds_create_participant(static_cast<dds_domainid_t>(transport.domain_id), nullptr, nullptr);
    ASSERT_GT(host, 0) << dds_strretcode(host);
    Application app(host, topic);
    {
        mw::Participant next(transport);  // joins the application's domain as it is
        mw::Participant adopted = mw::Participant::adopt(cyclone, host);
        EXPECT_EQ(adopted.domain_id(), transport.domain_id);
        auto next_reader = next.create_reader<msg::Observation>(keep_all_qos(), topic);
        auto next_writer = next.create_writer<msg::Observation>(keep_all_qos(), topic);
        auto adopted_reader = adopted.create_reader<msg::Observation>(keep_all_qos(), topic);
        auto adopted_writer = adopted.create_writer<msg::Observation>(keep_all_qos(), topic);
        ASSERT_TRUE(next_reader.wait_for_matched(3, 10s));
        ASSERT_TRUE(adopted_reader.wait_for_matched(3, 10s));
        ASSERT_TRUE(eventually([&] { return app.writers_matched() == 3; }));

        app.write("app", 1);
        EXPECT_EQ(take_seen(next_reader, 1), (Seen{{"app", 1}}));
        EXPECT_EQ(take_seen(adopted_reader, 1), (Seen{{"app", 1}}));
        (void)app.take(1);  // the application hears itself too

        ASSERT_TRUE(next_writer.write(observation_of("next", 2)));
        ASSERT_TRUE(adopted_writer.write(observation_of("adopted", 3)));
        Seen heard = app.take(2);
        std::sort(heard.begin(), heard.end());
        EXPECT_EQ(heard, (Seen{{"adopted", 3}, {"next", 2}}));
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

        // A network section i2a would have to apply to the application's domain is refused.
        mw::TransportConfig unicast = transport;
        unicast.network.multicast = false;
        try {
            mw::Participant refused(unicast);
            ADD_FAILURE() << "a network section for the application's domain was accepted";
        } catch (const TransportError& e) {
            EXPECT_NE(std::string(e.what()).find("created in this process by the application"), std::string::npos)
                << e.what();
        }
    }
    // i2a is gone, the application's domain, participant and entities are not.
    dds_domainid_t domain = 0;
    EXPECT_EQ(dds_get_domainid(host, &domain), DDS_RETCODE_OK);
    app.write("app", 5);
    EXPECT_EQ(app.take(1), (Seen{{"app", 5}}));
    EXPECT_EQ(dds_delete(host), DDS_RETCODE_OK);
}

TEST_F(CycloneHost, ADomainI2aCreatedStaysWhileTheApplicationsParticipantsAreInIt) {
    mw::TransportConfig transport = test_transport(cyclone);
    transport.network.max_participant_index = 20;  // a configuration of i2a's own
    dds_entity_t host = 0;
    {
        mw::Participant first(transport);
        // The application's participant joins the domain i2a created.
        host = dds_create_participant(static_cast<dds_domainid_t>(transport.domain_id), nullptr, nullptr);
        ASSERT_GT(host, 0) << dds_strretcode(host);
    }
    // i2a's last participant left; deleting the domain would have deleted the application's.
    dds_domainid_t domain = 0;
    ASSERT_EQ(dds_get_domainid(host, &domain), DDS_RETCODE_OK);
    Application app(host, test_topic("observation"));
    app.write("app", 1);
    EXPECT_EQ(app.take(1), (Seen{{"app", 1}}));
    // Later i2a participants share it on the same configuration, and only on that one.
    EXPECT_NO_THROW(mw::Participant again(transport));
    mw::TransportConfig other = transport;
    other.network.max_participant_index = 21;
    EXPECT_THROW(mw::Participant refused(other), TransportError);
    EXPECT_EQ(dds_delete(host), DDS_RETCODE_OK);
}

struct Logged {
    std::mutex mutex;
    std::vector<std::string> lines;
    bool has(const std::string& text) {
        std::lock_guard<std::mutex> lock(mutex);
        return std::any_of(lines.begin(), lines.end(), [&](const auto& l) { return l.find(text) != std::string::npos; });
    }
};

void record(void* arg, const dds_log_data_t* data) {
    auto* logged = static_cast<Logged*>(arg);
    std::lock_guard<std::mutex> lock(logged->mutex);
    logged->lines.emplace_back(data->message, data->size);
}

// i2a reports a configuration Cyclone refuses without taking the log away from the application:
// Cyclone's reason reaches the application's sink, during i2a's call and after it.
TEST_F(CycloneHost, TheApplicationsLogSinkIsNeverReplaced) {
    Logged logged;
    dds_set_log_sink(&record, &logged);
    const auto dir = std::filesystem::temp_directory_path() / ("i2a-cyclone-host-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    mw::TransportConfig bad = test_transport(cyclone);
    bad.vendor_xml_file = (dir / "bad.xml").string();
    std::ofstream(bad.vendor_xml_file) << "<CycloneDDS><Domain><General><AllowMulticast>sometimes</AllowMulticast>"
                                          "</General></Domain></CycloneDDS>\n";
    try {
        mw::Participant p(bad);
        ADD_FAILURE() << "Cyclone accepted AllowMulticast 'sometimes'";
    } catch (const TransportError& e) {
        EXPECT_NE(std::string(e.what()).find(bad.vendor_xml_file), std::string::npos) << e.what();
    }
    EXPECT_TRUE(logged.has("AllowMulticast")) << "Cyclone's reason did not reach the application's sink";
    {
        mw::Participant good(test_transport(cyclone));  // creates a domain: no sink is touched either
    }
    // Still the application's sink: a configuration error of the application's own lands there.
    const dds_entity_t refused = dds_create_domain(static_cast<dds_domainid_t>(test_transport(cyclone).domain_id + 1),
                                                   "<CycloneDDS><Domain><General><AllowMulticast>perhaps"
                                                   "</AllowMulticast></General></Domain></CycloneDDS>");
    EXPECT_LT(refused, 0);
    EXPECT_TRUE(logged.has("perhaps"));
    dds_set_log_sink(nullptr, nullptr);
    std::filesystem::remove_all(dir);
}

TEST_F(CycloneHost, OnlyParticipantsCanBeAdopted) {
    const dds_entity_t host = dds_create_participant(static_cast<dds_domainid_t>(test_transport(cyclone).domain_id),
                                                     nullptr, nullptr);
    ASSERT_GT(host, 0);
    const dds_entity_t topic = dds_create_topic(host, &i2a_Observation_desc, test_topic("t").c_str(), nullptr, nullptr);
    ASSERT_GT(topic, 0);
    try {
        (void)mw::Participant::adopt(cyclone, topic);
        ADD_FAILURE() << "a topic was adopted as a participant";
    } catch (const TransportError& e) {
        EXPECT_NE(std::string(e.what()).find("not a participant"), std::string::npos) << e.what();
    }
    EXPECT_THROW((void)mw::Participant::adopt(cyclone, 0), ConfigError);
    EXPECT_THROW((void)mw::Participant::adopt(cyclone, -5), TransportError);
    EXPECT_NO_THROW((void)mw::Participant::adopt(cyclone, host));  // the positive path, same entities
    EXPECT_EQ(dds_delete(host), DDS_RETCODE_OK);
}

// The application deleted its participant while i2a's endpoints were still on it: Cyclone deleted
// them too, and i2a's calls fail instead of crashing, down to its own destruction.
TEST_F(CycloneHost, AnAdoptedParticipantDeletedFirstLeavesI2aFailingCleanly) {
    const mw::TransportConfig transport = test_transport(cyclone);
    const dds_entity_t host = dds_create_participant(static_cast<dds_domainid_t>(transport.domain_id), nullptr, nullptr);
    ASSERT_GT(host, 0);
    mw::Participant adopted = mw::Participant::adopt(cyclone, host);
    auto writer = adopted.create_writer<msg::Observation>(keep_all_qos(), test_topic("observation"));
    auto reader = adopted.create_reader<msg::Observation>(keep_all_qos(), test_topic("observation"));
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.write(observation_of("a", 1)));  // the positive path first
    ASSERT_TRUE(reader.wait_for_data(10s));
    ASSERT_TRUE(reader.take_one().has_value());
    ASSERT_EQ(dds_delete(host), DDS_RETCODE_OK);
    EXPECT_EQ(writer.write(observation_of("a", 2)).status, mw::WriteStatus::Error);
    EXPECT_FALSE(reader.take_one().has_value());
    EXPECT_FALSE(reader.wait_for_data(10ms));
}

}  // namespace
}  // namespace i2a::test
