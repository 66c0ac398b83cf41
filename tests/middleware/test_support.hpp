// Shared by the middleware tests: the vendor under test, per-test isolation, full samples.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <functional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/middleware/messages.hpp"

namespace i2a::test {

using namespace std::chrono_literals;

/// Whether this runs in CI ($CI is "true"), where every test must run.
inline bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci != nullptr && std::string(ci) == "true";
}

/// Ends a test that cannot run here (a vendor not compiled in, no network namespace): skipped with
/// `reason`, except in CI, where it fails — a CI that cannot run a test must not pass it.
#define I2A_CANNOT_RUN(reason)                                                                  \
    do {                                                                                        \
        if (::i2a::test::in_ci()) GTEST_FAIL() << "cannot run in CI (CI=true): " << reason;     \
        GTEST_SKIP() << reason;                                                                 \
    } while (false)

/// I2A_CANNOT_RUN unless `vendor` is compiled in.
#define I2A_REQUIRE_VENDOR(vendor)                                                      \
    do {                                                                                \
        if (!::i2a::mw::has_vendor(vendor)) I2A_CANNOT_RUN((vendor) << " not compiled in"); \
    } while (false)

/// The unshare invocation that gives a fresh network namespace here ("unshare -n" as root,
/// "unshare -rn" through a user namespace otherwise), or empty when neither is allowed.
inline std::string unshare_command() {
    for (const std::string u : {"unshare -n", "unshare -rn"}) {
        if (std::system((u + " true > /dev/null 2>&1").c_str()) == 0) return u;
    }
    return "";
}

/// The vendor this run tests: $I2A_TEST_VENDOR, else the first compiled-in one.
inline std::string vendor_under_test() {
    if (const char* v = std::getenv("I2A_TEST_VENDOR"); v && *v) return v;
    const auto vendors = mw::compiled_vendors();
    return vendors.empty() ? std::string("none") : vendors.front();
}

/// A domain id derived from the running test's name, so parallel test processes rarely share one
/// (topics are unique per process too, so a shared domain is harmless).
inline std::int32_t test_domain() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const std::string name = std::string(info->test_suite_name()) + "." + info->name() + vendor_under_test();
    return static_cast<std::int32_t>(10 + std::hash<std::string>{}(name) % 200);
}

/// A topic name unique to this process and test.
inline std::string test_topic(const std::string& what) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return "i2a/test/" + std::to_string(::getpid()) + "/" + info->name() + "/" + what;
}

inline mw::TransportConfig test_transport(const std::string& vendor = vendor_under_test()) {
    mw::TransportConfig t;
    t.vendor = vendor;
    t.domain_id = test_domain();
    t.participant_name = "i2a-test";
    return t;
}

/// Polls `condition` until it holds or `timeout` passes (for events that take a while, e.g.
/// deadline misses; never used to assert how fast something is).
inline bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds timeout = 10s) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
        if (condition()) return true;
        std::this_thread::sleep_for(10ms);
    }
    return condition();
}

/// Reliable, volatile, keep-all: every sample a test writes stays until taken.
inline mw::QosProfile keep_all_qos() {
    mw::QosProfile q;
    q.name = "test_keep_all";
    q.history = mw::HistoryKind::KeepAll;
    return q;
}

// ---- samples with every field set to a non-default, seed-dependent value ----

inline msg::Observation full_observation(std::uint64_t seed) {
    msg::Observation m;
    m.agent_id = "agent_" + std::to_string(seed);
    m.episode = 3 + seed;
    m.step = 1000 + seed;
    m.stamp_ns = -1234567890123 - static_cast<std::int64_t>(seed);
    m.features = {0.5f, -1.25f, 3.0e-7f, 1e9f, static_cast<float>(seed)};
    m.image_encoding = msg::ImageEncoding::Jpeg;
    m.image_width = 64;
    m.image_height = 48;
    m.image_data.resize(3 * 64 * 48);
    for (std::size_t i = 0; i < m.image_data.size(); ++i) m.image_data[i] = static_cast<std::uint8_t>(i * 7 + seed);
    m.reward = -0.75f;
    m.done = true;
    m.text_state = "inventory: 2 logs, 1 plank — ünïcødé ✓";
    return m;
}

inline msg::Action full_action(std::uint64_t seed) {
    msg::Action m;
    m.agent_id = "agent_" + std::to_string(seed);
    m.episode = 4 + seed;
    m.step = 77 + seed;
    m.stamp_ns = 42 + static_cast<std::int64_t>(seed);
    m.has_discrete = true;
    m.discrete = -3 - static_cast<std::int32_t>(seed);
    m.continuous = {0.1f, -0.2f, 0.3f};
    m.instruction_id = 9 + seed;
    m.p_stop = 0.625f;
    return m;
}

inline msg::Instruction full_instruction(std::uint64_t seed) {
    msg::Instruction m;
    m.agent_id = "agent_" + std::to_string(seed);
    m.epoch = 1765000000000000000ull + seed;
    m.instruction_id = 5 + seed;
    m.text = "Mine stone blocks with a wooden pickaxe";
    m.embedding.resize(384);
    for (std::size_t i = 0; i < m.embedding.size(); ++i) m.embedding[i] = static_cast<float>(i) * 0.001f - 0.1f;
    m.issued_step = 640 + seed;
    m.planner = "openai:gpt-4o";
    m.stamp_ns = 1700000000000000000 + static_cast<std::int64_t>(seed);
    return m;
}

inline msg::StopEvent full_stop_event(std::uint64_t seed) {
    msg::StopEvent m;
    m.agent_id = "agent_" + std::to_string(seed);
    m.epoch = 1765000000000000123ull + seed;
    m.instruction_id = 11 + seed;
    m.step = 99 + seed;
    m.p_stop = 0.93f;
    m.cause = msg::StopCause::Stuck;
    m.stamp_ns = 5 + static_cast<std::int64_t>(seed);
    return m;
}

inline msg::ChatMessage full_chat(std::uint64_t seed) {
    msg::ChatMessage m;
    m.room = "kitchen";
    m.sender = "chef_" + std::to_string(seed);
    m.recipient = "@all";
    m.round = 120 + seed;
    m.sequence_number = 3 + seed;
    m.text = "I take the onions; you plate the soup.";
    m.stamp_ns = 8 + static_cast<std::int64_t>(seed);
    return m;
}

inline msg::AgentStatus full_status(std::uint64_t seed) {
    msg::AgentStatus m;
    m.agent_id = "agent_" + std::to_string(seed);
    m.state = msg::AgentState::Waiting;
    m.step = 31 + seed;
    m.stamp_ns = 17 + static_cast<std::int64_t>(seed);
    m.counters = {{"steps", 31}, {"missed", -2}, {"stop_events", static_cast<std::int64_t>(seed)}};
    return m;
}

template <class T>
T full_sample(std::uint64_t seed);
template <>
inline msg::Observation full_sample<msg::Observation>(std::uint64_t s) { return full_observation(s); }
template <>
inline msg::Action full_sample<msg::Action>(std::uint64_t s) { return full_action(s); }
template <>
inline msg::Instruction full_sample<msg::Instruction>(std::uint64_t s) { return full_instruction(s); }
template <>
inline msg::StopEvent full_sample<msg::StopEvent>(std::uint64_t s) { return full_stop_event(s); }
template <>
inline msg::ChatMessage full_sample<msg::ChatMessage>(std::uint64_t s) { return full_chat(s); }
template <>
inline msg::AgentStatus full_sample<msg::AgentStatus>(std::uint64_t s) { return full_status(s); }

/// A full observation of `agent` at `step`.
inline msg::Observation observation_of(const std::string& agent, std::uint64_t step) {
    msg::Observation o = full_observation(step);
    o.agent_id = agent;
    o.step = step;
    return o;
}

/// (agent id, step) of samples, in the order a test saw them.
using Seen = std::vector<std::pair<std::string, std::uint64_t>>;

/// Takes from `reader` until `want` samples came (or the wait gives up, which fails the test).
template <class R>
Seen take_seen(R& reader, std::size_t want) {
    Seen got;
    EXPECT_TRUE(eventually([&] {
        for (const auto& s : reader.take()) got.emplace_back(s.agent_id, s.step);
        return got.size() >= want;
    })) << "got " << got.size() << " of " << want;
    return got;
}

// ---- field-by-field comparison (each field named in the failure) ----

inline void expect_same(const msg::Observation& a, const msg::Observation& b) {
    EXPECT_EQ(a.agent_id, b.agent_id);
    EXPECT_EQ(a.episode, b.episode);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.features, b.features);
    EXPECT_EQ(a.image_encoding, b.image_encoding);
    EXPECT_EQ(a.image_width, b.image_width);
    EXPECT_EQ(a.image_height, b.image_height);
    EXPECT_EQ(a.image_data, b.image_data);
    EXPECT_EQ(a.reward, b.reward);
    EXPECT_EQ(a.done, b.done);
    EXPECT_EQ(a.text_state, b.text_state);
}

inline void expect_same(const msg::Action& a, const msg::Action& b) {
    EXPECT_EQ(a.agent_id, b.agent_id);
    EXPECT_EQ(a.episode, b.episode);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_EQ(a.has_discrete, b.has_discrete);
    EXPECT_EQ(a.discrete, b.discrete);
    EXPECT_EQ(a.continuous, b.continuous);
    EXPECT_EQ(a.instruction_id, b.instruction_id);
    EXPECT_EQ(a.p_stop, b.p_stop);
}

inline void expect_same(const msg::Instruction& a, const msg::Instruction& b) {
    EXPECT_EQ(a.agent_id, b.agent_id);
    EXPECT_EQ(a.epoch, b.epoch);
    EXPECT_EQ(a.instruction_id, b.instruction_id);
    EXPECT_EQ(a.text, b.text);
    EXPECT_EQ(a.embedding, b.embedding);
    EXPECT_EQ(a.issued_step, b.issued_step);
    EXPECT_EQ(a.planner, b.planner);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
}

inline void expect_same(const msg::StopEvent& a, const msg::StopEvent& b) {
    EXPECT_EQ(a.agent_id, b.agent_id);
    EXPECT_EQ(a.epoch, b.epoch);
    EXPECT_EQ(a.instruction_id, b.instruction_id);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.p_stop, b.p_stop);
    EXPECT_EQ(a.cause, b.cause);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
}

inline void expect_same(const msg::ChatMessage& a, const msg::ChatMessage& b) {
    EXPECT_EQ(a.room, b.room);
    EXPECT_EQ(a.sender, b.sender);
    EXPECT_EQ(a.recipient, b.recipient);
    EXPECT_EQ(a.round, b.round);
    EXPECT_EQ(a.sequence_number, b.sequence_number);
    EXPECT_EQ(a.text, b.text);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
}

inline void expect_same(const msg::AgentStatus& a, const msg::AgentStatus& b) {
    EXPECT_EQ(a.agent_id, b.agent_id);
    EXPECT_EQ(a.state, b.state);
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.stamp_ns, b.stamp_ns);
    ASSERT_EQ(a.counters.size(), b.counters.size());
    for (std::size_t i = 0; i < a.counters.size(); ++i) {
        EXPECT_EQ(a.counters[i].name, b.counters[i].name) << "counter " << i;
        EXPECT_EQ(a.counters[i].value, b.counters[i].value) << "counter " << i;
    }
}

}  // namespace i2a::test
