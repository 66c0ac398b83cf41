// Reliability, real HTTP on loopback, no DDS: the `openai` planner against every fault of the
// misbehaving endpoint (each counted under its own kind, the draft kept), and a fallback chain
// whose first planner is that endpoint and whose second is a replay file: it switches over when
// the endpoint fails and back when it answers again, and counts and logs both switches.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "fault_server.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/engine.hpp"
#include "i2a/planner_gateway/factory.hpp"
#include "i2a/planner_gateway/openai_planner.hpp"
#include "i2a_test/temp_dir.hpp"

namespace i2a::faults {
namespace {

using namespace std::chrono_literals;
using planner::FailureKind;

planner::PlannerContext context(std::uint64_t step) {
    planner::PlannerContext c;
    c.agent_id = "a0";
    c.step = step;
    auto o = std::make_shared<msg::Observation>();
    o->agent_id = "a0";
    o->step = step;
    o->image_encoding = msg::ImageEncoding::Rgb8;
    o->image_width = 8;
    o->image_height = 8;
    o->image_data.assign(8 * 8 * 3, 100);
    o->text_state = "position 0.1 0.2";
    c.observation = o;
    return c;
}

struct Expected {
    Fault fault;
    std::optional<FailureKind> kind;  // none: the reply is accepted
};

TEST(OpenAiPlannerFaults, EveryFaultIsCountedUnderItsKindAndTheDraftSurvives) {
    FaultServerOptions so;
    so.slow_delay = 300ms;  // below the planner's timeout: slow, not failed
    FaultServer server(so);
    planner::PlannerConfig cfg;
    cfg.agent_id = "a0";
    cfg.kind = planner::PlannerKind::OpenAi;
    cfg.openai.base_url = server.base_url();
    cfg.openai.model = "fault-model";
    cfg.openai.timeout = 1s;
    cfg.openai.retry.max_retries = 0;
    planner::OpenAiPlanner p(cfg);

    ASSERT_TRUE(p.advance(context(1)).updated);
    ASSERT_EQ(p.state().draft_instruction, "go to the goal");
    const Expected cases[] = {
        {Fault::Slow, std::nullopt},
        {Fault::Hang, FailureKind::Timeout},
        {Fault::ServerError, FailureKind::Http5xx},
        {Fault::RateLimited, FailureKind::RateLimited},
        {Fault::Garbage, FailureKind::MalformedJson},
        {Fault::Truncated, FailureKind::Truncated},
        {Fault::Refusal, FailureKind::Refusal},
        {Fault::Reset, FailureKind::Connection},
        {Fault::Ok, std::nullopt},
    };
    std::uint64_t step = 2;
    for (const Expected& c : cases) {
        server.set(c.fault);
        const planner::PlannerMetrics before = p.metrics();
        const std::size_t requests_before = server.requests_in(c.fault);
        p.advance(context(step++));
        const planner::PlannerMetrics after = p.metrics();
        EXPECT_GT(server.requests_in(c.fault), requests_before) << to_string(c.fault);
        if (c.kind) {
            EXPECT_EQ(after.failure(*c.kind), before.failure(*c.kind) + 1)
                << to_string(c.fault) << ": " << p.last_failure();
            EXPECT_EQ(after.total_failures(), before.total_failures() + 1)
                << to_string(c.fault) << ": " << p.last_failure();
            EXPECT_EQ(after.replies_ok, before.replies_ok) << to_string(c.fault);
        } else {
            EXPECT_EQ(after.total_failures(), before.total_failures())
                << to_string(c.fault) << ": " << p.last_failure();
            EXPECT_EQ(after.replies_ok, before.replies_ok + 1) << to_string(c.fault);
        }
        // What was accepted before is never lost: the draft is still there for the next emit.
        EXPECT_EQ(p.state().draft_instruction, "go to the goal") << to_string(c.fault);
    }
    const std::size_t requests = server.requests();
    EXPECT_EQ(p.emit(context(step)).instruction.value_or(""), "go to the goal");
    EXPECT_EQ(server.requests(), requests) << "answered from the draft, without a request";
}

// A controller stand-in: posts an observation every 20 ms and records every instruction.
struct Loop {
    explicit Loop(planner::PlannerEngine& e) : engine(e) {
        thread = std::thread([this] {
            for (std::uint64_t step = 1; !done; ++step) {
                auto o = std::make_shared<msg::Observation>();
                o->agent_id = "a0";
                o->step = step;
                o->text_state = "position 0.1 0.2";
                engine.post_observation(std::shared_ptr<const msg::Observation>(o));
                std::this_thread::sleep_for(20ms);
            }
        });
    }
    ~Loop() {
        done = true;
        thread.join();
    }
    planner::PlannerEngine& engine;
    std::atomic<bool> done{false};
    std::thread thread;
};

TEST(FallbackChain, SwitchesToTheReplayPlannerWhenTheEndpointFailsAndBackWhenItAnswers) {
    FaultServer server;
    test_support::TempDir dir("fallback_chain");
    dir.write("hold.yaml", "loop: true\ninstructions: [hold position]\n");
    const std::string scenario = dir.write("scenario.yaml",
                                           "agents:\n"
                                           "  - id: a0\n"
                                           "    planner:\n"
                                           "      kind: fallback\n"
                                           "      instruction_mode: {kind: fixed_cadence, every: 4}\n"
                                           "      budget: {min_period: 50ms}\n"
                                           "      failures: 2\n"
                                           "      latency_budget: 3s\n"
                                           "      retry_primary: 1s\n"
                                           "      chain:\n"
                                           "        - {kind: openai, base_url: \"" +
                                               server.base_url() +
                                               "\", model: fault-model, timeout: 1s, retry: {max_retries: 0}}\n"
                                               "        - {kind: replay, file: hold.yaml}\n");
    const planner::GatewayConfig g = planner::load_gateway_config(scenario, "a0");
    planner::EngineOptions o;
    o.agent_id = "a0";
    o.planner_name = "fallback";
    o.mode = g.planner.mode;
    o.budget = g.planner.budget;
    std::mutex mutex;
    std::vector<std::string> issued;
    std::vector<std::string> log;
    o.log = [&](const std::string& line) {
        std::lock_guard<std::mutex> lock(mutex);
        log.push_back(line);
    };
    planner::PlannerEngine engine(
        planner::make_planner(g.planner, std::cerr), o,
        [&](const msg::Instruction& i) {
            std::lock_guard<std::mutex> lock(mutex);
            issued.push_back(i.text);
            return true;
        },
        [](const msg::ChatMessage&) { return true; });
    engine.start();
    Loop loop(engine);
    auto count = [&](const std::string& text) {
        std::lock_guard<std::mutex> lock(mutex);
        return std::count(issued.begin(), issued.end(), text);
    };
    auto eventually = [](const std::function<bool()>& f) {
        const auto deadline = std::chrono::steady_clock::now() + 30s;
        while (!f() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(10ms);
        return f();
    };
    // The endpoint answers: its instructions go out.
    ASSERT_TRUE(eventually([&] { return count("go to the goal") >= 2; }));
    EXPECT_EQ(count("hold position"), 0);
    // It fails: after two failed calls in a row the replay planner takes over.
    server.set(Fault::ServerError);
    ASSERT_TRUE(eventually([&] { return engine.metrics().planner.fallback_switches == 1; }));
    EXPECT_EQ(engine.metrics().planner.fallback_active, 1u);
    ASSERT_TRUE(eventually([&] { return count("hold position") >= 2; }));
    EXPECT_GE(engine.metrics().planner.failure(FailureKind::Http5xx), 2u);
    // Still failing: the probes (every second) keep failing and the replay planner stays.
    ASSERT_TRUE(eventually([&] { return engine.metrics().planner.fallback_probes >= 1; }));
    EXPECT_EQ(engine.metrics().planner.fallback_active, 1u);
    EXPECT_EQ(engine.metrics().planner.fallback_returns, 0u);
    // It answers again: the next probe succeeds and the chain goes back to it.
    server.set(Fault::Ok);
    ASSERT_TRUE(eventually([&] { return engine.metrics().planner.fallback_returns == 1; }));
    EXPECT_EQ(engine.metrics().planner.fallback_active, 0u);
    const auto before = count("go to the goal");
    ASSERT_TRUE(eventually([&] { return count("go to the goal") >= before + 2; }));
    // A hang is abandoned after the latency budget (3 s) rather than waited for; here the
    // planner's own timeout (1 s) comes first, so it counts as a timeout failure.
    server.set(Fault::Hang);
    ASSERT_TRUE(eventually([&] { return engine.metrics().planner.fallback_switches == 2; }));
    EXPECT_GE(engine.metrics().planner.failure(FailureKind::Timeout), 1u);
    server.set(Fault::Ok);
    ASSERT_TRUE(eventually([&] { return engine.metrics().planner.fallback_returns == 2; }));
    loop.done = true;
    engine.stop();
    std::lock_guard<std::mutex> lock(mutex);
    std::string all;
    for (const auto& l : log) all += l + "\n";
    EXPECT_NE(all.find("planner: fallback: #0 (openai) replaced by #1 (replay) after 2 failed calls in a row"),
              std::string::npos)
        << all;
    EXPECT_NE(all.find("planner: fallback: #0 (openai) answered a probe; back to it from #1 (replay)"),
              std::string::npos)
        << all;
}

}  // namespace
}  // namespace i2a::faults
