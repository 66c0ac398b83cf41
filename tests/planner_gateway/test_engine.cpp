// The planner loop without a transport: instruction modes, stop events, step-aligned chat rounds,
// outgoing chat rules, and that planner exceptions never stop the agent.
#include <gtest/gtest.h>

#include <deque>
#include <mutex>

#include "i2a/planner_gateway/engine.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using namespace std::chrono_literals;

// A planner whose answers the test scripts; it records every context it was given.
class FakePlanner final : public Planner {
public:
    std::string_view kind() const noexcept override { return "fake"; }
    AdvanceResult advance(const PlannerContext& c) override {
        std::lock_guard<std::mutex> lock(mutex);
        contexts.push_back(c);
        ++advances;
        changed.notify_all();
        if (throw_in_advance) {
            throw_in_advance = false;
            throw std::runtime_error("advance broke");
        }
        AdvanceResult r;
        r.wants_emit = wants_emit;
        if (!advance_messages.empty()) {
            r.message = advance_messages.front();
            advance_messages.pop_front();
        }
        return r;
    }
    EmitResult emit(const PlannerContext& c) override {
        std::lock_guard<std::mutex> lock(mutex);
        emit_contexts.push_back(c);
        ++emits;
        changed.notify_all();
        if (throw_in_emit) {
            throw_in_emit = false;
            throw std::runtime_error("emit broke");
        }
        EmitResult r;
        if (!silent) r.instruction = "instruction " + std::to_string(emits);
        return r;
    }
    PlannerMetrics metrics() const override { return {}; }
    PlannerState state() const override { return {}; }

    bool wait_advances(std::size_t n) {
        std::unique_lock<std::mutex> lock(mutex);
        return changed.wait_for(lock, 10s, [&] { return advances >= n; });
    }
    bool wait_emits(std::size_t n) {
        std::unique_lock<std::mutex> lock(mutex);
        return changed.wait_for(lock, 10s, [&] { return emits >= n; });
    }
    // Observations that arrive while an advance runs are coalesced: wait for the step, not a count.
    bool wait_advanced_step(std::uint64_t step) {
        std::unique_lock<std::mutex> lock(mutex);
        return changed.wait_for(lock, 10s, [&] { return !contexts.empty() && contexts.back().step >= step; });
    }

    std::mutex mutex;
    std::condition_variable changed;
    std::vector<PlannerContext> contexts;
    std::vector<PlannerContext> emit_contexts;
    std::deque<ChatOut> advance_messages;
    std::size_t advances = 0;
    std::size_t emits = 0;
    bool wants_emit = false;
    bool silent = false;
    bool throw_in_advance = false;
    bool throw_in_emit = false;
};

struct Harness {
    explicit Harness(EngineOptions options = {}) {
        auto p = std::make_unique<FakePlanner>();
        fake = p.get();
        if (options.agent_id.empty()) options.agent_id = "a0";
        options.planner_name = "fake";
        options.room = "room";
        engine = std::make_unique<PlannerEngine>(
            std::move(p), options,
            [this](const msg::Instruction& i) {
                std::lock_guard<std::mutex> lock(mutex);
                instructions.push_back(i);
                return true;
            },
            [this](const msg::ChatMessage& m) {
                std::lock_guard<std::mutex> lock(mutex);
                chat.push_back(m);
                return true;
            });
        engine->start();
    }
    void observe(std::uint64_t step) {
        msg::Observation o = *testing::observation("a0", step);
        engine->post_observation(std::move(o));
    }
    std::vector<msg::Instruction> issued() {
        std::lock_guard<std::mutex> lock(mutex);
        return instructions;
    }
    std::vector<std::uint64_t> issued_steps() {
        std::vector<std::uint64_t> out;
        for (const auto& i : issued()) out.push_back(i.issued_step);
        return out;
    }
    void stop_event(std::uint64_t id, std::uint64_t step) {
        msg::StopEvent s;
        s.agent_id = "a0";
        s.instruction_id = id;
        s.step = step;
        s.p_stop = 0.97f;
        engine->post_stop_event(s);
    }

    FakePlanner* fake = nullptr;
    std::unique_ptr<PlannerEngine> engine;
    std::mutex mutex;
    std::vector<msg::Instruction> instructions;
    std::vector<msg::ChatMessage> chat;
};

TEST(PlannerEngine, FirstObservationGetsTheFirstInstructionAndStopEventsTheNext) {
    Harness h;
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    auto issued = h.issued();
    EXPECT_EQ(issued[0].agent_id, "a0");
    EXPECT_EQ(issued[0].instruction_id, 1u);
    EXPECT_EQ(issued[0].text, "instruction 1");
    EXPECT_EQ(issued[0].planner, "fake");
    h.observe(5);
    h.stop_event(1, 5);
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    issued = h.issued();
    EXPECT_EQ(issued[1].instruction_id, 2u);
    EXPECT_EQ(issued[1].issued_step, 5u);
    EXPECT_EQ(h.fake->emit_contexts.back().reason, EmitReason::Stop);
    ASSERT_TRUE(h.fake->emit_contexts.back().last_stop);
    EXPECT_FLOAT_EQ(h.fake->emit_contexts.back().p_stop, 0.97f);
    h.stop_event(1, 6);  // for the instruction that was replaced
    h.observe(7);
    ASSERT_TRUE(h.fake->wait_advanced_step(7));
    const GatewayMetrics m = h.engine->metrics();
    EXPECT_EQ(m.stop_events, 2u);
    EXPECT_EQ(m.stale_stop_events, 1u);
    EXPECT_EQ(m.instructions_issued, 2u);
    EXPECT_EQ(m.staleness_steps.count, 1u);
    EXPECT_EQ(h.engine->last_instruction_id(), 2u);
}

TEST(PlannerEngine, AStopEventWaitsForTheObservationItBelongsTo) {
    EngineOptions o;
    o.stop_observation_grace = 20s;  // the observation is posted right after; the grace only bounds a loss
    Harness h(o);
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    h.stop_event(1, 5);  // arrives before the observation of step 5 (the topics are not ordered)
    h.observe(5);
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    EXPECT_EQ(h.issued()[1].issued_step, 5u);
    EXPECT_EQ(h.fake->emit_contexts.back().step, 5u);
}

TEST(PlannerEngine, FixedCadenceIssuesEveryKSteps) {
    EngineOptions o;
    o.mode.kind = InstructionMode::Kind::FixedCadence;
    o.mode.every = 4;
    Harness h(o);
    std::uint64_t expected = 0;
    for (std::uint64_t step = 0; step <= 12; ++step) {
        h.observe(step);
        if (step % 4 == 0) {
            ASSERT_TRUE(h.engine->wait_for_instructions(++expected, 10s)) << step;
        }
        ASSERT_TRUE(h.fake->wait_advanced_step(step));
    }
    h.stop_event(h.engine->last_instruction_id(), 12);  // ignored by cadence mode
    h.engine->stop();
    EXPECT_EQ(h.issued_steps(), (std::vector<std::uint64_t>{0, 4, 8, 12}));
}

TEST(PlannerEngine, ProactiveHonoursTheMinimumGapButNotForStops) {
    EngineOptions o;
    o.mode.kind = InstructionMode::Kind::Proactive;
    o.mode.min_gap = 3;
    Harness h(o);
    h.fake->wants_emit = true;
    std::uint64_t expected = 0;
    for (std::uint64_t step = 0; step <= 6; ++step) {
        h.observe(step);
        ASSERT_TRUE(h.fake->wait_advanced_step(step));
        if (step % 3 == 0) {
            ASSERT_TRUE(h.engine->wait_for_instructions(++expected, 10s)) << step;
        }
    }
    {
        std::lock_guard<std::mutex> lock(h.fake->mutex);
        h.fake->wants_emit = false;
    }
    h.observe(7);
    ASSERT_TRUE(h.fake->wait_advanced_step(7));
    h.stop_event(h.engine->last_instruction_id(), 7);  // one step after the last: a stop still counts
    ASSERT_TRUE(h.engine->wait_for_instructions(++expected, 10s));
    h.engine->stop();
    EXPECT_EQ(h.issued_steps(), (std::vector<std::uint64_t>{0, 3, 6, 7}));
}

TEST(PlannerEngine, ChatIsReleasedByRoundAllAtOnce) {
    EngineOptions o;
    o.multi_agent = true;
    Harness h(o);
    auto message = [](std::uint64_t round, const std::string& text, const std::string& room = "room") {
        msg::ChatMessage m;
        m.room = room;
        m.sender = "a1";
        m.recipient = "a0";
        m.round = round;
        m.text = text;
        return m;
    };
    h.engine->post_chat(message(2, "early one"));
    h.engine->post_chat(message(3, "early two"));
    h.engine->post_chat(message(5, "late"));
    h.engine->post_chat(message(1, "other room", "elsewhere"));
    msg::ChatMessage own = message(1, "echo");
    own.sender = "a0";
    h.engine->post_chat(own);
    h.fake->silent = true;
    h.observe(4);
    ASSERT_TRUE(h.fake->wait_advanced_step(4));
    h.observe(6);
    ASSERT_TRUE(h.fake->wait_advanced_step(6));
    h.engine->stop();
    // Advance sees each message once, in the first round after the message's own.
    std::vector<std::string> seen;
    for (const auto& c : h.fake->contexts) {
        for (const auto& m : c.inbox) seen.push_back(std::to_string(c.step) + ":" + m.text);
    }
    std::sort(seen.begin(), seen.end());
    EXPECT_EQ(seen, (std::vector<std::string>{"4:early one", "4:early two", "6:late"}));
    // So does emit, independently (it may not have run in every round).
    std::vector<std::string> emitted;
    for (const auto& c : h.fake->emit_contexts) {
        for (const auto& m : c.inbox) {
            EXPECT_LT(m.round, c.step);
            emitted.push_back(m.text);
        }
    }
    std::sort(emitted.begin(), emitted.end());
    EXPECT_EQ(std::adjacent_find(emitted.begin(), emitted.end()), emitted.end());
    const GatewayMetrics m = h.engine->metrics();
    EXPECT_EQ(m.chat_received, 3u);
    EXPECT_EQ(m.chat_dropped, 1u);
}

TEST(PlannerEngine, OutgoingChatFollowsTheRoutingRules) {
    EngineOptions o;
    o.multi_agent = true;
    o.peers = {"a1"};
    o.may_broadcast = false;
    o.limits.max_message_chars = 20;
    Harness h(o);
    h.fake->advance_messages = {{"a1", "I take the onions"}, {"a9", "who?"}, {"@all", "hello all"},
                                {"a1", std::string(30, 'x')}, {"a1", "   "}};
    for (std::uint64_t step = 1; step <= 5; ++step) {
        h.observe(step);
        ASSERT_TRUE(h.fake->wait_advanced_step(step));
    }
    h.engine->stop();
    ASSERT_EQ(h.chat.size(), 1u);
    EXPECT_EQ(h.chat[0].room, "room");
    EXPECT_EQ(h.chat[0].sender, "a0");
    EXPECT_EQ(h.chat[0].recipient, "a1");
    EXPECT_EQ(h.chat[0].round, 1u);
    EXPECT_EQ(h.chat[0].sequence_number, 1u);
    EXPECT_EQ(h.chat[0].text, "I take the onions");
    const GatewayMetrics m = h.engine->metrics();
    EXPECT_EQ(m.chat_sent, 1u);
    EXPECT_EQ(m.chat_rejected, 4u);
}

TEST(PlannerEngine, PlannerExceptionsAreCountedAndTheLoopGoesOn) {
    Harness h;
    h.fake->throw_in_advance = true;
    h.fake->throw_in_emit = true;
    h.observe(0);
    ASSERT_TRUE(h.fake->wait_advanced_step(0));
    // The first emit threw; it is retried and the agent gets its instruction.
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    EXPECT_EQ(h.engine->metrics().planner_exceptions, 2u);
}

TEST(PlannerEngine, AnEmitWithNothingToIssueIsRetriedAndTheOldInstructionStays) {
    Harness h;
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    {
        std::lock_guard<std::mutex> lock(h.fake->mutex);
        h.fake->silent = true;
    }
    h.stop_event(1, 0);
    ASSERT_TRUE(h.fake->wait_emits(2));  // the emit for the stop, which had nothing
    EXPECT_EQ(h.engine->last_instruction_id(), 1u);
    {
        std::lock_guard<std::mutex> lock(h.fake->mutex);
        h.fake->silent = false;
    }
    // Retried without any new observation (offline mode has none until an instruction arrives).
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    EXPECT_GE(h.engine->metrics().emits_without_instruction, 1u);
    h.engine->stop();
    h.engine->stop();  // idempotent
}

}  // namespace
}  // namespace i2a::planner

#include "i2a/planner_gateway/gateway.hpp"

namespace i2a::planner {
namespace {

TEST(ChatRoutes, FollowTheChatModes) {
    ChatConfig chat;
    chat.room = "kitchen";
    const std::vector<std::string> agents = {"a", "b", "c"};
    EXPECT_FALSE(chat_routes(chat, agents, "a").enabled);

    chat.mode = ChatConfig::Mode::Decentralised;
    ChatRoutes r = chat_routes(chat, agents, "b");
    EXPECT_EQ(r.read_partitions, (std::vector<std::string>{"kitchen/to/b", "kitchen/all"}));
    EXPECT_EQ(r.peers, (std::vector<std::string>{"a", "c"}));
    EXPECT_TRUE(r.may_broadcast);
    EXPECT_EQ(r.write_partitions, (std::map<std::string, std::string>{
                                      {"@all", "kitchen/all"}, {"a", "kitchen/to/a"}, {"c", "kitchen/to/c"}}));

    chat.mode = ChatConfig::Mode::Centralised;
    chat.hub = "a";
    r = chat_routes(chat, agents, "a");
    EXPECT_EQ(r.peers, (std::vector<std::string>{"b", "c"}));
    EXPECT_TRUE(r.may_broadcast);
    EXPECT_EQ(r.write_partitions.size(), 3u);
    r = chat_routes(chat, agents, "b");  // a spoke: hears the hub, has no writer at all
    EXPECT_TRUE(r.enabled);
    EXPECT_EQ(r.read_partitions, (std::vector<std::string>{"kitchen/to/b", "kitchen/all"}));
    EXPECT_TRUE(r.write_partitions.empty());
    EXPECT_TRUE(r.peers.empty());
    EXPECT_FALSE(r.may_broadcast);
    chat.replies = true;
    r = chat_routes(chat, agents, "b");  // replies on: one writer, to the hub only
    EXPECT_EQ(r.write_partitions, (std::map<std::string, std::string>{{"a", "kitchen/to/a"}}));
    EXPECT_EQ(r.peers, (std::vector<std::string>{"a"}));
}

}  // namespace
}  // namespace i2a::planner
