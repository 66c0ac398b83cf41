// The planner loop without a transport: instruction modes, stop events, step-aligned chat rounds,
// outgoing chat rules, and that planner exceptions never stop the agent.
#include <gtest/gtest.h>

#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <thread>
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
        requests += requests_per_advance;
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
        if (!emit_messages.empty()) {
            r.message = emit_messages.front();
            emit_messages.pop_front();
        }
        return r;
    }
    PlannerMetrics metrics() const override {
        if (throw_in_metrics.load()) throw std::runtime_error("metrics broke");
        std::lock_guard<std::mutex> lock(mutex);
        PlannerMetrics m;
        m.requests = requests;
        m.prompt_tokens = 100 * requests;
        return m;
    }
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

    mutable std::mutex mutex;
    std::condition_variable changed;
    std::vector<PlannerContext> contexts;
    std::vector<PlannerContext> emit_contexts;
    std::deque<ChatOut> advance_messages;
    std::deque<ChatOut> emit_messages;
    std::uint64_t requests = 0;
    std::uint64_t requests_per_advance = 0;
    std::atomic<bool> throw_in_metrics{false};
    std::size_t advances = 0;
    std::size_t emits = 0;
    bool wants_emit = false;
    bool silent = false;
    bool throw_in_advance = false;
    bool throw_in_emit = false;
};

struct Harness {
    explicit Harness(EngineOptions options = {}, std::function<bool(const msg::Instruction&)> sink = {}) {
        auto p = std::make_unique<FakePlanner>();
        fake = p.get();
        if (options.agent_id.empty()) options.agent_id = "a0";
        options.planner_name = "fake";
        options.room = "room";
        engine = std::make_unique<PlannerEngine>(
            std::move(p), options,
            [this, sink](const msg::Instruction& i) {
                if (sink && !sink(i)) return false;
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
        s.epoch = engine->epoch();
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

TEST(PlannerEngine, OfflineAStopIsAnsweredOnTheObservationOfTheHeldStep) {
    // Algorithm 2: the planner's step follows the environment's, so the instruction that answers a
    // stop at step 5 is planned on the observation of step 6, the step the controller holds for it.
    EngineOptions o;
    o.planning = PlanningMode::Offline;
    o.stop_observation_grace = 20s;  // only bounds a lost observation
    Harness h(o);
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    h.observe(5);
    h.stop_event(1, 5);
    // The observation of step 5 is already there; an engine that planned on it would have emitted
    // by the time the next one comes.
    std::this_thread::sleep_for(200ms);
    h.observe(6);
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    std::lock_guard<std::mutex> lock(h.fake->mutex);
    ASSERT_FALSE(h.fake->emit_contexts.empty());
    ASSERT_TRUE(h.fake->emit_contexts.back().observation);
    EXPECT_EQ(h.fake->emit_contexts.back().observation->step, 6u);
    ASSERT_FALSE(h.fake->contexts.empty());  // offline: the serial advance before the emit
    ASSERT_TRUE(h.fake->contexts.back().observation);
    EXPECT_EQ(h.fake->contexts.back().observation->step, 6u);
    EXPECT_EQ(h.issued()[1].issued_step, 6u);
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

// ---- instruction identity across gateway restarts ----

TEST(PlannerEngine, InstructionsCarryTheEngineEpochAndStopEventsOfAnotherEpochAreStale) {
    std::vector<std::string> lines;
    std::mutex lines_mutex;
    EngineOptions o;
    o.epoch = 1234;
    o.log = [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(lines_mutex);
        lines.push_back(line);
    };
    Harness h(o);
    EXPECT_EQ(h.engine->epoch(), 1234u);
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    EXPECT_EQ(h.issued()[0].epoch, 1234u);
    // A stop event of the same id but of an earlier gateway run (epoch 1000) must not count ...
    msg::StopEvent old;
    old.agent_id = "a0";
    old.epoch = 1000;
    old.instruction_id = 1;
    old.step = 3;
    h.engine->post_stop_event(old);
    // ... while this run's does (the positive path on the same engine).
    h.observe(4);
    h.stop_event(1, 4);
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    const GatewayMetrics m = h.engine->metrics();
    EXPECT_EQ(m.epoch, 1234u);
    EXPECT_EQ(m.stop_events, 2u);
    EXPECT_EQ(m.stale_stop_events, 1u);
    std::lock_guard<std::mutex> lock(lines_mutex);
    const auto stale = std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
        return l.find("ignored") != std::string::npos && l.find("epoch 1000") != std::string::npos;
    });
    EXPECT_EQ(stale, 1) << "the stale stop event is logged once, with why";
}

TEST(PlannerEngine, TwoEnginesGetIncreasingEpochsByDefault) {
    Harness first;
    Harness second;
    EXPECT_GT(first.engine->epoch(), 1600000000000000000u);  // wall-clock nanoseconds
    EXPECT_GE(second.engine->epoch(), first.engine->epoch());
}

TEST(PlannerEngine, ARefusedInstructionWriteIsRetriedUntilItIsWritten) {
    std::atomic<int> refusals{3};
    std::atomic<int> attempts{0};
    EngineOptions o;
    o.publish_backoff = 5ms;
    Harness h(o, [&](const msg::Instruction&) {
        ++attempts;
        return refusals.fetch_sub(1) <= 0;
    });
    h.observe(0);
    ASSERT_TRUE(testing::eventually([&] { return h.issued().size() == 1; }));
    EXPECT_EQ(attempts.load(), 4);
    EXPECT_EQ(h.issued()[0].instruction_id, 1u);  // the same instruction, not a new one per attempt
    const GatewayMetrics m = h.engine->metrics();
    EXPECT_EQ(m.instructions_issued, 1u);
    EXPECT_EQ(m.publish_failures, 3u);
    EXPECT_EQ(m.publish_retries, 1u);
}

TEST(PlannerEngine, AnUnsentInstructionIsReplacedByANewerOne) {
    std::atomic<bool> refuse{true};
    EngineOptions o;
    o.publish_backoff = 1h;  // no retry gets through on its own in this test
    o.max_publish_backoff = 1h;
    Harness h(o, [&](const msg::Instruction&) { return !refuse.load(); });
    h.observe(0);
    ASSERT_TRUE(testing::eventually([&] { return h.engine->metrics().publish_failures == 1; }));
    refuse = false;
    h.stop_event(1, 0);  // the controller never got #1, but a stop makes the planner issue #2
    ASSERT_TRUE(testing::eventually([&] { return h.issued().size() == 1; }));
    EXPECT_EQ(h.issued()[0].instruction_id, 2u);
    EXPECT_EQ(h.engine->metrics().instructions_superseded, 1u);
}

// ---- the advance budget ----

TEST(PlannerEngine, AdvancesRespectTheMinimumPeriodHoweverFastObservationsCome) {
    EngineOptions o;
    o.budget.min_period = 100ms;
    Harness h(o);
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t step = 0; step < 60; ++step) {
        h.observe(step);
        std::this_thread::sleep_for(5ms);
    }
    ASSERT_TRUE(h.fake->wait_advanced_step(59));  // the newest observation is still advanced on
    const double elapsed_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::size_t advances = [&] {
        std::lock_guard<std::mutex> lock(h.fake->mutex);
        return h.fake->advances;
    }();
    // At most one advance per started period: a bound that holds however slow the machine is.
    EXPECT_LE(static_cast<double>(advances), elapsed_ms / 100.0 + 1.0) << advances << " in " << elapsed_ms << " ms";
    EXPECT_GT(h.engine->metrics().advances_postponed, 0u);
}

TEST(PlannerEngine, AdvancesStopWhenTheRequestCapIsSpentAndEmitsGoOn) {
    std::vector<std::string> lines;
    std::mutex lines_mutex;
    EngineOptions o;
    o.budget.max_requests = 3;
    o.log = [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(lines_mutex);
        lines.push_back(line);
    };
    Harness h(o);
    h.fake->requests_per_advance = 1;
    for (std::uint64_t step = 0; step < 10; ++step) {
        h.observe(step);
        ASSERT_TRUE(testing::eventually([&] {
            std::lock_guard<std::mutex> lock(h.fake->mutex);
            return h.fake->advances >= 3 || (!h.fake->contexts.empty() && h.fake->contexts.back().step >= step);
        }));
    }
    ASSERT_TRUE(testing::eventually([&] { return h.engine->metrics().budget_exhausted_by == "max_requests"; }));
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    h.stop_event(1, 9);  // emits still answer after the cap
    ASSERT_TRUE(h.engine->wait_for_instructions(2, 10s));
    h.engine->stop();
    EXPECT_EQ(h.fake->advances, 3u);
    std::lock_guard<std::mutex> lock(lines_mutex);
    EXPECT_EQ(std::count_if(lines.begin(), lines.end(),
                            [](const std::string& l) { return l.find("advance budget spent") != std::string::npos; }),
              1);
}

TEST(PlannerEngine, AdvancesStopWhenTheTokenCapIsSpent) {
    EngineOptions o;
    o.budget.max_tokens = 250;  // the fake reports 100 prompt tokens per request
    Harness h(o);
    h.fake->requests_per_advance = 1;
    for (std::uint64_t step = 0; step < 10; ++step) {
        h.observe(step);
        std::this_thread::sleep_for(10ms);
    }
    ASSERT_TRUE(testing::eventually([&] { return h.engine->metrics().budget_exhausted_by == "max_tokens"; }));
    h.engine->stop();
    EXPECT_EQ(h.fake->advances, 3u);
}

TEST(AdvanceBudget, OpenAiPlannersAreLimitedByDefaultAndTheOthersAreNot) {
    const AdvanceBudget paid = AdvanceBudget::defaults_for(PlannerKind::OpenAi);
    EXPECT_EQ(paid.min_period, 2000ms);
    EXPECT_EQ(paid.max_requests, 1000u);
    EXPECT_EQ(paid.max_tokens, 2000000u);
    const AdvanceBudget free = AdvanceBudget::defaults_for(PlannerKind::Scripted);
    EXPECT_EQ(free.min_period, 0ms);
    EXPECT_EQ(free.max_requests, 0u);
    EXPECT_EQ(free.max_tokens, 0u);
}

// ---- threads ----

// A planner whose advance and emit both speak, overlapping in time: the engine lets one message
// out per round and holds the other for the next round.
class ChattyPlanner final : public Planner {
public:
    std::string_view kind() const noexcept override { return "chatty"; }
    AdvanceResult advance(const PlannerContext& c) override {
        std::this_thread::sleep_for(20ms);  // long enough for the emit of the same round to overlap
        AdvanceResult r;
        r.message = ChatOut{"a1", "advance " + std::to_string(c.step)};
        return r;
    }
    EmitResult emit(const PlannerContext& c) override {
        EmitResult r;
        r.instruction = "go";
        r.message = ChatOut{"a1", "emit " + std::to_string(c.step)};
        return r;
    }
    PlannerMetrics metrics() const override { return {}; }
    PlannerState state() const override { return {}; }
};

TEST(PlannerEngine, OverlappingAdvanceAndEmitSendAtMostOneChatMessagePerRound) {
    EngineOptions o;
    o.agent_id = "a0";
    o.multi_agent = true;
    o.peers = {"a1"};
    o.room = "room";
    std::mutex m;
    std::vector<msg::ChatMessage> sent;
    std::atomic<int> inside{0};
    std::atomic<int> overlapped{0};
    PlannerEngine engine(
        std::make_unique<ChattyPlanner>(), o, [](const msg::Instruction&) { return true; },
        [&](const msg::ChatMessage& c) {
            if (inside.fetch_add(1) != 0) ++overlapped;  // two sink calls at once: a contract breach
            std::this_thread::sleep_for(2ms);
            {
                std::lock_guard<std::mutex> lock(m);
                sent.push_back(c);
            }
            inside.fetch_sub(1);
            return true;
        });
    engine.start();
    for (std::uint64_t step = 0; step < 12; ++step) {
        engine.post_observation(*testing::observation("a0", step));
        msg::StopEvent s;
        s.agent_id = "a0";
        s.epoch = engine.epoch();
        s.instruction_id = engine.last_instruction_id();
        s.step = step;
        engine.post_stop_event(s);
        std::this_thread::sleep_for(30ms);
    }
    ASSERT_TRUE(testing::eventually([&] { return engine.metrics().chat_deferred > 0; }));
    engine.stop();
    std::lock_guard<std::mutex> lock(m);
    ASSERT_GT(sent.size(), 2u);
    std::map<std::uint64_t, int> per_round;
    for (const auto& c : sent) ++per_round[c.round];
    for (const auto& [round, n] : per_round) EXPECT_EQ(n, 1) << "round " << round;
    for (std::size_t i = 0; i < sent.size(); ++i) EXPECT_EQ(sent[i].sequence_number, i + 1) << "in order, no gaps";
    EXPECT_EQ(overlapped.load(), 0);
}

TEST(PlannerEngine, APlannerWhoseMetricsThrowIsCountedNotFatal) {
    Harness h;
    h.fake->throw_in_metrics = true;
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    const GatewayMetrics m = h.engine->metrics();  // must not throw
    EXPECT_GE(m.planner_exceptions, 1u);
    h.fake->throw_in_metrics = false;
    h.observe(1);
    ASSERT_TRUE(h.fake->wait_advanced_step(1));
}

TEST(PlannerEngine, StopIsSafeFromTwoThreadsAtOnce) {
    Harness h;
    h.observe(0);
    ASSERT_TRUE(h.engine->wait_for_instructions(1, 10s));
    std::thread a([&] { h.engine->stop(); });
    std::thread b([&] { h.engine->stop(); });
    a.join();
    b.join();
    h.engine->start();  // a stopped engine does not start again
    h.observe(1);
    std::this_thread::sleep_for(50ms);
    EXPECT_EQ(h.engine->metrics().instructions_issued, 1u);
}

}  // namespace
}  // namespace i2a::planner
