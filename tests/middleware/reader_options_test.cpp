// Conformance (run once per vendor): readers that accept only some agents' samples, and writes of
// one const sample shared between threads.
#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <memory>
#include <thread>

#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/waitset.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

class ReaderOptions : public ::testing::Test {
protected:
    void SetUp() override { I2A_REQUIRE_VENDOR(vendor_under_test()); }
};



TEST_F(ReaderOptions, KeysKeepOnlyThoseAgentsAndCountTheRest) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    // The unfiltered reader on the same participant and topic is the positive control: every
    // agent's samples reach this participant.
    auto all = sub.create_reader<msg::Observation>(keep_all_qos(), topic);
    auto mine = sub.create_reader<msg::Observation>(keep_all_qos(), topic, mw::ReaderOptions{{"agent_1", "agent_3"}});
    auto writer = pub.create_writer<msg::Observation>(keep_all_qos(), topic);
    ASSERT_TRUE(all.wait_for_matched(1, 10s));
    ASSERT_TRUE(mine.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(2, 10s));
    constexpr int agents = 5;
    constexpr int steps = 6;
    for (int step = 1; step <= steps; ++step) {
        for (int a = 0; a < agents; ++a) ASSERT_TRUE(writer.write(observation_of("agent_" + std::to_string(a), step)));
    }
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));  // both readers hold everything now

    std::map<std::string, int> got;
    msg::Observation sample;
    ASSERT_TRUE(eventually([&] {
        while (mine.take_one(sample)) ++got[sample.agent_id];
        return got["agent_1"] + got["agent_3"] >= 2 * steps;
    }));
    EXPECT_EQ(got, (std::map<std::string, int>{{"agent_1", steps}, {"agent_3", steps}}));
    EXPECT_FALSE(mine.take_one(sample));
    EXPECT_EQ(mine.counters().filtered, static_cast<std::uint64_t>((agents - 2) * steps));
    EXPECT_EQ(mine.counters().malformed, 0u);
    EXPECT_EQ(all.take().size(), static_cast<std::size_t>(agents * steps));
    EXPECT_EQ(all.counters().filtered, 0u);

    // read() drops excluded samples too, and returns the accepted ones.
    for (int a = 0; a < agents; ++a) ASSERT_TRUE(writer.write(observation_of("agent_" + std::to_string(a), 100)));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));
    std::vector<msg::Observation> read;
    ASSERT_TRUE(eventually([&] {
        read = mine.read();
        return read.size() >= 2;
    }));
    EXPECT_EQ(read.size(), 2u);
    for (const auto& o : read) EXPECT_TRUE(o.agent_id == "agent_1" || o.agent_id == "agent_3") << o.agent_id;
    EXPECT_EQ(mine.take().size(), 2u);
    EXPECT_EQ(mine.counters().filtered, static_cast<std::uint64_t>((agents - 2) * (steps + 1)));
}

TEST_F(ReaderOptions, UnkeyedChatRefusesKeys) {
    mw::Participant p(test_transport());
    try {
        (void)p.create_reader<msg::ChatMessage>(keep_all_qos(), test_topic("chat"), mw::ReaderOptions{{"a"}});
        FAIL() << "a key filter on chat was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "reader_options.keys") << e.what();
        EXPECT_NE(std::string(e.what()).find("i2a::ChatMessage"), std::string::npos) << e.what();
    }
    // No keys is fine.
    EXPECT_NO_THROW((void)p.create_reader<msg::ChatMessage>(keep_all_qos(), test_topic("chat"), mw::ReaderOptions{}));
}

// A cache full of other agents' samples may wake a WaitSet once; the take that follows drops them
// all, and the next wait sleeps. Then the reader's own agent wakes it as usual.
TEST_F(ReaderOptions, AWaitSetDoesNotSpinOnExcludedSamples) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    auto mine = sub.create_reader<msg::Observation>(keep_all_qos(), topic, mw::ReaderOptions{{"mine"}});
    auto writer = pub.create_writer<msg::Observation>(keep_all_qos(), topic);
    ASSERT_TRUE(mine.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));
    mw::WaitSet set;
    set.attach(mine);

    constexpr int foreign = 50;
    for (int i = 0; i < foreign; ++i) ASSERT_TRUE(writer.write(observation_of("other", static_cast<std::uint64_t>(i))));
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));  // all of them are in the reader's cache
    std::vector<std::size_t> ready;
    int wakes = 0;
    msg::Observation sample;
    const auto until = std::chrono::steady_clock::now() + 500ms;
    while (std::chrono::steady_clock::now() < until) {
        if (!set.wait(ready, 50ms)) continue;
        ++wakes;
        EXPECT_FALSE(mine.take_one(sample)) << "an excluded sample was returned";
    }
    EXPECT_LE(wakes, 1) << "the set kept waking for excluded samples";
    EXPECT_EQ(mine.counters().filtered, static_cast<std::uint64_t>(foreign));
    EXPECT_FALSE(mine.wait_for_data(0ms));

    ASSERT_TRUE(writer.write(observation_of("mine", 7)));
    ASSERT_TRUE(set.wait(ready, 10s));
    ASSERT_TRUE(mine.take_one(sample));
    EXPECT_EQ(sample.agent_id, "mine");
    EXPECT_EQ(sample.step, 7u);
}

// One frame behind a shared_ptr<const>, written by several threads at once while others read it:
// the vendor only reads it, so it arrives intact every time and is never touched.
TEST_F(ReaderOptions, OneConstSampleIsWrittenFromSeveralThreadsAtOnce) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    const std::string topic = test_topic("observation");
    auto reader = sub.create_reader<msg::Observation>(keep_all_qos(), topic);
    auto writer = pub.create_writer<msg::Observation>(keep_all_qos(), topic);
    ASSERT_TRUE(reader.wait_for_matched(1, 10s));
    ASSERT_TRUE(writer.wait_for_matched(1, 10s));

    msg::Observation original = full_observation(3);
    original.image_data.assign(64 * 64 * 3, 0);
    for (std::size_t i = 0; i < original.image_data.size(); ++i) original.image_data[i] = static_cast<std::uint8_t>(i);
    const auto shared = std::make_shared<const msg::Observation>(original);
    const std::uint8_t* image = shared->image_data.data();

    constexpr int writers = 3;
    constexpr int per_writer = 40;
    std::atomic<bool> writing{true};
    std::atomic<int> refused{0};
    std::atomic<int> changed{0};
    std::thread renderer([&] {  // reads the frame the whole time, as a renderer would
        while (writing.load()) {
            if (shared->image_data != original.image_data || shared->agent_id != original.agent_id) ++changed;
        }
    });
    std::vector<std::thread> threads;
    for (int t = 0; t < writers; ++t) {
        threads.emplace_back([&] {
            for (int i = 0; i < per_writer; ++i) {
                if (!writer.write(*shared)) ++refused;
            }
        });
    }
    for (auto& t : threads) t.join();
    writing = false;
    renderer.join();
    EXPECT_EQ(refused.load(), 0);
    EXPECT_EQ(changed.load(), 0);
    EXPECT_EQ(shared->image_data.data(), image);
    ASSERT_TRUE(writer.wait_for_acknowledgments(10s));

    std::size_t got = 0;
    msg::Observation sample;
    ASSERT_TRUE(eventually([&] {
        while (reader.take_one(sample)) {
            expect_same(sample, original);
            ++got;
        }
        return got >= static_cast<std::size_t>(writers * per_writer);
    }));
    EXPECT_EQ(got, static_cast<std::size_t>(writers * per_writer));
}

}  // namespace
}  // namespace i2a::test
