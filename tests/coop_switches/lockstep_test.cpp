// The whole puzzle in one process through real PlannerEngines, in lock-step: solved for 2 to 32
// agents in both chat modes, reproducibly; and chat routing that cannot carry a spoke's message
// to another spoke.
#include "i2a/coop_switches/lockstep.hpp"

#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>
#include <set>

#include "i2a/coop_switches/planner.hpp"
#include "i2a/core/error.hpp"

namespace i2a::coop {
namespace {

using Mode = planner::ChatConfig::Mode;

struct SolveCase {
    std::size_t agents;
    Mode mode;
    std::uint64_t seed;
};

std::string case_name(const ::testing::TestParamInfo<SolveCase>& info) {
    return std::to_string(info.param.agents) + "_agents_" + planner::to_string(info.param.mode) + "_seed_" +
           std::to_string(info.param.seed);
}

class Solves : public ::testing::TestWithParam<SolveCase> {};

TEST_P(Solves, WithinTheHorizon) {
    const SolveCase p = GetParam();
    LockstepConfig c;
    c.environment.agents = p.agents;
    c.environment.seed = p.seed;
    c.chat.mode = p.mode;
    const LockstepResult r = run_lockstep(c);
    ASSERT_TRUE(r.solved) << "steps " << r.steps << ", door opened at " << r.steps_to_open;
    EXPECT_LE(r.steps_to_solve, static_cast<std::int64_t>(default_horizon(p.agents)));
    EXPECT_GT(r.steps_to_open, 0);
    EXPECT_LT(r.steps_to_open, r.steps_to_solve);
    EXPECT_EQ(r.steps, static_cast<std::uint64_t>(r.steps_to_solve));
    EXPECT_EQ(r.refusals, 0u);
    EXPECT_EQ(r.chat_refused, 0u);
    EXPECT_EQ(r.chat.size(), r.chat_sent);
    // Every agent got instructions, and every stop event was answered by one.
    ASSERT_EQ(r.engines.size(), p.agents);
    EXPECT_EQ(r.instructions, r.stops + p.agents);
    for (const auto& e : r.engines) {
        EXPECT_GE(e.instructions_issued, 2u);  // at least: to a switch, then to the exit
        EXPECT_EQ(e.stale_stop_events, 0u);
        EXPECT_EQ(e.planner_exceptions, 0u);
        EXPECT_EQ(e.chat_deferred, 0u);  // one message per round was never exceeded
    }
    if (p.mode == Mode::Decentralised) {
        // Each agent announced a claim to everyone; conflicts cost more messages.
        EXPECT_GE(r.chat_sent, p.agents);
        EXPECT_EQ(r.chat_delivered, r.chat_sent * (p.agents - 1));
        std::set<std::string> speakers;
        for (const auto& m : r.chat) {
            EXPECT_EQ(m.recipient, "@all");
            EXPECT_EQ(m.text.rfind("claim switch ", 0), 0u) << m.text;
            speakers.insert(m.sender);
        }
        EXPECT_EQ(speakers.size(), p.agents);
    } else {
        // Only the hub speaks: its assignment, to everyone.
        EXPECT_GE(r.chat_sent, 1u);
        for (const auto& m : r.chat) {
            EXPECT_EQ(m.sender, "agent_0");
            EXPECT_EQ(m.text.rfind("assign switch: ", 0), 0u) << m.text;
        }
        for (std::size_t i = 1; i < p.agents; ++i) {
            EXPECT_EQ(r.engines[i].chat_sent + r.engines[i].chat_rejected, 0u) << "spoke " << i << " spoke";
        }
    }
}

INSTANTIATE_TEST_SUITE_P(CoopSwitchesPuzzle, Solves,
                         ::testing::Values(SolveCase{2, Mode::Decentralised, 3}, SolveCase{2, Mode::Centralised, 3},
                                           SolveCase{4, Mode::Decentralised, 5}, SolveCase{4, Mode::Centralised, 5},
                                           SolveCase{8, Mode::Decentralised, 9}, SolveCase{8, Mode::Centralised, 9},
                                           SolveCase{16, Mode::Decentralised, 17}, SolveCase{16, Mode::Centralised, 17},
                                           SolveCase{32, Mode::Decentralised, 33}, SolveCase{32, Mode::Centralised, 33},
                                           SolveCase{32, Mode::Decentralised, 34},
                                           SolveCase{32, Mode::Centralised, 34}),
                         case_name);

TEST(CoopSwitchesLockstep, SolvesWithoutChatToo) {
    LockstepConfig c;
    c.environment.agents = 12;
    c.environment.seed = 4;
    c.chat.mode = Mode::Off;
    const LockstepResult r = run_lockstep(c);
    EXPECT_TRUE(r.solved);
    EXPECT_EQ(r.chat_sent, 0u);
}

TEST(CoopSwitchesLockstep, TheSameSeedGivesTheSameRun) {
    auto key = [](const msg::ChatMessage& m) { return std::to_string(m.round) + " " + m.sender + " " + m.text; };
    for (const Mode mode : {Mode::Decentralised, Mode::Centralised}) {
        LockstepConfig c;
        c.environment.agents = 10;
        c.environment.seed = 21;
        c.chat.mode = mode;
        const LockstepResult a = run_lockstep(c);
        ASSERT_TRUE(a.solved);
        for (int again = 0; again < 3; ++again) {
            const LockstepResult b = run_lockstep(c);
            EXPECT_EQ(a.steps_to_open, b.steps_to_open);
            EXPECT_EQ(a.steps_to_solve, b.steps_to_solve);
            EXPECT_EQ(a.instructions, b.instructions);
            EXPECT_EQ(a.stops, b.stops);
            // However the engines' threads interleave, the same messages go out in the same rounds.
            std::multiset<std::string> ka, kb;
            for (const auto& m : a.chat) ka.insert(key(m));
            for (const auto& m : b.chat) kb.insert(key(m));
            EXPECT_EQ(ka, kb);
        }
    }
}

// The coop planner, except that its first instruction is one the controller refuses.
class FirstWordWrong final : public planner::Planner {
  public:
    explicit FirstWordWrong(std::unique_ptr<planner::Planner> inner) : inner_(std::move(inner)) {}
    std::string_view kind() const noexcept override { return "first_word_wrong"; }
    planner::AdvanceResult advance(const planner::PlannerContext& c) override { return inner_->advance(c); }
    planner::EmitResult emit(const planner::PlannerContext& c) override {
        planner::EmitResult r = inner_->emit(c);
        if (first_) r.instruction = "dance on the switches";
        first_ = false;
        return r;
    }
    planner::PlannerMetrics metrics() const override { return inner_->metrics(); }
    planner::PlannerState state() const override { return inner_->state(); }

  private:
    std::unique_ptr<planner::Planner> inner_;
    bool first_ = true;
};

TEST(CoopSwitchesLockstep, ARefusedInstructionIsCountedAndThePlannerAskedAgain) {
    LockstepConfig c;
    c.environment.agents = 4;
    c.environment.seed = 8;
    c.make_planner = [](const CoopPlannerConfig& pc) -> std::unique_ptr<planner::Planner> {
        if (pc.agent_index == 2) return std::make_unique<FirstWordWrong>(make_coop_planner(pc));
        return make_coop_planner(pc);
    };
    const LockstepResult r = run_lockstep(c);
    EXPECT_TRUE(r.solved);
    EXPECT_EQ(r.refusals, 1u);
    EXPECT_EQ(r.instructions, r.stops + 4);  // the refusal, too, was answered
    c.make_planner = [](const CoopPlannerConfig&) { return std::unique_ptr<planner::Planner>(); };
    EXPECT_THROW(run_lockstep(c), ConfigError);
}

TEST(CoopSwitchesLockstep, BadConfigurationIsRefused) {
    LockstepConfig c;
    c.environment.agents = 1;
    EXPECT_THROW(run_lockstep(c), ConfigError);
    c.environment.agents = 33;
    EXPECT_THROW(run_lockstep(c), ConfigError);
    c.environment.agents = 3;
    c.chat.mode = Mode::Centralised;
    c.chat.hub = "nobody";
    try {
        run_lockstep(c);
        FAIL() << "a hub that is no agent was accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.key(), "chat.hub");
    }
    c.chat.hub.clear();
    c.controller.wait_steps = 0;
    EXPECT_THROW(run_lockstep(c), ConfigError);
}

// ---- routing ----

TEST(CoopSwitchesChatRouter, NoRouteOfASpokeLeadsToAnotherSpoke) {
    const std::vector<std::string> agents = {"hub", "s1", "s2", "s3"};
    for (const bool replies : {false, true}) {
        ChatRouter router({Mode::Centralised, "room", "hub", replies}, agents);
        for (std::size_t i = 1; i < agents.size(); ++i) {
            const auto& w = router.write_partitions(i);
            EXPECT_EQ(w.size(), replies ? 1u : 0u);
            for (const auto& [recipient, partition] : w) {
                EXPECT_EQ(recipient, "hub");
                EXPECT_EQ(partition, "room/to/hub");  // read by the hub alone
            }
            EXPECT_EQ(router.read_partitions(i), (std::vector<std::string>{"room/to/" + agents[i], "room/all"}));
        }
        EXPECT_EQ(router.write_partitions(0).size(), 4u);  // every spoke and @all
    }
    ChatRouter decentralised({Mode::Decentralised, "room", "", false}, agents);
    EXPECT_EQ(decentralised.write_partitions(2).size(), 4u);
    ChatRouter off({Mode::Off, "room", "", false}, agents);
    EXPECT_TRUE(off.write_partitions(1).empty());
    EXPECT_TRUE(off.read_partitions(1).empty());
}

// Sends one message per advance, to its recipients in turn; records what it is handed.
class Shouter final : public planner::Planner {
  public:
    Shouter(std::vector<std::string> to, std::mutex& m, std::condition_variable& cv)
        : to_(std::move(to)), mutex_(m), changed_(cv) {}
    std::string_view kind() const noexcept override { return "shouter"; }
    planner::AdvanceResult advance(const planner::PlannerContext& c) override {
        planner::AdvanceResult r;
        if (!to_.empty()) r.message = planner::ChatOut{to_[calls_ % to_.size()], "round " + std::to_string(c.step)};
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_;
        for (const auto& m : c.inbox) heard_.push_back(m.sender + ">" + m.recipient);
        changed_.notify_all();
        return r;
    }
    planner::EmitResult emit(const planner::PlannerContext&) override { return {"wait", std::nullopt}; }
    planner::PlannerMetrics metrics() const override { return {}; }
    planner::PlannerState state() const override { return {}; }
    std::uint64_t calls() const { return calls_; }                    // mutex held
    const std::vector<std::string>& heard() const { return heard_; }  // mutex held

  private:
    std::vector<std::string> to_;
    std::mutex& mutex_;
    std::condition_variable& changed_;
    std::uint64_t calls_ = 0;
    std::vector<std::string> heard_;
};

// Four engines on one router; every engine is allowed to address everyone, so that only the
// router's partitions decide what arrives. Returns what each engine's planner heard.
struct RouterRun {
    std::vector<std::vector<std::string>> heard;
    std::vector<planner::GatewayMetrics> metrics;
    std::uint64_t refused = 0;
};

RouterRun shout(const planner::ChatConfig& chat, const std::vector<std::vector<std::string>>& targets) {
    const std::vector<std::string> agents = {"hub", "s1", "s2", "s3"};
    ChatRouter router(chat, agents);
    std::mutex m;
    std::condition_variable cv;
    std::vector<Shouter*> planners;
    std::vector<std::unique_ptr<planner::PlannerEngine>> engines;
    for (std::size_t i = 0; i < agents.size(); ++i) {
        auto p = std::make_unique<Shouter>(targets[i], m, cv);
        planners.push_back(p.get());
        planner::EngineOptions o;
        o.agent_id = agents[i];
        o.room = chat.room;
        o.multi_agent = true;
        o.may_broadcast = true;
        for (const auto& a : agents) {
            if (a != agents[i]) o.peers.push_back(a);
        }
        engines.push_back(std::make_unique<planner::PlannerEngine>(
            std::move(p), o, [](const msg::Instruction&) { return true; }, router.sink(i)));
        router.attach(i, *engines.back());
    }
    for (auto& e : engines) e->start();
    constexpr std::uint64_t rounds = 6;
    for (std::uint64_t t = 0; t < rounds; ++t) {
        for (std::size_t i = 0; i < agents.size(); ++i) {
            msg::Observation o;
            o.agent_id = agents[i];
            o.step = t;
            engines[i]->post_observation(o);
        }
        std::unique_lock<std::mutex> lock(m);
        const bool all = cv.wait_for(lock, std::chrono::seconds(30), [&] {
            return std::all_of(planners.begin(), planners.end(), [&](Shouter* s) { return s->calls() > t; });
        });
        EXPECT_TRUE(all) << "round " << t;
    }
    // Each message's send is over before the next advance starts: the last round's messages are in.
    for (auto& e : engines) e->stop();
    RouterRun out;
    for (std::size_t i = 0; i < agents.size(); ++i) {
        out.heard.push_back(planners[i]->heard());
        out.metrics.push_back(engines[i]->metrics());
    }
    out.refused = router.refused();
    return out;
}

std::size_t count(const std::vector<std::string>& v, const std::string& what) {
    return static_cast<std::size_t>(std::count(v.begin(), v.end(), what));
}

TEST(CoopSwitchesChatRouter, ASpokesMessageNeverReachesAnotherSpoke) {
    // The hub talks to s2 and to everyone; s1 tries s2, everyone and the hub; s2 and s3 listen.
    const std::vector<std::vector<std::string>> targets = {{"s2", "@all"}, {"s2", "@all", "hub"}, {}, {}};
    const RouterRun r = shout({Mode::Centralised, "room", "hub", false}, targets);
    // The positive path on the same engines: the hub's messages arrive (released a round later).
    EXPECT_GE(count(r.heard[2], "hub>s2"), 2u);
    EXPECT_GE(count(r.heard[2], "hub>@all"), 2u);
    EXPECT_GE(count(r.heard[3], "hub>@all"), 2u);
    EXPECT_EQ(count(r.heard[3], "hub>s2"), 0u);
    EXPECT_EQ(count(r.heard[1], "hub>s2"), 0u);
    // s1 tried every round, and the router refused every attempt: nobody heard s1.
    EXPECT_EQ(r.metrics[1].chat_sent, 0u);
    EXPECT_EQ(r.metrics[1].chat_rejected, 6u);
    EXPECT_EQ(r.refused, 6u);
    for (std::size_t i = 0; i < 4; ++i) {
        for (const auto& h : r.heard[i]) EXPECT_NE(h.rfind("s1>", 0), 0u) << "engine " << i << " heard " << h;
    }

    // With replies on, s1 reaches the hub and still no spoke.
    const RouterRun replies = shout({Mode::Centralised, "room", "hub", true}, targets);
    EXPECT_GE(count(replies.heard[0], "s1>hub"), 1u);
    EXPECT_EQ(replies.metrics[1].chat_sent, 2u);  // rounds 2 and 5
    EXPECT_EQ(replies.metrics[1].chat_rejected, 4u);
    for (std::size_t i = 1; i < 4; ++i) {
        for (const auto& h : replies.heard[i]) EXPECT_NE(h.rfind("s1>", 0), 0u) << "spoke " << i << " heard " << h;
    }

    // Decentralised, the same attempts of s1 reach s2 and everyone.
    const RouterRun open = shout({Mode::Decentralised, "room", "", false}, targets);
    EXPECT_GE(count(open.heard[2], "s1>s2"), 1u);
    EXPECT_GE(count(open.heard[3], "s1>@all"), 1u);
    EXPECT_EQ(open.refused, 0u);
}

TEST(CoopSwitchesChatRouter, ASinkSendsOnlyAsItsOwnAgent) {
    ChatRouter router({Mode::Decentralised, "room", "", false}, {"a", "b"});
    auto sink = router.sink(0);
    msg::ChatMessage m;
    m.room = "room";
    m.sender = "b";  // not the sink's agent
    m.recipient = "@all";
    m.text = "hi";
    EXPECT_FALSE(sink(m));
    m.sender = "a";
    EXPECT_TRUE(sink(m));  // no reader attached: accepted, delivered to nobody
    EXPECT_EQ(router.refused(), 1u);
    EXPECT_EQ(router.delivered(), 0u);
    EXPECT_EQ(router.transcript().size(), 1u);
    EXPECT_THROW(router.sink(2), std::out_of_range);
}

}  // namespace
}  // namespace i2a::coop
