// The planner part of a scenario YAML and the prompt files: every key, every error naming file,
// line and key, and keys of other components left alone.
#include <gtest/gtest.h>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "i2a/planner_gateway/prompts.hpp"
#include "test_support.hpp"

namespace i2a::planner {
namespace {

using testing::TempDir;

const char* scenario = R"(transport: {vendor: cyclonedds, domain: 7}
agents:
  - id: chef_0
    controller: {weights: w.safetensors, threshold: 0.8}
    planner:
      kind: openai
      task: Cook onion soup.
      base_url: http://127.0.0.1:8000/v1
      model: Qwen2.5-VL-7B-Instruct
      api_key_env: OPENAI_API_KEY
      headers: {X-Extra: value}
      temperature: 0.4
      max_tokens: 300
      timeout: 15s
      frames: 3
      instruction_mode: {kind: proactive, min_gap: 40, uncertainty: 0.3}
      json_mode: off
      emit: request
      retry: {max_retries: 4, initial_backoff: 100ms, max_backoff: 1s, max_retry_after: 5s}
      limits: {max_instruction_chars: 120, max_reply_bytes: 64KiB, memory_entries: 4}
      prompts: {system: my_system.md}
  - id: chef_1
    planner: {kind: replay, file: replays/chef_1.yaml}
  - id: chef_2
    planner:
      kind: scripted
      instruction_mode: {kind: fixed_cadence, every: 8}
      rules:
        - when: {text_contains: onion, feature: 1, above: 0.5}
          say: Put the onion in the pot
          message: {to: "@all", text: onion is in}
        - say: Walk to the onions
  - id: chef_3
    planner: {kind: human}
chat:
  mode: centralised
  room: kitchen
  hub: chef_0
  replies: true
)";

GatewayConfig parse(const TempDir& dir, const std::string& agent, const std::string& text = scenario) {
    const std::string path = dir.write("scenario.yaml", text);
    return load_gateway_config(path, agent);
}

std::string error_of(const TempDir& dir, const std::string& agent, const std::string& text) {
    try {
        parse(dir, agent, text);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "no error";
}

TEST(PlannerConfig, ReadsEveryOpenAiKeyAndIgnoresOtherComponents) {
    TempDir dir;
    dir.write("replays/chef_1.yaml", "instructions: [go]\n");
    const GatewayConfig g = parse(dir, "chef_0");
    EXPECT_EQ(g.agents, (std::vector<std::string>{"chef_0", "chef_1", "chef_2", "chef_3"}));
    const PlannerConfig& p = g.planner;
    EXPECT_EQ(p.agent_id, "chef_0");
    EXPECT_EQ(p.kind, PlannerKind::OpenAi);
    EXPECT_EQ(p.task, "Cook onion soup.");
    EXPECT_EQ(p.openai.base_url, "http://127.0.0.1:8000/v1");
    EXPECT_EQ(p.openai.model, "Qwen2.5-VL-7B-Instruct");
    EXPECT_EQ(p.openai.api_key_env, "OPENAI_API_KEY");
    EXPECT_EQ(p.openai.headers.at("X-Extra"), "value");
    EXPECT_DOUBLE_EQ(p.openai.temperature, 0.4);
    EXPECT_EQ(p.openai.max_tokens, 300);
    EXPECT_EQ(p.openai.timeout, std::chrono::milliseconds(15000));
    EXPECT_EQ(p.openai.frames, 3);
    EXPECT_EQ(p.mode.kind, InstructionMode::Kind::Proactive);
    EXPECT_EQ(p.mode.min_gap, 40u);
    EXPECT_DOUBLE_EQ(p.mode.uncertainty, 0.3);
    EXPECT_EQ(p.openai.json_mode, OpenAiConfig::JsonMode::Off);
    EXPECT_EQ(p.openai.emit, OpenAiConfig::EmitStrategy::Request);
    EXPECT_EQ(p.openai.retry.max_retries, 4);
    EXPECT_EQ(p.openai.retry.max_retry_after, std::chrono::milliseconds(5000));
    EXPECT_EQ(p.limits.max_instruction_chars, 120u);
    EXPECT_EQ(p.limits.max_reply_bytes, 64u * 1024u);
    EXPECT_EQ(p.limits.memory_entries, 4u);
    EXPECT_EQ(p.openai.prompts.system, (dir.path() / "my_system.md").string());
    EXPECT_TRUE(p.openai.prompts.emit.empty());
    EXPECT_EQ(g.chat.mode, ChatConfig::Mode::Centralised);
    EXPECT_EQ(g.chat.room, "kitchen");
    EXPECT_EQ(g.chat.hub, "chef_0");
    EXPECT_TRUE(g.chat.replies);
}

TEST(PlannerConfig, ReadsReplayScriptedAndHumanPlanners) {
    TempDir dir;
    dir.write("replays/chef_1.yaml", R"(advance_latency: 200ms
emit_latency: 5ms
loop: true
instructions:
  - Walk to the onions
  - {text: Pick up an onion, at_step: 30, message: {to: chef_0, text: got one}}
)");
    const GatewayConfig replay = parse(dir, "chef_1");
    EXPECT_EQ(replay.planner.kind, PlannerKind::Replay);
    EXPECT_EQ(replay.planner.mode.kind, InstructionMode::Kind::OnStop);
    const ReplayConfig& r = replay.planner.replay;
    EXPECT_EQ(r.file, (dir.path() / "replays/chef_1.yaml").string());
    EXPECT_EQ(r.advance_latency.mean, std::chrono::milliseconds(200));
    EXPECT_EQ(r.emit_latency.mean, std::chrono::milliseconds(5));
    EXPECT_TRUE(r.loop);
    ASSERT_EQ(r.entries.size(), 2u);
    EXPECT_EQ(r.entries[0].text, "Walk to the onions");
    EXPECT_FALSE(r.entries[0].at_step);
    EXPECT_EQ(*r.entries[1].at_step, 30u);
    EXPECT_EQ(*r.entries[1].message_to, "chef_0");

    const GatewayConfig scripted = parse(dir, "chef_2");
    EXPECT_EQ(scripted.planner.mode.kind, InstructionMode::Kind::FixedCadence);
    EXPECT_EQ(scripted.planner.mode.every, 8u);
    const auto& rules = scripted.planner.scripted.rules;
    ASSERT_EQ(rules.size(), 2u);
    EXPECT_EQ(*rules[0].text_contains, "onion");
    EXPECT_EQ(*rules[0].feature, 1u);
    EXPECT_DOUBLE_EQ(*rules[0].above, 0.5);
    EXPECT_EQ(rules[0].say, "Put the onion in the pot");
    EXPECT_EQ(*rules[0].message_to, "@all");
    EXPECT_EQ(rules[1].say, "Walk to the onions");

    const GatewayConfig human = parse(dir, "chef_3");
    EXPECT_EQ(human.planner.kind, PlannerKind::Human);
    // What a person types goes out at once unless the scenario says otherwise.
    EXPECT_EQ(human.planner.mode.kind, InstructionMode::Kind::Proactive);
    EXPECT_EQ(human.planner.mode.min_gap, 0u);
}

TEST(PlannerConfig, RulesFromAFile) {
    TempDir dir;
    dir.write("rules/overcooked.yaml", "rules:\n  - when: {after_stop: stuck}\n    say: Turn around\n  - say: Go\n");
    const GatewayConfig g = parse(dir, "a", "agents:\n  - id: a\n    planner: {kind: scripted, rules: rules/overcooked.yaml}\n");
    ASSERT_EQ(g.planner.scripted.rules.size(), 2u);
    EXPECT_EQ(*g.planner.scripted.rules[0].after_stop, "stuck");
    EXPECT_EQ(g.planner.scripted.rules[0].line, 2);
    EXPECT_EQ(g.chat.mode, ChatConfig::Mode::Off);
}

struct BadCase {
    const char* name;
    std::string yaml;
    std::string agent;
    std::string expected;  // a substring of the error, which always starts with "<file>:<line>: '<key>'"
};

TEST(PlannerConfig, EveryErrorNamesFileLineAndKey) {
    TempDir dir;
    const std::vector<BadCase> cases = {
        {"unknown key", "agents:\n  - id: a\n    planner:\n      kind: openai\n      model: m\n      modle: x\n", "a",
         ":6: 'agents[0].planner.modle': unknown key"},
        {"missing agent", "agents:\n  - id: a\n    planner: {kind: human}\n", "b", "no agent 'b' (agents: a)"},
        {"missing planner", "agents:\n  - id: a\n    controller: {}\n", "a", "'agents[0].planner': missing"},
        {"bad kind", "agents:\n  - id: a\n    planner: {kind: gpt}\n", "a",
         "'agents[0].planner.kind': unknown value 'gpt' (expected one of: openai, scripted, human, replay, environment, fallback)"},
        {"missing model", "agents:\n  - id: a\n    planner: {kind: openai}\n", "a", "'agents[0].planner.model': missing"},
        {"bad url", "agents:\n  - id: a\n    planner: {kind: openai, model: m, base_url: localhost:8000}\n", "a",
         "'agents[0].planner.base_url': must start with http://"},
        {"key itself", "agents:\n  - id: a\n    planner: {kind: openai, model: m, api_key_env: sk-abc123}\n", "a",
         "'agents[0].planner.api_key_env': must be the NAME of an environment variable"},
        {"bad duration", "agents:\n  - id: a\n    planner: {kind: openai, model: m, timeout: 20}\n", "a",
         "'agents[0].planner.timeout': expected a duration"},
        {"bad mode key", "agents:\n  - id: a\n    planner:\n      kind: human\n      instruction_mode: {kind: on_stop, every: 3}\n",
         "a", ":5: 'agents[0].planner.instruction_mode.every': only used with kind fixed_cadence"},
        {"duplicate id", "agents:\n  - id: a\n    planner: {kind: human}\n  - id: a\n", "a", ":4: 'agents[1].id': duplicate"},
        {"replay missing", "agents:\n  - id: a\n    planner: {kind: replay, file: nowhere.yaml}\n", "a",
         ":3: 'agents[0].planner.file': cannot open the replay file"},
        {"key of another kind", "agents:\n  - id: a\n    planner: {kind: replay, file: r.yaml, model: m}\n", "a",
         "'agents[0].planner.model': unknown key"},
        {"bad regex", "agents:\n  - id: a\n    planner:\n      kind: scripted\n      rules: [{when: {text_matches: '(('}, say: x}]\n",
         "a", "'agents[0].planner.rules[0].when.text_matches': invalid regular expression"},
        {"above without feature", "agents:\n  - id: a\n    planner:\n      kind: scripted\n      rules: [{when: {above: 1}, say: x}]\n",
         "a", "need 'feature'"},
        {"hub not an agent", "agents:\n  - id: a\n    planner: {kind: human}\nchat: {mode: centralised, hub: z}\n", "a",
         ":4: 'chat.hub': 'z' is not one of the agents"},
        {"hub missing", "agents:\n  - id: a\n    planner: {kind: human}\nchat: {mode: centralised}\n", "a",
         "'chat.hub': missing"},
        {"room with slash", "agents:\n  - id: a\n    planner: {kind: human}\nchat: {mode: decentralised, room: a/b}\n", "a",
         "'chat.room': must be a non-empty name"},
        {"malformed", "agents: [\n", "a", "malformed YAML"},
        {"unknown section", "agents:\n  - id: a\n    planner: {kind: human}\ntransprot: {vendor: fastdds}\n", "a",
         ":4: 'transprot': unknown section (a scenario has: "},
        {"budget key", "agents:\n  - id: a\n    planner: {kind: openai, model: m, budget: {max_calls: 3}}\n", "a",
         "'agents[0].planner.budget.max_calls': unknown key (expected one of: min_period, max_requests, max_tokens)"},
        {"budget period", "agents:\n  - id: a\n    planner: {kind: openai, model: m, budget: {min_period: infinite}}\n",
         "a", "'agents[0].planner.budget.min_period': must be a finite duration"},
    };
    dir.write("r.yaml", "instructions: [go]\n");
    for (const BadCase& c : cases) {
        const std::string error = error_of(dir, c.agent, c.yaml);
        EXPECT_NE(error.find(c.expected), std::string::npos) << c.name << ": " << error;
        EXPECT_NE(error.find("scenario.yaml"), std::string::npos) << c.name << ": " << error;
    }
}

TEST(PlannerConfig, TheAdvanceBudgetHasDefaultsPerKindAndCanBeSet) {
    TempDir dir;
    const GatewayConfig paid = parse(dir, "a", "agents:\n  - id: a\n    planner: {kind: openai, model: m}\n");
    EXPECT_EQ(paid.planner.budget.min_period, std::chrono::milliseconds(2000));
    EXPECT_EQ(paid.planner.budget.max_requests, 1000u);
    EXPECT_EQ(paid.planner.budget.max_tokens, 2000000u);
    const GatewayConfig set = parse(dir, "a",
                                    "agents:\n  - id: a\n    planner:\n      kind: openai\n      model: m\n"
                                    "      budget: {min_period: 500ms, max_requests: 20}\n");
    EXPECT_EQ(set.planner.budget.min_period, std::chrono::milliseconds(500));
    EXPECT_EQ(set.planner.budget.max_requests, 20u);
    EXPECT_EQ(set.planner.budget.max_tokens, 2000000u);  // what is not set keeps the kind's default
    const GatewayConfig free = parse(dir, "a", "agents:\n  - id: a\n    planner: {kind: human}\n");
    EXPECT_EQ(free.planner.budget.min_period, std::chrono::milliseconds(0));
    EXPECT_EQ(free.planner.budget.max_requests, 0u);
}

TEST(PlannerConfig, ReplayFileErrorsNameTheReplayFile) {
    TempDir dir;
    dir.write("r.yaml", "instructions:\n  - {text: go, at_step: -1}\n");
    const std::string error =
        error_of(dir, "a", "agents:\n  - id: a\n    planner: {kind: replay, file: r.yaml}\n");
    EXPECT_NE(error.find("r.yaml:2: 'instructions[0].at_step': value -1 is out of range"), std::string::npos) << error;
}

TEST(Prompts, ShippedPromptsAreFoundAndUseOnlyKnownPlaceholders) {
    const std::string dir = shipped_prompts_dir();
    EXPECT_FALSE(dir.empty());
    const PromptSet set = load_prompts({});
    EXPECT_NE(set.system.find("{{memory}}"), std::string::npos);
    EXPECT_NE(set.system.find("{{plan}}"), std::string::npos);
    EXPECT_NE(set.system.find("{{p_stop}}"), std::string::npos);
    EXPECT_NE(set.multi_agent.find("{{inbox}}"), std::string::npos);
    EXPECT_NE(set.summarizer.find("{{actions}}"), std::string::npos);
    EXPECT_FALSE(set.advance.empty());
    EXPECT_FALSE(set.emit.empty());
}

TEST(Prompts, OverridesWinAndUnknownPlaceholdersAreRefusedWithTheirLine) {
    TempDir dir;
    PromptPaths paths;
    paths.system = dir.write("system.md", "You are {{agent_id}}. Plan: {{plan}}\n");
    EXPECT_EQ(load_prompts(paths).system, "You are {{agent_id}}. Plan: {{plan}}\n");
    paths.system = dir.write("bad.md", "line one\nMemory: {{memroy}}\n");
    try {
        load_prompts(paths, "agents.a.planner.prompts");
        FAIL() << "expected ConfigError";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.file(), paths.system);
        EXPECT_EQ(e.line(), 2);
        EXPECT_EQ(e.key(), "agents.a.planner.prompts.system");
        EXPECT_NE(std::string(e.what()).find("unknown placeholder {{memroy}}"), std::string::npos);
    }
    paths.system = (dir.path() / "missing.md").string();
    EXPECT_THROW(load_prompts(paths), ConfigError);
}

TEST(Prompts, RenderFillsNamedPlaceholders) {
    EXPECT_EQ(render_prompt("a {{x}} b {{y}} c {{z}}", {{"x", "1"}, {"y", "{{x}}"}}), "a 1 b {{x}} c ");
    EXPECT_EQ(render_prompt("no placeholders {", {}), "no placeholders {");
}

}  // namespace
}  // namespace i2a::planner
