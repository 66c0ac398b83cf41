// Conformance: one WaitSet serves several readers from one thread (run once per vendor).
#include <gtest/gtest.h>

#include <thread>

#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/waitset.hpp"
#include "test_support.hpp"

namespace i2a::test {
namespace {

using Ready = std::vector<std::size_t>;

class WaitSetTest : public ::testing::Test {
protected:
    void SetUp() override {
        I2A_REQUIRE_VENDOR(vendor_under_test());
    }
};

mw::QosProfile keep_all() {
    mw::QosProfile q;
    q.name = "test_keep_all";
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

// Waits until every index in `want` was reported ready at least once, taking what each reader has.
template <class TakeAll>
Ready collect_ready(mw::WaitSet& set, const Ready& want, TakeAll take_all) {
    Ready seen;
    Ready ready;
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (std::chrono::steady_clock::now() < deadline) {
        if (set.wait(ready, 1s)) {
            for (std::size_t i : ready) {
                if (std::find(seen.begin(), seen.end(), i) == seen.end()) seen.push_back(i);
                take_all(i);
            }
        }
        bool all = true;
        for (std::size_t i : want) all = all && std::find(seen.begin(), seen.end(), i) != seen.end();
        if (all) break;
    }
    std::sort(seen.begin(), seen.end());
    return seen;
}

TEST_F(WaitSetTest, ReportsExactlyTheReadersThatHaveData) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    auto obs_in = sub.create_reader<msg::Observation>(keep_all(), test_topic("obs"));
    auto stop_in = sub.create_reader<msg::StopEvent>(keep_all(), test_topic("stop"));
    auto chat_in = sub.create_reader<msg::ChatMessage>(keep_all(), test_topic("chat"));
    auto obs_out = pub.create_writer<msg::Observation>(keep_all(), test_topic("obs"));
    auto stop_out = pub.create_writer<msg::StopEvent>(keep_all(), test_topic("stop"));
    auto chat_out = pub.create_writer<msg::ChatMessage>(keep_all(), test_topic("chat"));
    // Both sides of every match: a volatile sample written before the writer saw its reader is lost.
    ASSERT_TRUE(obs_in.wait_for_matched(1, 10s) && obs_out.wait_for_matched(1, 10s));
    ASSERT_TRUE(stop_in.wait_for_matched(1, 10s) && stop_out.wait_for_matched(1, 10s));
    ASSERT_TRUE(chat_in.wait_for_matched(1, 10s) && chat_out.wait_for_matched(1, 10s));

    mw::WaitSet set;
    const std::size_t obs_i = set.attach(obs_in);
    const std::size_t stop_i = set.attach(stop_in);
    const std::size_t chat_i = set.attach(chat_in);
    EXPECT_EQ((Ready{obs_i, stop_i, chat_i}), (Ready{0, 1, 2}));
    EXPECT_EQ(set.attach(stop_in), stop_i);  // attaching again changes nothing

    std::size_t stops = 0, observations = 0, chats = 0;
    auto take_all = [&](std::size_t i) {
        if (i == obs_i) observations += obs_in.take().size();
        if (i == stop_i) stops += stop_in.take().size();
        if (i == chat_i) chats += chat_in.take().size();
    };
    ASSERT_TRUE(stop_out.write(full_stop_event(1)));
    EXPECT_EQ(collect_ready(set, {stop_i}, take_all), (Ready{stop_i}));
    EXPECT_EQ(stops, 1u);
    EXPECT_EQ(observations + chats, 0u);

    ASSERT_TRUE(obs_out.write(full_observation(1)));
    ASSERT_TRUE(chat_out.write(full_chat(1)));
    EXPECT_EQ(collect_ready(set, {obs_i, chat_i}, take_all), (Ready{obs_i, chat_i}));
    EXPECT_EQ(observations, 1u);
    EXPECT_EQ(chats, 1u);

    // Everything was taken: the same readers, which just reported data, now report none.
    Ready ready{42};
    EXPECT_FALSE(set.wait(ready, 100ms));
    EXPECT_TRUE(ready.empty());
    EXPECT_FALSE(set.woken());

    // A detached reader is no longer reported, the others still are.
    set.detach(stop_i);
    ASSERT_TRUE(stop_out.write(full_stop_event(2)));
    ASSERT_TRUE(chat_out.write(full_chat(2)));
    EXPECT_EQ(collect_ready(set, {chat_i}, take_all), (Ready{chat_i}));
    ASSERT_TRUE(stop_in.wait_for_data(10s));  // the stop event did arrive; the set just does not watch it
    EXPECT_FALSE(set.wait(ready, 100ms));
}

TEST_F(WaitSetTest, WakeEndsAWaitFromAnotherThreadAndIsRememberedWhenEarly) {
    mw::Participant sub(test_transport());
    auto stop_in = sub.create_reader<msg::StopEvent>(keep_all(), test_topic("stop"));
    mw::WaitSet set;
    set.attach(stop_in);
    Ready ready;

    std::thread waker([&] {
        std::this_thread::sleep_for(50ms);
        set.wake();
    });
    EXPECT_FALSE(set.wait(ready, 60s));  // only the wake can end this wait before the test's timeout
    waker.join();
    EXPECT_TRUE(set.woken());

    set.wake();  // nobody waits: the next wait returns at once, once
    EXPECT_FALSE(set.wait(ready, 60s));
    EXPECT_TRUE(set.woken());
    EXPECT_FALSE(set.wait(ready, 50ms));
    EXPECT_FALSE(set.woken());
}

TEST_F(WaitSetTest, AReaderDestroyedWhileAttachedIsDropped) {
    mw::Participant pub(test_transport());
    mw::Participant sub(test_transport());
    mw::WaitSet set;
    auto chat_in = sub.create_reader<msg::ChatMessage>(keep_all(), test_topic("chat"));
    auto chat_out = pub.create_writer<msg::ChatMessage>(keep_all(), test_topic("chat"));
    ASSERT_TRUE(chat_in.wait_for_matched(1, 10s));
    ASSERT_TRUE(chat_out.wait_for_matched(1, 10s));
    const std::size_t chat_i = set.attach(chat_in);
    {
        auto doomed = sub.create_reader<msg::StopEvent>(keep_all(), test_topic("stop"));
        EXPECT_EQ(set.attach(doomed), chat_i + 1);
    }
    ASSERT_TRUE(chat_out.write(full_chat(1)));
    Ready ready;
    ASSERT_TRUE(set.wait(ready, 10s));
    EXPECT_EQ(ready, (Ready{chat_i}));
}

TEST_F(WaitSetTest, ServesReadersOfBothVendorsInOneSet) {
    const auto vendors = mw::compiled_vendors();
    if (vendors.size() < 2) I2A_CANNOT_RUN("needs both vendors");
    mw::WaitSet set;
    std::vector<mw::Participant> subs, pubs;
    std::vector<mw::Reader<msg::StopEvent>> readers;
    std::vector<mw::Writer<msg::StopEvent>> writers;
    for (const std::string& v : vendors) {
        subs.emplace_back(test_transport(v));
        pubs.emplace_back(test_transport(v));
        readers.push_back(subs.back().create_reader<msg::StopEvent>(keep_all(), test_topic("stop_" + v)));
        writers.push_back(pubs.back().create_writer<msg::StopEvent>(keep_all(), test_topic("stop_" + v)));
        ASSERT_TRUE(readers.back().wait_for_matched(1, 10s));
        ASSERT_TRUE(writers.back().wait_for_matched(1, 10s));  // or the first write may be lost
        set.attach(readers.back());
    }
    for (std::size_t i = 0; i < writers.size(); ++i) {
        ASSERT_TRUE(writers[i].write(full_stop_event(i)));
        Ready want{i};
        EXPECT_EQ(collect_ready(set, want, [&](std::size_t r) { readers[r].take(); }), want) << vendors[i];
    }
}

}  // namespace
}  // namespace i2a::test
