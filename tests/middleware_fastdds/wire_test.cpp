// Unit: the Fast DDS backend's conversions lend buffers instead of copying them and leave written
// samples untouched, and its type support hashes keys like fastddsgen's, per call and of any length.
#include <gtest/gtest.h>

#include <string>

#include "test_support.hpp"
#include "wire_types.hpp"

namespace i2a::mw::fastdds {
namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class T>
constexpr MessageKind kind_of = message_traits<T>::kind;

template <class T>
class WireRoundTrip : public ::testing::Test {};
using AllMessages = ::testing::Types<msg::Observation, msg::Action, msg::Instruction, msg::StopEvent,
                                     msg::ChatMessage, msg::AgentStatus>;
TYPED_TEST_SUITE(WireRoundTrip, AllMessages);

// What write does: lend, serialise, give back. The sample must come back exactly as it was.
TYPED_TEST(WireRoundTrip, WriteLeavesTheSampleAsItWas) {
    using W = Wire<kind_of<TypeParam>>;
    TypeParam sample = test::full_sample<TypeParam>(3);
    const TypeParam before = sample;
    typename W::Generated wire;
    W::to_wire(sample, wire);
    SafeTypeSupport<kind_of<TypeParam>> type;
    SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
    ASSERT_TRUE(type.serialize(&wire, &payload));
    W::from_wire(wire, sample);
    test::expect_same(before, sample);
}

// What take does: the caller's old buffers go in, Fast DDS deserialises into them, the filled
// buffers come back. Every field of the received sample arrives.
TYPED_TEST(WireRoundTrip, TakeDeliversEveryField) {
    using W = Wire<kind_of<TypeParam>>;
    SafeTypeSupport<kind_of<TypeParam>> type;
    TypeParam sent = test::full_sample<TypeParam>(7);
    typename W::Generated sent_wire;
    W::to_wire(sent, sent_wire);
    SerializedPayload_t payload(type.getSerializedSizeProvider(&sent_wire)());
    ASSERT_TRUE(type.serialize(&sent_wire, &payload));
    W::from_wire(sent_wire, sent);

    TypeParam received = test::full_sample<TypeParam>(1);  // a previous take's leftovers
    typename W::Generated wire;
    W::to_wire(received, wire);
    ASSERT_TRUE(type.deserialize(&payload, &wire));
    W::from_wire(wire, received);
    test::expect_same(sent, received);
}

TEST(Wire, WriteLendsTheBuffersInsteadOfCopyingThem) {
    msg::Observation sample = test::full_observation(1);
    sample.image_data.resize(150 * 1024);
    const std::uint8_t* image = sample.image_data.data();
    const float* features = sample.features.data();
    Wire<MessageKind::Observation>::Generated wire;
    Wire<MessageKind::Observation>::to_wire(sample, wire);
    EXPECT_EQ(wire.image_data().data(), image);
    EXPECT_EQ(wire.features().data(), features);
    Wire<MessageKind::Observation>::from_wire(wire, sample);
    EXPECT_EQ(sample.image_data.data(), image);
    EXPECT_EQ(sample.features.data(), features);
}

TEST(Wire, TakeFillsTheCallersOldBuffersInPlace) {
    using W = Wire<MessageKind::Observation>;
    SafeTypeSupport<MessageKind::Observation> type;
    msg::Observation sent = test::full_observation(2);
    sent.image_data.assign(150 * 1024, 0x42);
    W::Generated sent_wire;
    W::to_wire(sent, sent_wire);
    SerializedPayload_t payload(type.getSerializedSizeProvider(&sent_wire)());
    ASSERT_TRUE(type.serialize(&sent_wire, &payload));

    msg::Observation out;
    out.image_data.resize(150 * 1024);  // as left by an earlier take of the same size
    const std::uint8_t* buffer = out.image_data.data();
    W::Generated wire;
    W::to_wire(out, wire);
    ASSERT_TRUE(type.deserialize(&payload, &wire));
    W::from_wire(wire, out);
    EXPECT_EQ(out.image_data.data(), buffer) << "the received image was not written into the caller's buffer";
    EXPECT_EQ(out.image_data, std::vector<std::uint8_t>(150 * 1024, 0x42));
}

InstanceHandle_t key_of(eprosima::fastdds::dds::TopicDataType& type, ::i2a::Instruction& sample) {
    InstanceHandle_t handle;
    EXPECT_TRUE(type.getKey(&sample, &handle, false));
    return handle;
}

TEST(TypeSupport, KeyHashMatchesTheGeneratedOne) {
    // Instances must match those of any other Fast DDS application built from the same IDL.
    SafeTypeSupport<MessageKind::Instruction> safe;
    ::i2a::InstructionPubSubType generated;
    for (const std::string& id : std::vector<std::string>{"", "a", "agent_1", std::string(200, 'x')}) {
        ::i2a::Instruction sample;
        sample.agent_id(id);
        EXPECT_EQ(key_of(safe, sample), key_of(generated, sample)) << "agent id '" << id << "'";
    }
}

TEST(TypeSupport, LongKeysAreHashedAndKeptApart) {
    // fastddsgen's fixed key buffer holds 255 characters; longer agent ids must still work.
    SafeTypeSupport<MessageKind::Instruction> safe;
    ::i2a::InstructionPubSubType generated;
    ::i2a::Instruction a;
    ::i2a::Instruction b;
    a.agent_id(std::string(1000, 'a') + "1");
    b.agent_id(std::string(1000, 'a') + "2");
    InstanceHandle_t ignored;
    EXPECT_ANY_THROW(generated.getKey(&a, &ignored, false)) << "the generated getKey handles long keys now";
    EXPECT_NE(key_of(safe, a), key_of(safe, b));
    ::i2a::Instruction a_again;
    a_again.agent_id(a.agent_id());
    EXPECT_EQ(key_of(safe, a), key_of(safe, a_again));
}

TEST(TypeSupport, UnkeyedChatHasNoKey) {
    SafeTypeSupport<MessageKind::Chat> safe;
    ::i2a::ChatMessage chat;
    InstanceHandle_t handle;
    EXPECT_FALSE(safe.getKey(&chat, &handle, false));
}

}  // namespace
}  // namespace i2a::mw::fastdds
