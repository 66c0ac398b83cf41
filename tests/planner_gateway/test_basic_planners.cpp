// The planners that need no model: scripted rules, replay files and a person at a terminal.
#include <gtest/gtest.h>
#include <unistd.h>

#include <future>
#include <sstream>
#include <thread>

#include "i2a/planner_gateway/basic_planners.hpp"
#include "latency_sampler.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using namespace std::chrono_literals;

ScriptedRule rule(const std::string& say) {
    ScriptedRule r;
    r.say = say;
    return r;
}

TEST(ScriptedPlanner, FirstMatchingRuleWins) {
    PlannerConfig cfg;
    cfg.agent_id = "a";
    ScriptedRule stuck = rule("Turn around");
    stuck.after_stop = "stuck";
    ScriptedRule onion = rule("Put the onion in the pot");
    onion.text_contains = "holding onion";
    onion.message_to = "@all";
    onion.message_text = "onion going in";
    ScriptedRule hot = rule("Step back");
    hot.feature = 1;
    hot.above = 1.0;
    hot.step_at_least = 10;
    ScriptedRule regex = rule("Serve");
    regex.text_matches = "soup (is )?ready";
    ScriptedRule asked = rule("Help chef_1");
    asked.inbox_contains = "help";
    cfg.scripted.rules = {stuck, onion, hot, regex, asked, rule("Walk to the onions")};
    ScriptedPlanner p(cfg);

    auto emit_text = [&](PlannerContext c) { return p.emit(c).instruction.value_or("<none>"); };
    EXPECT_EQ(emit_text(testing::context("a", 1, "empty hands")), "Walk to the onions");
    const EmitResult onion_emit = p.emit(testing::context("a", 2, "holding onion"));
    EXPECT_EQ(*onion_emit.instruction, "Put the onion in the pot");
    ASSERT_TRUE(onion_emit.message);
    EXPECT_EQ(onion_emit.message->to, "@all");
    EXPECT_EQ(emit_text(testing::context("a", 9, "x")), "Walk to the onions");    // feature 1 is 1.5 but step < 10
    EXPECT_EQ(emit_text(testing::context("a", 10, "x")), "Step back");
    EXPECT_EQ(emit_text(testing::context("a", 3, "the soup ready")), "Serve");
    PlannerContext chat = testing::context("a", 4, "x");
    msg::ChatMessage m;
    m.text = "can you help me?";
    chat.inbox = {m};
    EXPECT_EQ(emit_text(chat), "Help chef_1");
    PlannerContext stopped = testing::context("a", 5, "holding onion");
    stopped.instruction_id = 3;
    stopped.last_stop = msg::StopEvent{"a", 0, 3, 5, 0.2f, msg::StopCause::Stuck, 0};
    EXPECT_EQ(emit_text(stopped), "Turn around");
    stopped.last_stop->instruction_id = 2;  // a stop of an older instruction does not count
    EXPECT_EQ(emit_text(stopped), "Put the onion in the pot");
}

TEST(ScriptedPlanner, AdvanceDraftsAndAsksToEmitWhenTheDraftChanges) {
    PlannerConfig cfg;
    ScriptedRule onion = rule("Put the onion in the pot");
    onion.text_contains = "holding onion";
    cfg.scripted.rules = {onion};
    ScriptedPlanner p(cfg);
    AdvanceResult r = p.advance(testing::context("a", 1, "empty"));
    EXPECT_FALSE(r.wants_emit);
    EXPECT_FALSE(p.emit(testing::context("a", 1, "empty")).instruction);  // no rule matches: nothing
    PlannerContext c = testing::context("a", 2, "holding onion");
    r = p.advance(c);
    EXPECT_TRUE(r.wants_emit);
    EXPECT_EQ(p.state().draft_instruction, "Put the onion in the pot");
    c.instruction = "Put the onion in the pot";
    EXPECT_FALSE(p.advance(c).wants_emit);  // already in force
}

PlannerConfig replay_config(std::vector<ReplayEntry> entries) {
    PlannerConfig cfg;
    cfg.replay.entries = std::move(entries);
    return cfg;
}

TEST(ReplayPlanner, IssuesEntriesInOrderHonouringTheirSteps) {
    ReplayEntry a{"Go left", std::nullopt, std::nullopt, ""};
    ReplayEntry b{"Go right", 20, std::string("@all"), "turning"};
    ReplayPlanner p(replay_config({a, b}));
    EXPECT_FALSE(p.advance(testing::context("a", 0)).wants_emit);  // untimed: the mode decides
    EXPECT_EQ(*p.emit(testing::context("a", 0)).instruction, "Go left");
    EXPECT_FALSE(p.advance(testing::context("a", 10)).wants_emit);
    EXPECT_FALSE(p.emit(testing::context("a", 10)).instruction);  // not before step 20
    EXPECT_TRUE(p.advance(testing::context("a", 20)).wants_emit);
    const EmitResult r = p.emit(testing::context("a", 21));
    EXPECT_EQ(*r.instruction, "Go right");
    EXPECT_EQ(r.message->text, "turning");
    EXPECT_FALSE(p.emit(testing::context("a", 30)).instruction);  // the file is done
    EXPECT_EQ(p.issued(), 2u);
}

TEST(ReplayPlanner, LoopsAndItsSimulatedLatencyIsInterruptible) {
    PlannerConfig cfg = replay_config({{"One", std::nullopt, std::nullopt, ""}, {"Two", std::nullopt, std::nullopt, ""}});
    cfg.replay.loop = true;
    cfg.replay.advance_latency.mean = 60s;
    ReplayPlanner p(cfg);
    EXPECT_EQ(*p.emit(testing::context("a", 0)).instruction, "One");
    EXPECT_EQ(*p.emit(testing::context("a", 1)).instruction, "Two");
    EXPECT_EQ(*p.emit(testing::context("a", 2)).instruction, "One");
    auto slow = std::async(std::launch::async, [&] { return p.advance(testing::context("a", 3)); });
    EXPECT_EQ(slow.wait_for(50ms), std::future_status::timeout);  // it is simulating reasoning
    p.interrupt();
    EXPECT_EQ(slow.wait_for(20s), std::future_status::ready);
}

TEST(LatencySampler, DrawsALogNormalWithTheGivenMeanAndP95) {
    // The paper's measured VLM latency (online planning, Minecraft): mean 1,037 ms, p95 1,701 ms.
    LatencySampler sampler(LatencyModel{std::chrono::milliseconds(1037), std::chrono::milliseconds(1701)}, 7);
    std::vector<double> ms;
    for (int i = 0; i < 20000; ++i) ms.push_back(static_cast<double>(sampler.next().count()));
    double sum = 0;
    for (double v : ms) sum += v;
    std::sort(ms.begin(), ms.end());
    EXPECT_NEAR(sum / static_cast<double>(ms.size()), 1037.0, 1037.0 * 0.02);
    EXPECT_NEAR(ms[ms.size() * 95 / 100], 1701.0, 1701.0 * 0.03);
    LatencySampler fixed(LatencyModel{std::chrono::milliseconds(40), std::chrono::milliseconds(0)}, 7);
    EXPECT_EQ(fixed.next(), std::chrono::milliseconds(40));
}

TEST(LatencySampler, EveryBlockOfDrawsHasOneDrawInEachBandOfProbability) {
    // Stratified draws: in each block of kStrata, exactly one falls in each band [k/n, (k+1)/n) of
    // the model's distribution, so a short run's mean is close to the model's (independent draws
    // of this model, coefficient of variation 0.36, miss it by 4.7 % on average over 56 draws).
    const LatencyModel model{std::chrono::milliseconds(1222), std::chrono::milliseconds(2036)};
    const double z = 1.6448536269514722;
    const double sigma = z - std::sqrt(z * z - 2.0 * std::log(2036.0 / 1222.0));
    const double mu = std::log(1222.0) - sigma * sigma / 2.0;
    constexpr std::size_t n = LatencySampler::kStrata;
    for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
        LatencySampler sampler(model, seed);
        double sum = 0;
        for (int block = 0; block < 7; ++block) {
            std::vector<int> per_band(n, 0);
            for (std::size_t i = 0; i < n; ++i) {
                const double ms = static_cast<double>(sampler.next().count());
                sum += ms;
                const double p = 0.5 * std::erfc(-(std::log(ms) - mu) / sigma / std::sqrt(2.0));
                ++per_band[std::min<std::size_t>(n - 1, static_cast<std::size_t>(p * n))];
            }
            // Rounding to whole milliseconds can move a draw across a band edge (< 1 ms).
            int misplaced = 0;
            for (int c : per_band) misplaced += c != 1;
            EXPECT_LE(misplaced, 2) << "seed " << seed << " block " << block;
        }
        EXPECT_NEAR(sum / (7 * n), 1222.0, 1222.0 * 0.04) << "seed " << seed;
    }
    EXPECT_NEAR(LatencySampler::standard_normal_quantile(0.975), 1.959963984540054, 1e-9);
    EXPECT_NEAR(LatencySampler::standard_normal_quantile(0.5), 0.0, 1e-9);
}

class Pipe {
public:
    Pipe() {
        if (::pipe(fds_) != 0) throw std::runtime_error("pipe failed");
    }
    ~Pipe() {
        ::close(fds_[0]);
        if (fds_[1] >= 0) ::close(fds_[1]);
    }
    int read_end() const { return fds_[0]; }
    void type(const std::string& text) { ASSERT_EQ(::write(fds_[1], text.data(), text.size()), static_cast<ssize_t>(text.size())); }

private:
    int fds_[2];
};

TEST(HumanPlanner, TypedLinesBecomeInstructionsAndChat) {
    Pipe pipe;
    std::ostringstream out;
    PlannerConfig cfg;
    cfg.limits.max_instruction_chars = 40;
    HumanPlanner p(cfg, pipe.read_end(), out);
    pipe.type("/help\nWalk to the onions\n@chef_1 I take onions\n" + std::string(50, 'x') + "\nStir the pot\n");
    PlannerContext c = testing::context("chef_0", 3, "at the counter");
    msg::ChatMessage m;
    m.sender = "chef_1";
    m.recipient = "chef_0";
    m.round = 2;
    m.text = "ok, I cut";
    c.inbox = {m};
    // The input thread reads asynchronously: poll advance until both instructions are queued.
    AdvanceResult r;
    for (int i = 0; i < 2000 && p.state().plan != "2 typed instructions waiting"; ++i) std::this_thread::sleep_for(5ms);
    r = p.advance(c);
    EXPECT_TRUE(r.wants_emit);
    ASSERT_TRUE(r.message);
    EXPECT_EQ(r.message->to, "chef_1");
    EXPECT_EQ(r.message->text, "I take onions");
    EXPECT_EQ(*p.emit(c).instruction, "Walk to the onions");
    EXPECT_EQ(*p.emit(c).instruction, "Stir the pot");
    EXPECT_FALSE(p.emit(c).instruction);
    const std::string shown = out.str();
    EXPECT_NE(shown.find("type an instruction"), std::string::npos) << shown;
    EXPECT_NE(shown.find("instruction too long"), std::string::npos) << shown;
    EXPECT_NE(shown.find("[step 3]"), std::string::npos) << shown;
    EXPECT_NE(shown.find("at the counter"), std::string::npos) << shown;
    EXPECT_NE(shown.find("[chat] [round 2] chef_1 -> you: ok, I cut"), std::string::npos) << shown;
}

TEST(HumanPlanner, StopsWithoutWaitingForAKeypress) {
    Pipe pipe;
    std::ostringstream out;
    auto p = std::make_unique<HumanPlanner>(PlannerConfig{}, pipe.read_end(), out);
    auto done = std::async(std::launch::async, [&] { p.reset(); });
    EXPECT_EQ(done.wait_for(20s), std::future_status::ready);
}

}  // namespace
}  // namespace i2a::planner
