// Conformance: the middleware contract, checked through the public API with real participants.
// This binary runs once per compiled-in vendor (ctest sets I2A_TEST_VENDOR).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <optional>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

mw::QosProfile reliable_keep_all() {
    mw::QosProfile q;
    q.name = "test_keep_all";
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

class Conformance : public ::testing::Test {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR(vendor_under_test());
    }
};

// ---- every field of every message round-trips ----

template <class T>
class RoundTrip : public Conformance {};
using AllMessages = ::testing::Types<msg::Observation, msg::Action, msg::Instruction, msg::StopEvent,
                                     msg::ChatMessage, msg::AgentStatus>;
TYPED_TEST_SUITE(RoundTrip, AllMessages);

TYPED_TEST(RoundTrip, EveryFieldSurvives) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic(std::string(mw::message_traits<TypeParam>::short_name));
    auto reader = sub.create_reader<TypeParam>(reliable_keep_all(), topic);
    auto writer = pub.create_writer<TypeParam>(reliable_keep_all(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));

    const TypeParam first = full_sample<TypeParam>(1);
    const TypeParam second = full_sample<TypeParam>(2);
    ASSERT_TRUE(writer.write(first));
    ASSERT_TRUE(writer.write(second));

    std::vector<TypeParam> got;
    ASSERT_TRUE(eventually([&] {
        auto more = reader.take();
        got.insert(got.end(), more.begin(), more.end());
        return got.size() >= 2;
    }));
    ASSERT_EQ(got.size(), 2u);
    // Keyed types come back per instance: order by the content, not by arrival.
    const bool swapped = got[0].stamp_ns != first.stamp_ns;
    expect_same(got[swapped ? 1 : 0], first);
    expect_same(got[swapped ? 0 : 1], second);
}

TYPED_TEST(RoundTrip, EmptyFieldsSurvive) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("empty");
    auto reader = sub.create_reader<TypeParam>(reliable_keep_all(), topic);
    auto writer = pub.create_writer<TypeParam>(reliable_keep_all(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    const TypeParam empty{};
    ASSERT_TRUE(writer.write(empty));
    ASSERT_TRUE(reader.wait_for_data(10s));
    TypeParam got = full_sample<TypeParam>(3);  // a full sample must be overwritten, not merged
    ASSERT_TRUE(reader.take_one(got));
    expect_same(got, empty);
}

// ---- keyed keep-last delivers the latest sample per agent ----

TEST_F(Conformance, KeyedKeepLastDeliversLatestPerAgent) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    mw::QosProfile qos = mw::default_qos(mw::MessageKind::Observation);  // reliable, keep-last 1
    auto reader = sub.create_reader<msg::Observation>(qos, topic);
    auto writer = pub.create_writer<msg::Observation>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));

    for (std::uint64_t step = 1; step <= 20; ++step) {
        for (const char* agent : {"a", "b", "c"}) {
            msg::Observation o;
            o.agent_id = agent;
            o.step = step;
            ASSERT_TRUE(writer.write(o));
        }
    }
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    // Everything is acknowledged, so the reader's cache holds exactly one sample per agent.
    std::map<std::string, std::uint64_t> last;
    ASSERT_TRUE(eventually([&] {
        for (auto& o : reader.take()) last[o.agent_id] = std::max(last[o.agent_id], o.step);
        return last.size() == 3 && last["a"] == 20 && last["b"] == 20 && last["c"] == 20;
    }));
    EXPECT_EQ(reader.take().size(), 0u);
}

TEST_F(Conformance, KeepLastCacheHoldsOneSamplePerAgent) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("action");
    const mw::QosProfile qos = mw::default_qos(mw::MessageKind::Action);
    auto reader = sub.create_reader<msg::Action>(qos, topic);
    auto writer = pub.create_writer<msg::Action>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    for (std::uint64_t step = 1; step <= 5; ++step) {
        for (const char* agent : {"x", "y"}) {
            msg::Action a;
            a.agent_id = agent;
            a.step = step;
            ASSERT_TRUE(writer.write(a));
        }
        ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    }
    // Nothing was taken yet: keep-last 1 per key leaves exactly the latest of each agent.
    ASSERT_TRUE(eventually([&] {
        const auto cached = reader.read();
        return cached.size() == 2 && cached[0].step == 5 && cached[1].step == 5;
    }));
    const auto taken = reader.take();
    ASSERT_EQ(taken.size(), 2u);
    EXPECT_NE(taken[0].agent_id, taken[1].agent_id);
}

// ---- read leaves samples, take removes them ----

TEST_F(Conformance, ReadLeavesSamplesTakeRemovesThem) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("chat");
    auto reader = sub.create_reader<msg::ChatMessage>(reliable_keep_all(), topic);
    auto writer = pub.create_writer<msg::ChatMessage>(reliable_keep_all(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    for (std::uint64_t i = 1; i <= 3; ++i) ASSERT_TRUE(writer.write(full_chat(i)));
    ASSERT_TRUE(eventually([&] { return reader.read().size() == 3; }));
    EXPECT_EQ(reader.read().size(), 3u);
    const auto taken = reader.take();
    ASSERT_EQ(taken.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(taken[i].sequence_number, full_chat(i + 1).sequence_number);
    EXPECT_TRUE(reader.read().empty());
    EXPECT_FALSE(reader.take_one().has_value());
    EXPECT_FALSE(reader.wait_for_data(50ms));
}

// ---- transient-local gives a late joiner the instruction in force ----

std::int64_t wall_clock_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

// Takes what `reader` gets until `done` says enough, checking that each sample was written before
// `created_ns`, when the reader did not exist yet: only the writer's durable history can have
// delivered it, not a live write.
template <class T>
std::vector<T> take_replayed(mw::Reader<T>& reader, std::int64_t created_ns,
                             const std::function<bool(const std::vector<T>&)>& done) {
    std::vector<T> got;
    T sample;
    mw::SampleInfo info;
    EXPECT_TRUE(eventually([&] {
        while (reader.take_one(sample, &info)) {
            EXPECT_GT(info.source_timestamp_ns, 0);
            EXPECT_LT(info.source_timestamp_ns, created_ns) << "a sample was written after the reader existed";
            got.push_back(sample);
        }
        return done(got);
    }));
    return got;
}

TEST_F(Conformance, TransientLocalLateJoinerGetsLastInstruction) {
    mw::Participant pub(test_transport());
    const std::string topic = test_topic("instruction");
    const mw::QosProfile qos = mw::default_qos(mw::MessageKind::Instruction);
    ASSERT_EQ(qos.durability, mw::Durability::TransientLocal);
    auto writer = pub.create_writer<msg::Instruction>(qos, topic);
    for (std::uint64_t id = 1; id <= 3; ++id) {
        msg::Instruction ins = full_instruction(0);
        ins.agent_id = "agent_0";
        ins.instruction_id = id;
        ins.text = "instruction " + std::to_string(id);
        ASSERT_TRUE(writer.write(ins));
    }
    const msg::Instruction other = full_instruction(1);
    ASSERT_TRUE(writer.write(other));

    const std::int64_t created = wall_clock_ns();
    mw::Participant late(test_transport());
    auto reader = late.create_reader<msg::Instruction>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    std::map<std::string, msg::Instruction> got;
    for (auto& i : take_replayed<msg::Instruction>(reader, created, [](const auto& v) { return v.size() >= 2; })) {
        got[i.agent_id] = i;
    }
    ASSERT_EQ(got.size(), 2u);
    EXPECT_EQ(got["agent_0"].instruction_id, 3u);
    EXPECT_EQ(got["agent_0"].text, "instruction 3");
    expect_same(got["agent_1"], other);
}

// The same sequence without durability: the late joiner matches and hears a live write, but none
// of what came before it — what the test above would see if the writer were volatile.
TEST_F(Conformance, AVolatileLateJoinerGetsOnlyLiveWrites) {
    mw::Participant pub(test_transport());
    const std::string topic = test_topic("instruction");
    mw::QosProfile qos = mw::default_qos(mw::MessageKind::Instruction);
    qos.durability = mw::Durability::Volatile;
    auto writer = pub.create_writer<msg::Instruction>(qos, topic);
    msg::Instruction ins = full_instruction(0);
    for (std::uint64_t id = 1; id <= 3; ++id) {
        ins.instruction_id = id;
        ASSERT_TRUE(writer.write(ins));
    }
    mw::Participant late(test_transport());
    auto reader = late.create_reader<msg::Instruction>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    ins.instruction_id = 4;
    ASSERT_TRUE(writer.write(ins));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    std::vector<std::uint64_t> ids;
    ASSERT_TRUE(eventually([&] {
        for (auto& i : reader.take()) ids.push_back(i.instruction_id);
        return !ids.empty();
    }));
    EXPECT_EQ(ids, (std::vector<std::uint64_t>{4}));
}

TEST_F(Conformance, TransientLocalReplaysTheWholeDepth) {
    // Cyclone replays from durability_service.history: the backend must set it to the depth.
    mw::Participant pub(test_transport());
    const std::string topic = test_topic("instruction_depth");
    mw::QosProfile qos = mw::default_qos(mw::MessageKind::Instruction);
    qos.depth = 4;
    auto writer = pub.create_writer<msg::Instruction>(qos, topic);
    for (std::uint64_t id = 1; id <= 6; ++id) {
        msg::Instruction ins;
        ins.agent_id = "agent_0";
        ins.instruction_id = id;
        ASSERT_TRUE(writer.write(ins));
    }
    const std::int64_t created = wall_clock_ns();
    mw::Participant late(test_transport());
    auto reader = late.create_reader<msg::Instruction>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    std::vector<std::uint64_t> ids;
    for (auto& i : take_replayed<msg::Instruction>(reader, created, [](const auto& v) { return v.size() >= 4; })) {
        ids.push_back(i.instruction_id);
    }
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    for (auto& i : reader.take()) ids.push_back(i.instruction_id);  // nothing beyond the depth
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(ids, (std::vector<std::uint64_t>{3, 4, 5, 6}));
}

// ---- partitions isolate ----

TEST_F(Conformance, PartitionsIsolate) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("chat");
    mw::QosProfile in_a = reliable_keep_all();
    in_a.partitions = {"kitchen/to/a"};
    mw::QosProfile in_b = reliable_keep_all();
    in_b.partitions = {"kitchen/to/b"};
    mw::QosProfile wildcard = reliable_keep_all();
    wildcard.partitions = {"kitchen/to/*"};

    auto reader_a = sub.create_reader<msg::ChatMessage>(in_a, topic);
    auto reader_b = sub.create_reader<msg::ChatMessage>(in_b, topic);
    auto reader_any = sub.create_reader<msg::ChatMessage>(wildcard, topic);
    auto writer_a = pub.create_writer<msg::ChatMessage>(in_a, topic);
    ASSERT_TRUE(reader_a.wait_for_matched(1, 10s));
    ASSERT_TRUE(reader_any.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer_a.wait_for_matched(2, 10s));

    for (std::uint64_t i = 1; i <= 5; ++i) ASSERT_TRUE(writer_a.write(full_chat(i)));
    ASSERT_TRUE(writer_a.wait_for_acknowledgments(10s));
    std::size_t got_a = 0;
    std::size_t got_any = 0;
    ASSERT_TRUE(eventually([&] {
        got_a += reader_a.take().size();
        got_any += reader_any.take().size();
        return got_a == 5 && got_any == 5;
    }));
    // Everything was acknowledged by the readers that match; B never matched and has nothing.
    EXPECT_EQ(reader_b.counters().matched, 0);
    EXPECT_TRUE(reader_b.take().empty());
    EXPECT_EQ(writer_a.counters().matched, 2);

    // B itself works: a writer of its partition reaches it (and the wildcard reader), not A.
    auto writer_b = pub.create_writer<msg::ChatMessage>(in_b, topic);
    ASSERT_TRUE(reader_b.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer_b.wait_for_matched(2, 10s));
    ASSERT_TRUE(writer_b.write(full_chat(6)));
    ASSERT_TRUE(writer_b.wait_for_acknowledgments(10s));
    std::vector<msg::ChatMessage> got_b;
    ASSERT_TRUE(eventually([&] {
        for (auto& m : reader_b.take()) got_b.push_back(m);
        return !got_b.empty();
    }));
    ASSERT_EQ(got_b.size(), 1u);
    EXPECT_EQ(got_b[0].sequence_number, full_chat(6).sequence_number);
    EXPECT_TRUE(eventually([&] { return reader_any.take().size() == 1; }));
    EXPECT_TRUE(reader_a.take().empty());
}

// ---- deadline misses and lifespan expiry, observed through the API ----

TEST_F(Conformance, DeadlineMissesAreCountedOnBothSides) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    mw::QosProfile qos = mw::default_qos(mw::MessageKind::Observation);
    qos.deadline = 50ms;
    auto reader = sub.create_reader<msg::Observation>(qos, topic);
    auto writer = pub.create_writer<msg::Observation>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    msg::Observation o;
    o.agent_id = "slow";
    ASSERT_TRUE(writer.write(o));
    // One write, then silence: both sides must report missed deadlines for the instance.
    EXPECT_TRUE(eventually([&] { return writer.counters().deadline_missed >= 2; }));
    EXPECT_TRUE(eventually([&] { return reader.counters().deadline_missed >= 2; }));
}

TEST_F(Conformance, LifespanExpiresUnreadSamples) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("chat");
    mw::QosProfile qos = mw::default_qos(mw::MessageKind::Chat);
    qos.lifespan = 200ms;
    auto reader = sub.create_reader<msg::ChatMessage>(qos, topic);
    auto writer = pub.create_writer<msg::ChatMessage>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.write(full_chat(1)));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    // The sample arrived (the data-available counter says so) but nobody took it in time.
    EXPECT_TRUE(eventually([&] { return reader.counters().data_available >= 1; }));
    EXPECT_TRUE(eventually([&] { return reader.read().empty(); }));
    EXPECT_FALSE(reader.take_one().has_value());

    // A late joiner of a transient-local writer gets nothing that has expired either.
    mw::QosProfile durable = qos;
    durable.durability = mw::Durability::TransientLocal;
    const std::string topic2 = test_topic("chat_durable");
    auto durable_writer = pub.create_writer<msg::ChatMessage>(durable, topic2);
    ASSERT_TRUE(durable_writer.write(full_chat(2)));
    std::this_thread::sleep_for(400ms);  // longer than the lifespan: the point of the test
    auto late = sub.create_reader<msg::ChatMessage>(durable, topic2);
    ASSERT_TRUE(late.wait_for_matched(1, 10s));
    ASSERT_TRUE(durable_writer.wait_for_acknowledgments(10s));
    EXPECT_FALSE(late.wait_for_data(300ms));
    // The same reader gets what has not expired (taken within the lifespan: on a loaded machine a
    // try may be late, so it writes again): the silence above was the lifespan's doing.
    std::optional<msg::ChatMessage> fresh;
    EXPECT_TRUE(eventually([&] {
        EXPECT_TRUE(durable_writer.write(full_chat(3)));
        if (late.wait_for_data(100ms)) fresh = late.take_one();
        return fresh.has_value();
    }));
    ASSERT_TRUE(fresh.has_value());
    EXPECT_EQ(fresh->sequence_number, full_chat(3).sequence_number);
}

// ---- status counters ----

TEST_F(Conformance, IncompatibleQosIsCountedWithThePolicy) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("status");
    mw::QosProfile best_effort = mw::default_qos(mw::MessageKind::Status);
    mw::QosProfile reliable = best_effort;
    reliable.reliability = mw::Reliability::Reliable;
    auto reader = sub.create_reader<msg::AgentStatus>(reliable, topic);
    auto writer = pub.create_writer<msg::AgentStatus>(best_effort, topic);
    constexpr std::int32_t reliability_qos_policy_id = 11;  // DDS RELIABILITY_QOS_POLICY_ID
    EXPECT_TRUE(eventually([&] { return reader.counters().incompatible_qos >= 1; }));
    EXPECT_EQ(reader.counters().last_incompatible_policy, reliability_qos_policy_id);
    EXPECT_EQ(reader.counters().matched, 0);
}

TEST_F(Conformance, MatchedCountFollowsWritersComingAndGoing) {
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("stop_event");
    const mw::QosProfile qos = mw::default_qos(mw::MessageKind::StopEvent);
    auto reader = sub.create_reader<msg::StopEvent>(qos, topic);
    EXPECT_EQ(reader.counters().matched, 0);
    {
        mw::Participant pub(test_transport());
        auto w1 = pub.create_writer<msg::StopEvent>(qos, topic);
        auto w2 = pub.create_writer<msg::StopEvent>(qos, topic);
        ASSERT_TRUE(reader.wait_for_matched(2, 10s));
        EXPECT_GE(reader.counters().matched_total, 2u);
    }
    EXPECT_TRUE(eventually([&] { return reader.counters().matched == 0; }));
}

TEST_F(Conformance, LivelinessShowsAliveWriters) {
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("status");
    const mw::QosProfile qos = mw::default_qos(mw::MessageKind::Status);
    auto reader = sub.create_reader<msg::AgentStatus>(qos, topic);
    {
        mw::Participant pub(test_transport());
        auto writer = pub.create_writer<msg::AgentStatus>(qos, topic);
        ASSERT_TRUE(reader.wait_for_matched(1, 10s));
        ASSERT_TRUE(writer.write(full_status(1)));
        EXPECT_TRUE(eventually([&] { return reader.counters().alive_writers == 1; }));
    }
    EXPECT_TRUE(eventually([&] { return reader.counters().alive_writers == 0; }));
    EXPECT_GE(reader.counters().liveliness_changed, 2u);
}

// ---- limits and bad input ----

TEST_F(Conformance, OversizedSampleIsRefusedAndNothingIsSent) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    mw::QosProfile qos = reliable_keep_all();
    qos.max_sample_bytes = 64 * 1024;
    auto reader = sub.create_reader<msg::Observation>(qos, topic);
    auto writer = pub.create_writer<msg::Observation>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));

    msg::Observation big;
    big.agent_id = "big";
    big.image_data.resize(64 * 1024);
    const mw::WriteResult refused = writer.write(big);
    EXPECT_EQ(refused.status, mw::WriteStatus::TooLarge);
    EXPECT_GT(refused.size_bytes, refused.limit_bytes);
    EXPECT_EQ(refused.limit_bytes, 64u * 1024u);
    EXPECT_NE(refused.message().find("exceeds max_sample_bytes 65536"), std::string::npos) << refused.message();

    msg::Observation fits = big;
    fits.image_data.resize(60 * 1024);
    ASSERT_TRUE(writer.write(fits));
    ASSERT_TRUE(reader.wait_for_data(10s));
    const auto got = reader.take();
    ASSERT_EQ(got.size(), 1u);  // only the one that fitted
    EXPECT_EQ(got[0].image_data.size(), 60u * 1024u);
}

TEST_F(Conformance, LargeImagesRoundTrip) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    const mw::QosProfile qos = mw::default_qos(mw::MessageKind::Observation);
    auto reader = sub.create_reader<msg::Observation>(qos, topic);
    auto writer = pub.create_writer<msg::Observation>(qos, topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    msg::Observation frame = full_observation(4);
    frame.image_encoding = msg::ImageEncoding::Rgb8;
    frame.image_width = 224;
    frame.image_height = 224;
    frame.image_data.resize(224 * 224 * 3);
    for (std::size_t i = 0; i < frame.image_data.size(); ++i) frame.image_data[i] = static_cast<std::uint8_t>(i % 251);
    msg::Observation got;
    for (std::uint64_t step = 0; step < 3; ++step) {
        frame.step = step;
        ASSERT_TRUE(writer.write(frame));
        ASSERT_TRUE(eventually([&] { return reader.take_one(got) && got.step == step; }));
        expect_same(got, frame);
    }
}

TEST_F(Conformance, UnknownVendorListsTheCompiledInOnes) {
    mw::TransportConfig t = test_transport();
    t.vendor = "opendds";
    try {
        mw::Participant p(t);
        FAIL() << "an unknown vendor was accepted";
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("unknown DDS vendor 'opendds'"), std::string::npos) << what;
        for (const auto& v : mw::compiled_vendors()) EXPECT_NE(what.find(v), std::string::npos) << what;
    }
}

TEST_F(Conformance, DomainOutOfRangeIsRefused) {
    mw::TransportConfig t = test_transport();
    t.domain_id = 233;
    EXPECT_THROW(mw::Participant p(t), ConfigError);
    t.domain_id = -1;
    EXPECT_THROW(mw::Participant p(t), ConfigError);
}

TEST_F(Conformance, UnsupportedDurabilityNamesFieldAndVendor) {
    mw::Participant p(test_transport());
    mw::QosProfile q = mw::default_qos(mw::MessageKind::Instruction);
    q.durability = mw::Durability::Persistent;
    try {
        (void)p.create_writer<msg::Instruction>(q, test_topic("instruction"));
        FAIL() << "persistent durability was accepted";
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("durability"), std::string::npos) << what;
        EXPECT_NE(what.find(vendor_under_test()), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace i2a::test
