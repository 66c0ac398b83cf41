// Unit: the Fast DDS backend's own type support writes exactly the bytes fastddsgen's types write
// and reads theirs (every field, empty fields, large ones, both byte orders), hashes keys as they
// do, reuses the caller's buffers, filters keys before deserialising, and refuses truncated,
// garbage and foreign data cleanly.
#include <gtest/gtest.h>

#include <i2a_fastdds_types/actionPubSubTypes.h>
#include <i2a_fastdds_types/chatPubSubTypes.h>
#include <i2a_fastdds_types/instructionPubSubTypes.h>
#include <i2a_fastdds_types/observationPubSubTypes.h>
#include <i2a_fastdds_types/statusPubSubTypes.h>
#include <i2a_fastdds_types/stop_eventPubSubTypes.h>

#include <fastdds/dds/topic/TypeSupport.hpp>

#include <random>
#include <string>
#include <vector>

#include "test_support.hpp"
#include "type_support.hpp"

namespace i2a::mw::fastdds {
namespace {

namespace cdr = eprosima::fastcdr;

// ---- fastddsgen's objects of the same values, field by field ----

::i2a::Observation generated(const msg::Observation& n) {
    ::i2a::Observation g;
    g.agent_id(n.agent_id);
    g.episode(n.episode);
    g.step(n.step);
    g.stamp_ns(n.stamp_ns);
    g.features(n.features);
    g.image_encoding(static_cast<::i2a::ImageEncoding>(n.image_encoding));
    g.image_width(n.image_width);
    g.image_height(n.image_height);
    g.image_data(n.image_data);
    g.reward(n.reward);
    g.done(n.done);
    g.text_state(n.text_state);
    return g;
}
::i2a::Action generated(const msg::Action& n) {
    ::i2a::Action g;
    g.agent_id(n.agent_id);
    g.episode(n.episode);
    g.step(n.step);
    g.stamp_ns(n.stamp_ns);
    g.has_discrete(n.has_discrete);
    g.discrete(n.discrete);
    g.continuous(n.continuous);
    g.instruction_id(n.instruction_id);
    g.p_stop(n.p_stop);
    return g;
}
::i2a::Instruction generated(const msg::Instruction& n) {
    ::i2a::Instruction g;
    g.agent_id(n.agent_id);
    g.epoch(n.epoch);
    g.instruction_id(n.instruction_id);
    g.text(n.text);
    g.embedding(n.embedding);
    g.issued_step(n.issued_step);
    g.planner(n.planner);
    g.stamp_ns(n.stamp_ns);
    return g;
}
::i2a::StopEvent generated(const msg::StopEvent& n) {
    ::i2a::StopEvent g;
    g.agent_id(n.agent_id);
    g.epoch(n.epoch);
    g.instruction_id(n.instruction_id);
    g.step(n.step);
    g.p_stop(n.p_stop);
    g.cause(static_cast<::i2a::StopCause>(n.cause));
    g.stamp_ns(n.stamp_ns);
    return g;
}
::i2a::ChatMessage generated(const msg::ChatMessage& n) {
    ::i2a::ChatMessage g;
    g.room(n.room);
    g.sender(n.sender);
    g.recipient(n.recipient);
    g.round(n.round);
    g.sequence_number(n.sequence_number);
    g.text(n.text);
    g.stamp_ns(n.stamp_ns);
    return g;
}
::i2a::AgentStatus generated(const msg::AgentStatus& n) {
    ::i2a::AgentStatus g;
    g.agent_id(n.agent_id);
    g.state(static_cast<::i2a::AgentState>(n.state));
    g.step(n.step);
    g.stamp_ns(n.stamp_ns);
    for (const msg::Counter& c : n.counters) {
        ::i2a::Counter gc;
        gc.name(c.name);
        gc.value(c.value);
        g.counters().push_back(gc);
    }
    return g;
}

template <class T>
constexpr MessageKind kind_of = message_traits<T>::kind;
template <class T>
using Generated = decltype(generated(std::declval<T>()));
template <class T>
using GeneratedPubSub = std::conditional_t<
    std::is_same_v<T, msg::Observation>, ::i2a::ObservationPubSubType,
    std::conditional_t<
        std::is_same_v<T, msg::Action>, ::i2a::ActionPubSubType,
        std::conditional_t<
            std::is_same_v<T, msg::Instruction>, ::i2a::InstructionPubSubType,
            std::conditional_t<std::is_same_v<T, msg::StopEvent>, ::i2a::StopEventPubSubType,
                               std::conditional_t<std::is_same_v<T, msg::ChatMessage>, ::i2a::ChatMessagePubSubType,
                                                  ::i2a::AgentStatusPubSubType>>>>>;

using Bytes = std::vector<unsigned char>;

template <class T>
Bytes ours(const T& sample) {
    NeutralTypeSupport<kind_of<T>> type;
    WriteSlot<T> slot(sample);
    SerializedPayload_t payload(type.getSerializedSizeProvider(&slot)());
    EXPECT_TRUE(type.serialize(&slot, &payload));
    return Bytes(payload.data, payload.data + payload.length);
}

template <class T>
Bytes theirs(const T& sample) {
    GeneratedPubSub<T> type;
    auto g = generated(sample);
    SerializedPayload_t payload(type.getSerializedSizeProvider(&g)());
    EXPECT_TRUE(type.serialize(&g, &payload));
    return Bytes(payload.data, payload.data + payload.length);
}

// fastddsgen's object serialised in big-endian order, as a big-endian host would send it.
template <class T>
Bytes theirs_big_endian(const T& sample) {
    auto g = generated(sample);
    std::vector<char> buffer(GeneratedPubSub<T>().getSerializedSizeProvider(&g)() + 8);
    cdr::FastBuffer fast(buffer.data(), buffer.size());
    cdr::Cdr ser(fast, cdr::Cdr::BIG_ENDIANNESS, cdr::Cdr::DDS_CDR);
    ser.serialize_encapsulation();
    g.serialize(ser);
    return Bytes(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(ser.getSerializedDataLength()));
}

// What a take does with `bytes`: deserialise into `out` through a take slot.
template <class T>
bool decode(const Bytes& bytes, T& out, const KeyFilter* filter = nullptr, TakeSlot<T>* counts = nullptr) {
    NeutralTypeSupport<kind_of<T>> type;
    Bytes copy = bytes;
    SerializedPayload_t payload;
    payload.data = copy.data();
    payload.length = payload.max_size = static_cast<std::uint32_t>(copy.size());
    TakeSlot<T> slot(out, filter);
    const bool ok = type.deserialize(&payload, &slot);
    payload.data = nullptr;  // not the payload's to free
    if (counts != nullptr) *counts = slot;
    return ok;
}

template <class T>
class Wire : public ::testing::Test {};
using AllMessages = ::testing::Types<msg::Observation, msg::Action, msg::Instruction, msg::StopEvent,
                                     msg::ChatMessage, msg::AgentStatus>;
TYPED_TEST_SUITE(Wire, AllMessages);

TYPED_TEST(Wire, WritesExactlyTheBytesOfFastddsgen) {
    const TypeParam sample = test::full_sample<TypeParam>(3);
    EXPECT_EQ(ours(sample), theirs(sample));
    EXPECT_EQ(ours(TypeParam{}), theirs(TypeParam{}));
}

TYPED_TEST(Wire, ReadsFastddsgenBytesIntoEveryField) {
    const TypeParam sent = test::full_sample<TypeParam>(7);
    TypeParam got = test::full_sample<TypeParam>(1);  // an earlier take's leftovers are overwritten
    ASSERT_TRUE(decode(theirs(sent), got));
    test::expect_same(got, sent);
}

TYPED_TEST(Wire, ReadsBigEndianPayloads) {
    const TypeParam sent = test::full_sample<TypeParam>(5);
    TypeParam got;
    ASSERT_TRUE(decode(theirs_big_endian(sent), got));
    test::expect_same(got, sent);
}

TYPED_TEST(Wire, EmptyFieldsOverwriteAFullSample) {
    TypeParam got = test::full_sample<TypeParam>(2);
    ASSERT_TRUE(decode(ours(TypeParam{}), got));
    test::expect_same(got, TypeParam{});
}

TYPED_TEST(Wire, EveryTruncationIsRefusedAndLeavesTheSampleAlone) {
    const Bytes whole = ours(test::full_sample<TypeParam>(4));
    const TypeParam before = test::full_sample<TypeParam>(9);
    for (std::size_t size = 0; size < whole.size(); ++size) {
        TypeParam out = before;
        TakeSlot<TypeParam> counts;
        EXPECT_FALSE(decode(Bytes(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(size)), out, nullptr,
                            &counts))
            << size << " of " << whole.size() << " bytes";
        EXPECT_EQ(counts.malformed, 1u);
        test::expect_same(out, before);
    }
}

TYPED_TEST(Wire, GarbageNeverCrashesAndIsMostlyRefused) {
    std::mt19937 rng(12345);
    const Bytes whole = ours(test::full_sample<TypeParam>(4));
    std::size_t accepted = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        Bytes bytes = whole;
        // Flip a few bytes after the encapsulation, or replace everything with noise.
        if (trial % 4 == 0) {
            for (auto& b : bytes) b = static_cast<unsigned char>(rng());
            bytes[0] = 0;
            bytes[1] = 1;
        } else {
            for (int k = 0; k < 1 + trial % 5; ++k) bytes[4 + rng() % (bytes.size() - 4)] ^= static_cast<unsigned char>(1 + rng() % 255);
        }
        TypeParam out;
        if (decode(bytes, out)) ++accepted;  // a flip inside a value is still a valid sample
    }
    EXPECT_LT(accepted, 2000u);
}

TYPED_TEST(Wire, KeysHashLikeFastddsgen) {
    NeutralTypeSupport<kind_of<TypeParam>> type;
    GeneratedPubSub<TypeParam> theirs_type;
    EXPECT_EQ(type.m_isGetKeyDefined, theirs_type.m_isGetKeyDefined);
    if constexpr (!message_traits<TypeParam>::keyed) {
        TypeParam s;
        WriteSlot<TypeParam> slot(s);
        InstanceHandle_t handle;
        EXPECT_FALSE(type.getKey(&slot, &handle, false));
    } else {
        for (const std::string& id : std::vector<std::string>{"", "a", "agent_1", std::string(200, 'x')}) {
            TypeParam s = test::full_sample<TypeParam>(1);
            s.agent_id = id;
            auto g = generated(s);
            InstanceHandle_t mine;
            InstanceHandle_t generated_hash;
            WriteSlot<TypeParam> slot(s);
            ASSERT_TRUE(type.getKey(&slot, &mine, false));
            ASSERT_TRUE(theirs_type.getKey(&g, &generated_hash, false));
            EXPECT_EQ(mine, generated_hash) << "agent id '" << id << "'";
            // The reader side: Fast DDS deserialises a received sample into createData()'s object.
            void* key_object = type.createData();
            Bytes bytes = ours(s);
            SerializedPayload_t payload;
            payload.data = bytes.data();
            payload.length = payload.max_size = static_cast<std::uint32_t>(bytes.size());
            EXPECT_TRUE(type.deserialize(&payload, key_object));
            payload.data = nullptr;
            InstanceHandle_t received;
            EXPECT_TRUE(type.getKey(key_object, &received, false));
            EXPECT_EQ(received, generated_hash);
            type.deleteData(key_object);
        }
    }
}

// The generated code refuses data that is not its class; ours refuses data that is not a slot.
TYPED_TEST(Wire, ForeignDataIsRefused) {
    NeutralTypeSupport<kind_of<TypeParam>> type;
    auto g = generated(test::full_sample<TypeParam>(1));
    SerializedPayload_t payload(1 << 16);
    EXPECT_FALSE(type.serialize(&g, &payload));
    Bytes bytes = ours(test::full_sample<TypeParam>(2));
    std::memcpy(payload.data, bytes.data(), bytes.size());
    payload.length = static_cast<std::uint32_t>(bytes.size());
    EXPECT_FALSE(type.deserialize(&payload, &g));
    EXPECT_TRUE(generated(test::full_sample<TypeParam>(1)) == g) << "a foreign object was written to";
    InstanceHandle_t handle;
    EXPECT_FALSE(type.getKey(&g, &handle, false));
    EXPECT_EQ(type.getSerializedSizeProvider(&g)(), 0u);
}

TYPED_TEST(Wire, NeverTheSameTypeSupportAsFastddsgensForFastDds) {
    eprosima::fastdds::dds::TypeSupport mine(new NeutralTypeSupport<kind_of<TypeParam>>());
    eprosima::fastdds::dds::TypeSupport generated_type(new GeneratedPubSub<TypeParam>());
    generated_type->auto_fill_type_information(false);
    generated_type->auto_fill_type_object(false);
    EXPECT_STREQ(mine->getName(), generated_type->getName());
    EXPECT_FALSE(mine == generated_type);
    EXPECT_EQ(mine->m_typeSize, generated_type->m_typeSize + 4);
}

// ---- one type at a time ----

TEST(WireObservation, TakeFillsTheCallersBuffersInPlace) {
    msg::Observation sent = test::full_observation(2);
    sent.image_data.assign(150 * 1024, 0x42);
    msg::Observation out;
    out.image_data.resize(150 * 1024);  // as left by an earlier take of the same size
    out.features.resize(16);
    const std::uint8_t* image = out.image_data.data();
    const float* features = out.features.data();
    ASSERT_TRUE(decode(ours(sent), out));
    EXPECT_EQ(out.image_data.data(), image) << "the received image was not written into the caller's buffer";
    EXPECT_EQ(out.features.data(), features);
    test::expect_same(out, sent);
}

TEST(WireObservation, LargeFieldsRoundTrip) {
    msg::Observation big = test::full_observation(3);
    big.image_data.resize(4u << 20);
    for (std::size_t i = 0; i < big.image_data.size(); ++i) big.image_data[i] = static_cast<std::uint8_t>(i * 13);
    big.features.assign(100000, 0.25f);
    big.agent_id = std::string(5000, 'k');
    big.text_state = std::string(64 * 1024, 't');
    EXPECT_EQ(ours(big), theirs(big));
    msg::Observation got;
    ASSERT_TRUE(decode(ours(big), got));
    test::expect_same(got, big);
}

TEST(WireStatus, ManyCountersRoundTrip) {
    msg::AgentStatus s = test::full_status(1);
    for (int i = 0; i < 10000; ++i) s.counters.push_back({"counter_" + std::to_string(i), -i});
    EXPECT_EQ(ours(s), theirs(s));
    msg::AgentStatus got;
    ASSERT_TRUE(decode(ours(s), got));
    test::expect_same(got, s);
}

// A length field claims far more than the payload holds: refused before anything is allocated.
TEST(WireObservation, AHugeSequenceLengthAllocatesNothing) {
    msg::Observation s;
    s.agent_id = "a";
    Bytes bytes = ours(s);
    // Layout after the encapsulation: agent_id (4 + 2), padding to 8, episode, step, stamp, features length.
    const std::size_t features_length = 4 + 4 + 2 + 2 + 8 + 8 + 8;
    ASSERT_GT(bytes.size(), features_length + 4);
    bytes[features_length] = bytes[features_length + 1] = bytes[features_length + 2] = 0xff;
    bytes[features_length + 3] = 0x3f;
    msg::Observation out;
    EXPECT_FALSE(decode(bytes, out));
    EXPECT_EQ(out.features.capacity(), 0u);
}

TEST(WireObservation, OutOfRangeEnumsAndBooleansAreRefused) {
    msg::Observation s = test::full_observation(1);
    const Bytes good = ours(s);
    // The encoding enum follows the features: find it by writing two samples that differ only there.
    msg::Observation other = s;
    other.image_encoding = msg::ImageEncoding::None;
    const Bytes changed = ours(other);
    std::size_t at = 0;
    while (at < good.size() && good[at] == changed[at]) ++at;
    ASSERT_LT(at, good.size());
    Bytes bad = good;
    bad[at] = 4;  // one past Jpeg
    msg::Observation out;
    EXPECT_FALSE(decode(bad, out));
    other = s;
    other.done = false;
    const Bytes done_changed = ours(other);
    at = 0;
    while (at < good.size() && good[at] == done_changed[at]) ++at;
    ASSERT_LT(at, good.size());
    bad = good;
    bad[at] = 2;
    EXPECT_FALSE(decode(bad, out));
}

TEST(WireObservation, UnknownEncapsulationsAreRefused) {
    const Bytes good = ours(test::full_observation(1));
    for (const unsigned char kind : {2, 3, 6, 7, 10, 11}) {  // PL_CDR, XCDR2 plain / parameter list
        Bytes bad = good;
        bad[1] = kind;
        msg::Observation out;
        EXPECT_FALSE(decode(bad, out)) << "encapsulation " << int(kind);
    }
}

TEST(WireKeys, AFilterDropsOtherKeysBeforeDeserialising) {
    const KeyFilter only_b({"agent_b", "agent_c"});
    msg::Observation a = test::full_observation(1);
    a.agent_id = "agent_a";
    msg::Observation b = test::full_observation(2);
    b.agent_id = "agent_b";
    msg::Observation out = test::full_observation(9);
    const msg::Observation before = out;
    TakeSlot<msg::Observation> counts;
    EXPECT_FALSE(decode(ours(a), out, &only_b, &counts));
    EXPECT_EQ(counts.filtered, 1u);
    EXPECT_EQ(counts.malformed, 0u);
    test::expect_same(out, before);
    ASSERT_TRUE(decode(ours(b), out, &only_b, &counts));
    EXPECT_EQ(counts.filtered, 0u);
    test::expect_same(out, b);
}

TEST(WireKeys, GarbageKeysGetAnInstanceAndAreDroppedByTheTake) {
    NeutralTypeSupport<MessageKind::Action> type;
    Bytes garbage = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 'x'};
    SerializedPayload_t payload;
    payload.data = garbage.data();
    payload.length = payload.max_size = static_cast<std::uint32_t>(garbage.size());
    void* key_object = type.createData();
    EXPECT_FALSE(type.deserialize(&payload, key_object));
    InstanceHandle_t handle;
    EXPECT_TRUE(type.getKey(key_object, &handle, false));  // the empty key's instance
    type.deleteData(key_object);
    payload.data = nullptr;
    msg::Action out;
    EXPECT_FALSE(decode(garbage, out));
}

TEST(WireKeys, LongKeysAreHashedAndKeptApart) {
    // fastddsgen's fixed key buffer holds 255 characters; longer agent ids must still work.
    NeutralTypeSupport<MessageKind::Instruction> type;
    msg::Instruction a;
    msg::Instruction b;
    a.agent_id = std::string(1000, 'a') + "1";
    b.agent_id = std::string(1000, 'a') + "2";
    InstanceHandle_t ha;
    InstanceHandle_t hb;
    WriteSlot<msg::Instruction> sa(a);
    WriteSlot<msg::Instruction> sb(b);
    ASSERT_TRUE(type.getKey(&sa, &ha, false));
    ASSERT_TRUE(type.getKey(&sb, &hb, false));
    EXPECT_NE(ha, hb);
    ::i2a::InstructionPubSubType generated_type;
    auto g = generated(a);
    InstanceHandle_t ignored;
    EXPECT_ANY_THROW(generated_type.getKey(&g, &ignored, false)) << "the generated getKey handles long keys now";
}

}  // namespace
}  // namespace i2a::mw::fastdds
