// The fallback chain's switching logic over scripted fakes (pure logic): when it moves on, when it
// comes back, what it counts and logs, and that a hung planner is abandoned within the budget.
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/fallback_planner.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using namespace std::chrono_literals;
using testing::context;

// A planner whose next calls succeed (an accepted reply), fail (a counted failure), or hang until
// released; it answers emits with its name.
class Fake final : public Planner {
  public:
    explicit Fake(std::string name) : name_(std::move(name)) {}
    enum class Mode { Ok, Fail, Hang, Throw };
    void set(Mode m) {
        std::lock_guard<std::mutex> lock(mutex_);
        mode_ = m;
    }
    void release() {
        std::lock_guard<std::mutex> lock(mutex_);
        released_ = true;
        cv_.notify_all();
    }
    std::string_view kind() const noexcept override { return "fake"; }
    AdvanceResult advance(const PlannerContext&) override {
        ++advances;
        run();
        return {};
    }
    EmitResult emit(const PlannerContext&) override {
        if (!run()) return {};
        return {name_, std::nullopt};
    }
    PlannerMetrics metrics() const override {
        std::lock_guard<std::mutex> lock(mutex_);
        return metrics_;
    }
    PlannerState state() const override { return {}; }
    void interrupt() noexcept override { release(); }
    std::string last_failure() const override { return name_ + " failed"; }
    std::atomic<int> advances{0};

  private:
    bool run() {
        std::unique_lock<std::mutex> lock(mutex_);
        ++metrics_.requests;
        switch (mode_) {
            case Mode::Ok:
                ++metrics_.replies_ok;
                return true;
            case Mode::Fail:
                ++metrics_.failures[static_cast<std::size_t>(FailureKind::Http5xx)];
                return false;
            case Mode::Throw:
                throw std::runtime_error("boom");
            case Mode::Hang:
                cv_.wait(lock, [this] { return released_; });
                ++metrics_.replies_ok;
                return true;
        }
        return false;
    }
    std::string name_;
    mutable std::mutex mutex_;
    std::condition_variable cv_;
    Mode mode_ = Mode::Ok;
    bool released_ = false;
    PlannerMetrics metrics_;
};

struct Chain {
    Fake* first;
    Fake* second;
    std::unique_ptr<FallbackPlanner> planner;
};

Chain make(FallbackConfig cfg) {
    auto a = std::make_unique<Fake>("A");
    auto b = std::make_unique<Fake>("B");
    Chain c{a.get(), b.get(), nullptr};
    std::vector<std::unique_ptr<Planner>> chain;
    chain.push_back(std::move(a));
    chain.push_back(std::move(b));
    c.planner = std::make_unique<FallbackPlanner>(cfg, std::move(chain));
    return c;
}

std::string emitted(Planner& p) { return p.emit(context("a", 1)).instruction.value_or(""); }

TEST(FallbackPlanner, MovesOnAfterNFailuresInARowAndNotBefore) {
    FallbackConfig cfg;
    cfg.failures = 3;
    cfg.latency_budget = 0ms;
    cfg.retry_primary = 1h;
    Chain c = make(cfg);
    EXPECT_EQ(emitted(*c.planner), "A");
    c.first->set(Fake::Mode::Fail);
    c.planner->advance(context("a", 1));
    c.planner->advance(context("a", 2));
    c.first->set(Fake::Mode::Ok);
    c.planner->advance(context("a", 3));  // a success resets the run of failures
    c.first->set(Fake::Mode::Fail);
    c.planner->advance(context("a", 4));
    c.planner->advance(context("a", 5));
    EXPECT_EQ(c.planner->active(), 0u);
    EXPECT_EQ(c.planner->metrics().fallback_switches, 0u);
    c.planner->advance(context("a", 6));  // the third in a row
    EXPECT_EQ(c.planner->active(), 1u);
    const PlannerMetrics m = c.planner->metrics();
    EXPECT_EQ(m.fallback_switches, 1u);
    EXPECT_EQ(m.fallback_active, 1u);
    EXPECT_EQ(m.failure(FailureKind::Http5xx), 5u);  // summed over the chain
    EXPECT_EQ(emitted(*c.planner), "B");
    const auto events = c.planner->take_events();
    ASSERT_EQ(events.size(), 1u);
    EXPECT_NE(events[0].find("#0 (fake) replaced by #1 (fake) after 3 failed calls in a row"), std::string::npos)
        << events[0];
    EXPECT_TRUE(c.planner->take_events().empty());
}

TEST(FallbackPlanner, AFailedEmitMovesOnAndTheNextPlannerAnswersTheSameEmit) {
    FallbackConfig cfg;
    cfg.failures = 1;
    cfg.latency_budget = 0ms;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Fail);
    EXPECT_EQ(emitted(*c.planner), "B");
    EXPECT_EQ(c.planner->active(), 1u);
}

TEST(FallbackPlanner, AThrowingPlannerCountsAsAFailureAndNothingEscapes) {
    FallbackConfig cfg;
    cfg.failures = 2;
    cfg.latency_budget = 0ms;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Throw);
    EXPECT_NO_THROW(c.planner->advance(context("a", 1)));
    EXPECT_NO_THROW(c.planner->advance(context("a", 2)));
    EXPECT_EQ(c.planner->active(), 1u);
    EXPECT_EQ(c.planner->metrics().failure(FailureKind::Exception), 2u);
}

TEST(FallbackPlanner, ProbesTheFirstAndGoesBackWhenItAnswers) {
    FallbackConfig cfg;
    cfg.failures = 1;
    cfg.latency_budget = 0ms;
    cfg.retry_primary = 50ms;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Fail);
    c.planner->advance(context("a", 1));
    ASSERT_EQ(c.planner->active(), 1u);
    const int first_calls = c.first->advances;
    c.planner->advance(context("a", 2));  // before retry_primary: no probe
    EXPECT_EQ(c.first->advances, first_calls);
    EXPECT_EQ(c.second->advances, 1);
    // Still failing: a probe goes to the first, the second keeps serving.
    ASSERT_TRUE(testing::eventually([&] {
        c.planner->advance(context("a", 3));
        return c.planner->metrics().fallback_probes >= 1;
    }));
    EXPECT_EQ(c.planner->active(), 1u);
    EXPECT_EQ(c.planner->metrics().fallback_returns, 0u);
    c.first->set(Fake::Mode::Ok);
    ASSERT_TRUE(testing::eventually([&] {
        c.planner->advance(context("a", 4));
        return c.planner->active() == 0;
    }));
    const PlannerMetrics m = c.planner->metrics();
    EXPECT_EQ(m.fallback_returns, 1u);
    EXPECT_GE(m.fallback_probes, 2u);
    EXPECT_EQ(emitted(*c.planner), "A");
    bool logged = false;
    for (const auto& e : c.planner->take_events())
        logged |= e.find("answered a probe; back to it") != std::string::npos;
    EXPECT_TRUE(logged);
}

TEST(FallbackPlanner, AHungCallIsAbandonedAfterTheLatencyBudgetAndTheNextAnswers) {
    FallbackConfig cfg;
    cfg.failures = 5;
    cfg.latency_budget = 100ms;
    cfg.retry_primary = 50ms;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Hang);
    // The emit of the hung planner is abandoned; the second answers this very emit.
    EXPECT_EQ(emitted(*c.planner), "B");
    EXPECT_EQ(c.planner->active(), 1u);
    PlannerMetrics m = c.planner->metrics();
    EXPECT_EQ(m.fallback_over_budget, 1u);
    EXPECT_EQ(m.failure(FailureKind::Timeout), 1u);
    // While the abandoned emit still runs, probes find the first busy and stay on the second.
    c.first->set(Fake::Mode::Ok);
    ASSERT_TRUE(testing::eventually([&] {
        c.planner->advance(context("a", 2));
        return c.planner->metrics().fallback_probes >= 1;
    }));
    EXPECT_EQ(c.planner->active(), 0u) << "an advance probe runs on its own worker, not behind the hung emit";
}

TEST(FallbackPlanner, TheLastPlannerStaysInUseWhateverItDoes) {
    FallbackConfig cfg;
    cfg.failures = 1;
    cfg.latency_budget = 0ms;
    cfg.retry_primary = 1h;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Fail);
    c.second->set(Fake::Mode::Fail);
    for (int i = 0; i < 5; ++i) c.planner->advance(context("a", static_cast<std::uint64_t>(i)));
    EXPECT_EQ(c.planner->active(), 1u);
    EXPECT_EQ(c.planner->metrics().fallback_switches, 1u);
}

TEST(FallbackPlanner, DestroyingItWhileACallHangsReturns) {
    FallbackConfig cfg;
    cfg.latency_budget = 50ms;
    Chain c = make(cfg);
    c.first->set(Fake::Mode::Hang);
    EXPECT_EQ(emitted(*c.planner), "B");
    c.planner.reset();  // interrupts the hung fake and joins its workers
    SUCCEED();
}

TEST(FallbackPlanner, AnEmptyChainIsAConfigurationError) {
    EXPECT_THROW(FallbackPlanner(FallbackConfig{}, {}), ConfigError);
}

GatewayConfig parse(const testing::TempDir& dir, const std::string& text) {
    return load_gateway_config(dir.write("scenario.yaml", text), "a");
}

TEST(FallbackConfig, ReadsTheChainAndItsKeys) {
    testing::TempDir dir;
    dir.write("r.yaml", "instructions: [go]\n");
    const GatewayConfig g = parse(dir, R"(agents:
  - id: a
    planner:
      kind: fallback
      task: Reach the goal.
      instruction_mode: {kind: fixed_cadence, every: 8}
      failures: 2
      latency_budget: 3s
      retry_primary: 15s
      chain:
        - {kind: openai, model: m, base_url: "http://127.0.0.1:9/v1"}
        - {kind: replay, file: r.yaml, task: Other.}
)");
    const PlannerConfig& p = g.planner;
    EXPECT_EQ(p.kind, PlannerKind::Fallback);
    EXPECT_EQ(p.fallback.failures, 2);
    EXPECT_EQ(p.fallback.latency_budget, 3s);
    EXPECT_EQ(p.fallback.retry_primary, 15s);
    ASSERT_EQ(p.chain.size(), 2u);
    EXPECT_EQ(p.chain[0].kind, PlannerKind::OpenAi);
    EXPECT_EQ(p.chain[0].task, "Reach the goal.");  // inherited
    EXPECT_EQ(p.chain[1].task, "Other.");
    EXPECT_EQ(p.chain[1].replay.entries.size(), 1u);
    EXPECT_EQ(p.chain[1].mode.kind, InstructionMode::Kind::FixedCadence);
    // The chain spends what its first planner would.
    EXPECT_EQ(p.budget.min_period, 2s);
    EXPECT_EQ(p.budget.max_requests, 1000u);

    const GatewayConfig d =
        parse(dir, "agents:\n  - id: a\n    planner: {kind: fallback, chain: [{kind: replay, file: r.yaml}]}\n");
    EXPECT_EQ(d.planner.fallback.failures, 3);
    EXPECT_EQ(d.planner.fallback.latency_budget, 10s);
    EXPECT_EQ(d.planner.fallback.retry_primary, 30s);
    EXPECT_EQ(d.planner.budget.min_period, 0s);
}

TEST(FallbackConfig, ErrorsNameFileLineAndKey) {
    testing::TempDir dir;
    dir.write("r.yaml", "instructions: [go]\n");
    struct Case {
        const char* yaml;
        const char* expected;
    };
    const Case cases[] = {
        {"agents:\n  - id: a\n    planner: {kind: fallback}\n", ":3: 'agents[0].planner.chain': missing"},
        {"agents:\n  - id: a\n    planner: {kind: fallback, chain: []}\n",
         "'agents[0].planner.chain': needs at least one"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      chain:\n        - {kind: replay, file: "
         "r.yaml}\n"
         "        - {kind: fallback, chain: []}\n",
         ":7: 'agents[0].planner.chain[1].kind': a fallback chain holds"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      chain:\n        - {kind: replay, file: r.yaml, "
         "budget: {max_requests: 3}}\n",
         ":6: 'agents[0].planner.chain[0].budget': set it on the fallback planner"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      chain:\n        - {kind: openai}\n",
         "'agents[0].planner.chain[0].model': missing"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      failures: 0\n      chain: [{kind: human}]\n",
         ":5: 'agents[0].planner.failures'"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      latency_budget: soon\n      chain: [{kind: "
         "human}]\n",
         ":5: 'agents[0].planner.latency_budget'"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      retry_primary: 0s\n      chain: [{kind: "
         "human}]\n",
         ":5: 'agents[0].planner.retry_primary': must be at least 1ms"},
        {"agents:\n  - id: a\n    planner:\n      kind: fallback\n      retries: 2\n      chain: [{kind: human}]\n",
         ":5: 'agents[0].planner.retries': unknown key"},
    };
    for (const Case& c : cases) {
        std::string error = "no error";
        try {
            parse(dir, c.yaml);
        } catch (const ConfigError& e) {
            error = e.what();
        }
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.yaml << "\n-> " << error;
        EXPECT_NE(error.find("scenario.yaml"), std::string::npos) << error;
    }
}

}  // namespace
}  // namespace i2a::planner
