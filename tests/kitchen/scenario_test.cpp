// The kitchen's example scenarios run through run_scenario over real DDS, once per vendor: two
// chefs with decentralised chat, hub chat (a spoke's chat never reaches the other chef), and
// language-model planners against a loopback chat-completions server.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "chat_server.hpp"
#include "i2a/agent/run.hpp"
#include "i2a/kitchen/environment.hpp"
#include "i2a/kitchen/kind.hpp"
#include "test_support.hpp"

namespace i2a::kitchen {
namespace {

using namespace i2a::agent::testing;
using agent::RunReport;

std::string read_text(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Replaces every occurrence of `from` (which must occur) in `text`.
std::string replace(std::string text, const std::string& from, const std::string& to) {
    std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the scenario";
    for (; at != std::string::npos; at = text.find(from, at + to.size())) text.replace(at, from.size(), to);
    return text;
}

/// An example scenario rewritten for this test: the vendor under test, the test's domain, a chat
/// room of this process, and `edits` (from -> to) on top.
std::string example(const std::string& name, const std::map<std::string, std::string>& edits = {}) {
    std::string yaml = read_text(std::string(I2A_KITCHEN_EXAMPLES) + "/" + name);
    const std::size_t line = yaml.find("transport:");
    const std::size_t end = yaml.find('\n', line);
    yaml.replace(line, end + 1 - line, transport_yaml());
    yaml = replace(yaml, "room: kitchen", "room: kitchen" + std::to_string(::getpid()) + "_");
    for (const auto& [from, to] : edits) yaml = replace(yaml, from, to);
    return yaml;
}

double figure(const RunReport& r, const std::string& name) {
    for (const auto& [n, v] : r.env.last_episode) {
        if (n == name) return v;
    }
    ADD_FAILURE() << "the report has no figure '" << name << "'";
    return -1;
}

const agent::AgentMetrics& agent_of(const RunReport& r, const std::string& id) {
    for (const auto& a : r.agents) {
        if (a.id == id) return a;
    }
    throw std::runtime_error("no agent " + id + " in the report");
}

RunReport run(const std::string& yaml, const agent::EnvironmentRegistry& registry, agent::RunOptions o = {}) {
    TempDir dir("kitchen");
    const agent::Scenario s = agent::load_scenario(dir.write("scenario.yaml", yaml), registry);
    o.timeout = 120s;
    return agent::run_scenario(s, registry, o);
}

agent::EnvironmentRegistry kitchen_registry() {
    agent::EnvironmentRegistry r;
    r.add(environment_kind());
    return r;
}

// ---- the kitchen planner, with a tap: what each chef's planner hears, and one chef that talks ----

struct ChatLog {
    std::mutex mutex;
    std::map<std::string, std::map<std::string, std::size_t>> heard;  ///< listener -> sender -> messages
    std::size_t from(const std::string& listener, const std::string& sender) {
        std::lock_guard<std::mutex> lock(mutex);
        return heard[listener][sender];
    }
};

// Wraps the kitchen planner: records the inbox, and (when `talks`) also sends "still here" to the
// partner on every advance in which the kitchen planner says nothing.
class Tapped final : public planner::Planner {
  public:
    Tapped(std::unique_ptr<planner::Planner> inner, std::string self, std::string partner, bool talks,
           std::shared_ptr<ChatLog> log)
        : inner_(std::move(inner)),
          self_(std::move(self)),
          partner_(std::move(partner)),
          talks_(talks),
          log_(std::move(log)) {}
    std::string_view kind() const noexcept override { return inner_->kind(); }
    planner::AdvanceResult advance(const planner::PlannerContext& c) override {
        hear(c);
        planner::AdvanceResult r = inner_->advance(c);
        if (talks_ && !r.message) r.message = planner::ChatOut{partner_, "still here"};
        return r;
    }
    planner::EmitResult emit(const planner::PlannerContext& c) override {
        hear(c);
        return inner_->emit(c);
    }
    planner::PlannerMetrics metrics() const override { return inner_->metrics(); }
    planner::PlannerState state() const override { return inner_->state(); }

  private:
    void hear(const planner::PlannerContext& c) {
        std::lock_guard<std::mutex> lock(log_->mutex);
        for (const auto& m : c.inbox) {
            if (seen_.insert({m.sender, m.sequence_number}).second) ++log_->heard[self_][m.sender];
        }
    }
    std::unique_ptr<planner::Planner> inner_;
    std::string self_, partner_;
    bool talks_;
    std::shared_ptr<ChatLog> log_;
    std::set<std::pair<std::string, std::uint64_t>> seen_;
};

agent::EnvironmentRegistry tapped_registry(const std::string& talker, const std::shared_ptr<ChatLog>& log) {
    agent::EnvironmentKind k = environment_kind();
    auto make = k.make_planner;
    k.make_planner = [make, talker, log](const agent::EnvironmentSetup& s, std::size_t i,
                                         const planner::GatewayConfig& g) -> std::unique_ptr<planner::Planner> {
        return std::make_unique<Tapped>(make(s, i, g), s.agents[i], s.agents[1 - i], s.agents[i] == talker, log);
    };
    agent::EnvironmentRegistry r;
    r.add(k);
    return r;
}

// ---- two chefs, decentralised chat ----

TEST(KitchenScenario, TwoChefsWithDecentralisedChatServeSoups) {
    I2A_REQUIRE_VENDOR();
    const RunReport r = run(example("two_agents.yaml"), kitchen_registry());
    ASSERT_TRUE(r.ok()) << r.error;
    EXPECT_EQ(r.env.steps, 400u);
    const double soups = figure(r, "soups_served");
    EXPECT_GT(soups, 0.0);
    EXPECT_EQ(figure(r, "score"), 20.0 * soups);
    EXPECT_EQ(figure(r, "invalid_actions"), 0.0);
    ASSERT_EQ(r.agents.size(), 2u);
    for (const auto& a : r.agents) {
        EXPECT_EQ(a.steps, 400u) << a.id;
        EXPECT_GE(a.instructions, 2u) << a.id;
        EXPECT_EQ(a.refused_instructions, 0u) << a.id << ": every instruction is in the kitchen's vocabulary";
        ASSERT_TRUE(a.planner) << a.id;
        EXPECT_GE(a.planner->chat_sent, 1u) << a.id << " claims its role";
        EXPECT_GE(a.planner->chat_received, 1u) << a.id << " hears its partner's claim";
    }
}

// ---- hub chat: the hub reaches the spoke; the spoke reaches no one ----

TEST(KitchenScenario, InHubModeOnlyTheHubReachesTheOtherChef) {
    I2A_REQUIRE_VENDOR();
    // The positive path first, with the same planners and the same talking chef: with
    // decentralised chat, chef_1's "still here" and chef_0's claim both arrive.
    auto open_log = std::make_shared<ChatLog>();
    const RunReport open = run(example("two_agents.yaml"), tapped_registry("chef_1", open_log));
    ASSERT_TRUE(open.ok()) << open.error;
    EXPECT_GE(open_log->from("chef_0", "chef_1"), 10u) << "the talking chef reaches its partner when chat is open";
    EXPECT_GE(open_log->from("chef_1", "chef_0"), 1u);

    // Hub mode: chef_0 (the hub) assigns the roles; chef_1 still tries to talk on every advance.
    auto hub_log = std::make_shared<ChatLog>();
    const RunReport hub = run(example("hub.yaml"), tapped_registry("chef_1", hub_log));
    ASSERT_TRUE(hub.ok()) << hub.error;
    EXPECT_GT(figure(hub, "soups_served"), 0.0) << "the chefs cook with the hub's assignment";
    EXPECT_GE(hub_log->from("chef_1", "chef_0"), 1u) << "the hub's assignment reaches the spoke";
    const auto& hub_chef = agent_of(hub, "chef_0");
    const auto& spoke = agent_of(hub, "chef_1");
    ASSERT_TRUE(hub_chef.planner && spoke.planner);
    EXPECT_GE(hub_chef.planner->chat_sent, 1u);
    EXPECT_GE(spoke.planner->chat_received, 1u);
    EXPECT_GE(spoke.planner->chat_rejected, 10u) << "the spoke's attempts are refused and counted";
    EXPECT_EQ(spoke.planner->chat_sent, 0u);
    EXPECT_EQ(hub_log->from("chef_0", "chef_1"), 0u) << "the spoke's chat never reaches the other chef";
    EXPECT_EQ(hub_chef.planner->chat_received, 0u);
}

// ---- language-model planners against a loopback chat-completions server ----

planner::testing::Reply instruct(const std::string& agent, const std::string& text) {
    planner::testing::Reply r;
    r.content = R"({"emit": true, "instruction": ")" + text + R"(", "plan": ")" + text + R"("})";
    r.when_body_contains = "agent named " + agent + ".";
    return r;
}

TEST(KitchenScenario, LanguageModelPlannersInstructTheChefs) {
    I2A_REQUIRE_VENDOR();
    planner::testing::ChatServer server;
    // Each chef is told one thing, however often it asks: chef_0 onions, chef_1 plates.
    for (int i = 0; i < 400; ++i) {
        server.push(instruct("chef_0", "Grab an onion, please."));
        server.push(instruct("chef_1", "Grab a plate."));
    }
    planner::testing::Reply other;
    other.status = 500;
    server.set_default(other);  // a request naming neither chef fails (and is counted)
    const std::string yaml = example("openai.yaml", {{"http://127.0.0.1:8000/v1", server.base_url()},
                                                     {"horizon: 400", "horizon: 80"},
                                                     {"control_period: 100ms", "control_period: 20ms"},
                                                     {"min_period: 1s", "min_period: 100ms"}});
    agent::RunOptions o;
    std::optional<EpisodeLog> log;
    std::optional<Rules> rules;
    o.after = [&](agent::Environment& env) {
        auto* k = dynamic_cast<KitchenEnvironment*>(&env);
        ASSERT_NE(k, nullptr);
        log = k->log();
        rules = k->rules();
    };
    const RunReport r = run(yaml, kitchen_registry(), o);
    ASSERT_TRUE(r.ok()) << r.error;
    ASSERT_TRUE(log && rules);
    EXPECT_EQ(r.env.steps, 80u);

    // The server saw both chefs' requests, with the kitchen's text state in them.
    const auto requests = server.requests();
    std::map<std::string, std::size_t> asked;
    for (const auto& q : requests) {
        for (const char* chef : {"chef_0", "chef_1"})
            asked[chef] += q.body.find(std::string("agent named ") + chef + ".") != std::string::npos;
        EXPECT_NE(q.body.find("map (x right"), std::string::npos) << "the request carries the text state";
    }
    EXPECT_GE(asked["chef_0"], 1u);
    EXPECT_GE(asked["chef_1"], 1u);
    for (const auto& a : r.agents) {
        EXPECT_GE(a.instructions, 1u) << a.id;
        EXPECT_EQ(a.refused_instructions, 0u) << a.id;
        ASSERT_TRUE(a.planner);
        EXPECT_EQ(a.planner->planner.total_failures(), 0u) << a.id;
    }
    // What each chef did follows what it was told: chef 0 took onions and no dish, chef 1 a dish
    // and no onion.
    const Subtask onion{SubtaskId::PickupOnion, 0};
    const Subtask dish{SubtaskId::PickupDish, 0};
    EXPECT_TRUE(judge(*rules, onion, 0, *log, 1, 80).completed);
    EXPECT_FALSE(judge(*rules, dish, 0, *log, 1, 80).completed);
    EXPECT_TRUE(judge(*rules, dish, 1, *log, 1, 80).completed);
    EXPECT_FALSE(judge(*rules, onion, 1, *log, 1, 80).completed);
}

}  // namespace
}  // namespace i2a::kitchen
