// The planner gateway's YAML: `agents[i].id`, `agents[i].planner` and `chat` of a scenario file.
//
// Every other key of the scenario (transport, qos, an agent's controller, ...) belongs to another
// component and is ignored here. Relative paths resolve against the folder of the file they are in.
//
//   agents:
//     - id: chef_0
//       planner:
//         kind: openai                  # openai | scripted | human | replay | fallback
//         task: "Cook and deliver onion soups."   # optional task specification, any kind
//         instruction_mode: on_stop     # on_stop | fixed_cadence | proactive, or a mapping:
//                                       #   {kind: fixed_cadence, every: 16}
//                                       #   {kind: proactive, min_gap: 32, uncertainty: 0.5}
//         budget: {min_period: 2s, max_requests: 1000, max_tokens: 2000000}   # advance budget; the
//                                       #   defaults depend on the kind (openai: these; others: none)
//         limits: {max_instruction_chars: 300, max_message_chars: 500, max_reply_bytes: 256KiB,
//                  memory_entries: 16, max_memory_entry_chars: 600, max_plan_chars: 2000,
//                  inbox_history: 16, outbox_history: 8, max_quoted_chars: 1000}
//         # kind: openai
//         base_url: http://127.0.0.1:8000/v1   # "/chat/completions" is appended
//         model: Qwen2.5-VL-7B-Instruct
//         api_key_env: OPENAI_API_KEY   # optional: the NAME of the variable holding the key
//         headers: {X-Extra: value}
//         temperature: 0.2
//         max_tokens: 256               # advance requests
//         emit_max_tokens: 64           # emit requests
//         timeout: 20s
//         connect_timeout: 5s
//         frames: 4                     # last K frames sent; all but the newest at low detail
//         detail: high                  # detail of the newest frame: low | high | auto
//         jpeg_quality: 85
//         low_detail_max_side: 512
//         max_features: 32              # feature values written into the text state
//         json_mode: auto               # auto | on | off (response_format json_object)
//         emit: draft                   # draft | request
//         retry: {max_retries: 2, initial_backoff: 250ms, max_backoff: 4s, max_retry_after: 10s}
//         prompts: {system: p.md, multi_agent: p.md, advance: p.md, emit: p.md, summarizer: p.md}
//         # kind: scripted
//         rules: rules.yaml             # a rules file, or the list of rules inline
//         # kind: replay
//         file: instructions.yaml
//         # kind: human
//         show_observations: true
//         # kind: fallback
//         chain: [{kind: openai, ...}, {kind: replay, file: f.yaml}]   # in order of preference
//         failures: 3                   # failed calls in a row that move to the next planner
//         latency_budget: 10s           # a call running longer is abandoned and the next takes over (0s: none)
//         retry_primary: 30s            # how often the first planner is probed while another is in use
//     planning: online                  # agents[i].planning (or run.planning): online | offline
//   chat:
//     mode: decentralised               # off | decentralised | centralised
//     room: kitchen
//     hub: chef_0                       # centralised only
//     replies: false                    # centralised only: spokes may answer the hub
//
// A rule:   {when: {text_contains: s, text_matches: re, feature: i, above: x, below: x,
//                   step_at_least: n, step_below: n, reward_above: x,
//                   after_stop: head|timer|stuck|any, inbox_contains: s},
//            say: "instruction", message: {to: peer|"@all", text: "..."}}
// A replay file: {advance_latency: 0ms | {mean: 1037ms, p95: 1701ms}, emit_latency: 0ms, latency_seed: 1, loop: false,
//                 instructions: [{text: "...", at_step: n, message: {to, text}} | "text", ...]}
#include <algorithm>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <regex>
#include <set>

#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/config.hpp"
#include "yaml_node.hpp"

namespace i2a::planner {

namespace {

std::string resolve_path(const yaml::Node& node) {
    std::filesystem::path p(node.as_string());
    if (p.is_relative()) p = std::filesystem::path(node.file()).parent_path() / p;
    return p.lexically_normal().string();
}

std::chrono::milliseconds as_millis(const yaml::Node& node, bool allow_zero) {
    const auto d = node.as_duration();
    if (!d) node.fail("must be a finite duration");
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(*d);
    if (!allow_zero && ms.count() <= 0) node.fail("must be at least 1ms");
    return ms;
}

// "800ms", or {mean: 1037ms, p95: 1701ms} for a log-normal latency.
LatencyModel parse_latency(const yaml::Node& node) {
    LatencyModel m;
    if (node.is_scalar()) {
        m.mean = as_millis(node, true);
        return m;
    }
    node.expect_keys({"mean", "p95"});
    m.mean = as_millis(node["mean"], true);
    m.p95 = node.has("p95") ? as_millis(node["p95"], true) : m.mean;
    if (m.p95 < m.mean) node["p95"].fail("must not be below mean");
    if (m.p95 > 20 * m.mean) node["p95"].fail("must be at most 20 x mean for a log-normal latency");
    return m;
}

std::size_t as_size(const yaml::Node& node, std::int64_t min, std::int64_t max) {
    return static_cast<std::size_t>(node.as_int(min, max));
}

void parse_message(const yaml::Node& node, std::optional<std::string>& to, std::string& text) {
    node.expect_keys({"to", "text"});
    to = node["to"].as_string();
    text = node["text"].as_string();
    if (to->empty()) node["to"].fail("must name a peer or \"@all\"");
    if (text.empty()) node["text"].fail("must not be empty");
}

InstructionMode parse_mode(const yaml::Node& node) {
    InstructionMode mode;
    const yaml::Node kind_node = node.is_scalar() ? node : node["kind"];
    if (!node.is_scalar()) {
        node.expect_keys({"kind", "every", "min_gap", "uncertainty"});
    }
    mode.kind = static_cast<InstructionMode::Kind>(kind_node.as_choice({"on_stop", "fixed_cadence", "proactive"}));
    if (node.is_scalar()) return mode;
    const bool cadence = mode.kind == InstructionMode::Kind::FixedCadence;
    const bool proactive = mode.kind == InstructionMode::Kind::Proactive;
    if (node.has("every")) {
        if (!cadence) node["every"].fail("only used with kind fixed_cadence");
        mode.every = static_cast<std::uint64_t>(node["every"].as_int(1, 1 << 30));
    }
    if (node.has("min_gap")) {
        if (!proactive) node["min_gap"].fail("only used with kind proactive");
        mode.min_gap = static_cast<std::uint64_t>(node["min_gap"].as_int(0, 1 << 30));
    }
    if (node.has("uncertainty")) {
        if (!proactive) node["uncertainty"].fail("only used with kind proactive");
        mode.uncertainty = node["uncertainty"].as_double();
        if (mode.uncertainty < 0.0 || mode.uncertainty > 1.0) node["uncertainty"].fail("must be in [0, 1]");
    }
    return mode;
}

AdvanceBudget parse_budget(const yaml::Node& node, PlannerKind kind) {
    AdvanceBudget b = AdvanceBudget::defaults_for(kind);
    node.expect_keys({"min_period", "max_requests", "max_tokens"});
    if (node.has("min_period")) {
        const auto d = node["min_period"].as_duration();
        if (!d) node["min_period"].fail("must be a finite duration (0s for none)");
        b.min_period = std::chrono::duration_cast<std::chrono::milliseconds>(*d);
    }
    if (node.has("max_requests")) b.max_requests = static_cast<std::uint64_t>(node["max_requests"].as_int(0, INT64_MAX));
    if (node.has("max_tokens")) b.max_tokens = static_cast<std::uint64_t>(node["max_tokens"].as_int(0, INT64_MAX));
    return b;
}

PlannerLimits parse_limits(const yaml::Node& node) {
    PlannerLimits l;
    node.expect_keys({"max_instruction_chars", "max_message_chars", "max_reply_bytes", "memory_entries",
                      "max_memory_entry_chars", "max_plan_chars", "inbox_history", "outbox_history",
                      "max_quoted_chars"});
    if (node.has("max_instruction_chars")) l.max_instruction_chars = as_size(node["max_instruction_chars"], 1, 1 << 20);
    if (node.has("max_message_chars")) l.max_message_chars = as_size(node["max_message_chars"], 1, 1 << 20);
    if (node.has("max_reply_bytes")) {
        l.max_reply_bytes = node["max_reply_bytes"].as_bytes();
        if (l.max_reply_bytes < 1024) node["max_reply_bytes"].fail("must be at least 1KiB");
    }
    if (node.has("memory_entries")) l.memory_entries = as_size(node["memory_entries"], 0, 4096);
    if (node.has("max_memory_entry_chars")) {
        l.max_memory_entry_chars = as_size(node["max_memory_entry_chars"], 1, 1 << 20);
    }
    if (node.has("max_plan_chars")) l.max_plan_chars = as_size(node["max_plan_chars"], 1, 1 << 20);
    if (node.has("max_quoted_chars")) l.max_quoted_chars = as_size(node["max_quoted_chars"], 16, 1 << 20);
    if (node.has("inbox_history")) l.inbox_history = as_size(node["inbox_history"], 0, 4096);
    if (node.has("outbox_history")) l.outbox_history = as_size(node["outbox_history"], 0, 4096);
    return l;
}

RetryPolicy parse_retry(const yaml::Node& node) {
    RetryPolicy r;
    node.expect_keys({"max_retries", "initial_backoff", "max_backoff", "max_retry_after"});
    if (node.has("max_retries")) r.max_retries = static_cast<int>(node["max_retries"].as_int(0, 20));
    if (node.has("initial_backoff")) r.initial_backoff = as_millis(node["initial_backoff"], true);
    if (node.has("max_backoff")) r.max_backoff = as_millis(node["max_backoff"], true);
    if (node.has("max_retry_after")) r.max_retry_after = as_millis(node["max_retry_after"], true);
    if (r.max_backoff < r.initial_backoff) node["max_backoff"].fail("must not be below initial_backoff");
    return r;
}

void parse_openai(const yaml::Node& p, OpenAiConfig& o) {
    if (!p.has("model")) p["model"].fail("missing: the model name the endpoint serves");
    o.model = p["model"].as_string();
    if (p.has("base_url")) o.base_url = p["base_url"].as_string();
    if (o.base_url.rfind("http://", 0) != 0 && o.base_url.rfind("https://", 0) != 0) {
        p["base_url"].fail("must start with http:// or https://, got '" + o.base_url + "'");
    }
    if (p.has("api_key_env")) {
        o.api_key_env = p["api_key_env"].as_string();
        const bool valid = !o.api_key_env.empty() &&
                           std::all_of(o.api_key_env.begin(), o.api_key_env.end(), [](char c) {
                               return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
                           });
        if (!valid) p["api_key_env"].fail("must be the NAME of an environment variable (letters, digits, _)");
    }
    if (p.has("headers")) {
        for (const auto& [name, value] : p["headers"].entries()) o.headers[name] = value.as_string();
    }
    if (p.has("temperature")) {
        o.temperature = p["temperature"].as_double();
        if (o.temperature < 0.0 || o.temperature > 2.0) p["temperature"].fail("must be in [0, 2]");
    }
    if (p.has("max_tokens")) o.max_tokens = static_cast<int>(p["max_tokens"].as_int(16, 1 << 20));
    if (p.has("emit_max_tokens")) o.emit_max_tokens = static_cast<int>(p["emit_max_tokens"].as_int(8, 1 << 20));
    if (p.has("timeout")) o.timeout = as_millis(p["timeout"], false);
    if (p.has("connect_timeout")) o.connect_timeout = as_millis(p["connect_timeout"], false);
    if (p.has("frames")) o.frames = static_cast<int>(p["frames"].as_int(0, 64));
    if (p.has("detail")) {
        const char* details[] = {"low", "high", "auto"};
        o.detail = details[p["detail"].as_choice({"low", "high", "auto"})];
    }
    if (p.has("jpeg_quality")) o.jpeg_quality = static_cast<int>(p["jpeg_quality"].as_int(1, 100));
    if (p.has("low_detail_max_side")) o.low_detail_max_side = static_cast<int>(p["low_detail_max_side"].as_int(16, 8192));
    if (p.has("max_features")) o.max_features = as_size(p["max_features"], 0, 4096);
    if (p.has("json_mode")) o.json_mode = static_cast<OpenAiConfig::JsonMode>(p["json_mode"].as_choice({"auto", "on", "off"}));
    if (p.has("emit")) o.emit = static_cast<OpenAiConfig::EmitStrategy>(p["emit"].as_choice({"draft", "request"}));
    if (p.has("retry")) o.retry = parse_retry(p["retry"]);
    if (p.has("prompts")) {
        const yaml::Node pr = p["prompts"];
        pr.expect_keys({"system", "multi_agent", "advance", "emit", "summarizer"});
        if (pr.has("system")) o.prompts.system = resolve_path(pr["system"]);
        if (pr.has("multi_agent")) o.prompts.multi_agent = resolve_path(pr["multi_agent"]);
        if (pr.has("advance")) o.prompts.advance = resolve_path(pr["advance"]);
        if (pr.has("emit")) o.prompts.emit = resolve_path(pr["emit"]);
        if (pr.has("summarizer")) o.prompts.summarizer = resolve_path(pr["summarizer"]);
    }
}

ScriptedRule parse_rule(const yaml::Node& node) {
    ScriptedRule r;
    r.line = node.line();
    node.expect_keys({"when", "say", "message"});
    r.say = node["say"].as_string();
    if (r.say.empty()) node["say"].fail("must not be empty");
    if (node.has("message")) parse_message(node["message"], r.message_to, r.message_text);
    if (!node.has("when")) return r;
    const yaml::Node w = node["when"];
    w.expect_keys({"text_contains", "text_matches", "feature", "above", "below", "step_at_least", "step_below",
                   "reward_above", "after_stop", "inbox_contains"});
    if (w.has("text_contains")) r.text_contains = w["text_contains"].as_string();
    if (w.has("text_matches")) {
        r.text_matches = w["text_matches"].as_string();
        try {
            std::regex check(*r.text_matches);
        } catch (const std::regex_error& e) {
            w["text_matches"].fail(std::string("invalid regular expression: ") + e.what());
        }
    }
    if (w.has("feature")) r.feature = as_size(w["feature"], 0, 1 << 24);
    if (w.has("above")) r.above = w["above"].as_double();
    if (w.has("below")) r.below = w["below"].as_double();
    if ((r.above || r.below) && !r.feature) w.fail("'above' and 'below' need 'feature' (the index they compare)");
    if (r.feature && !r.above && !r.below) w["feature"].fail("needs 'above' or 'below'");
    if (w.has("step_at_least")) r.step_at_least = static_cast<std::uint64_t>(w["step_at_least"].as_int(0, INT64_MAX));
    if (w.has("step_below")) r.step_below = static_cast<std::uint64_t>(w["step_below"].as_int(0, INT64_MAX));
    if (w.has("reward_above")) r.reward_above = w["reward_above"].as_double();
    if (w.has("after_stop")) {
        const char* causes[] = {"head", "timer", "stuck", "any"};
        r.after_stop = causes[w["after_stop"].as_choice({"head", "timer", "stuck", "any"})];
    }
    if (w.has("inbox_contains")) r.inbox_contains = w["inbox_contains"].as_string();
    return r;
}

std::vector<ScriptedRule> parse_rules(const yaml::Node& list) {
    std::vector<ScriptedRule> rules;
    for (const yaml::Node& e : list.elements()) rules.push_back(parse_rule(e));
    if (rules.empty()) list.fail("needs at least one rule");
    return rules;
}

ScriptedConfig parse_rules_root(const yaml::Node& root) {
    ScriptedConfig out;
    out.rules_file = root.file();
    if (root.is_map()) {
        root.expect_keys({"rules"});
        out.rules = parse_rules(root["rules"]);
    } else {
        out.rules = parse_rules(root);
    }
    return out;
}

ReplayConfig parse_replay_root(const yaml::Node& root) {
    ReplayConfig out;
    out.file = root.file();
    root.expect_keys({"advance_latency", "emit_latency", "latency_seed", "loop", "instructions"});
    if (root.has("advance_latency")) out.advance_latency = parse_latency(root["advance_latency"]);
    if (root.has("emit_latency")) out.emit_latency = parse_latency(root["emit_latency"]);
    if (root.has("latency_seed")) out.latency_seed = static_cast<std::uint64_t>(root["latency_seed"].as_int(0, INT64_MAX));
    if (root.has("loop")) out.loop = root["loop"].as_bool();
    const yaml::Node list = root["instructions"];
    if (!list.defined()) list.fail("missing: the list of instructions");
    for (const yaml::Node& e : list.elements()) {
        ReplayEntry entry;
        if (e.is_scalar()) {
            entry.text = e.as_string();
        } else {
            e.expect_keys({"text", "at_step", "message"});
            entry.text = e["text"].as_string();
            if (e.has("at_step")) entry.at_step = static_cast<std::uint64_t>(e["at_step"].as_int(0, INT64_MAX));
            if (e.has("message")) parse_message(e["message"], entry.message_to, entry.message_text);
        }
        if (entry.text.empty()) e.fail("instruction text must not be empty");
        out.entries.push_back(std::move(entry));
    }
    if (out.entries.empty()) list.fail("needs at least one instruction");
    return out;
}

// Loads a file the scenario points at. A file that cannot be opened is reported at the scenario
// key that names it; errors inside the file name the file itself.
template <class Loader>
auto load_referenced(const yaml::Node& key, const char* what, Loader loader) {
    const std::string path = resolve_path(key);
    try {
        return loader(path);
    } catch (const ConfigError& e) {
        if (e.line() == 0 && e.file() == path) key.fail(std::string("cannot open the ") + what + " '" + path + "'");
        throw;
    }
}

PlannerConfig parse_planner(const yaml::Node& p, const std::string& agent_id);

// kind fallback: the chain and when it moves on. Members inherit the fallback's task and limits
// unless they set their own; the fallback alone issues instructions and spends the budget.
void parse_fallback(const yaml::Node& p, PlannerConfig& cfg) {
    const yaml::Node chain = p["chain"];
    if (!chain.defined()) chain.fail("missing: the list of planners to try, in order of preference");
    for (const yaml::Node& e : chain.elements()) {
        e.expect_map();
        const yaml::Node kind = e["kind"];
        if (kind.defined() && kind.is_scalar() && (kind.as_string() == "fallback" || kind.as_string() == "environment")) {
            kind.fail("a fallback chain holds openai, scripted, replay or human planners, not '" + kind.as_string() +
                      "'");
        }
        for (const char* key : {"instruction_mode", "budget"}) {
            if (e.has(key)) e[key].fail("set it on the fallback planner, which issues the instructions");
        }
        PlannerConfig member = parse_planner(e, cfg.agent_id);
        if (!e.has("task")) member.task = cfg.task;
        if (!e.has("limits")) member.limits = cfg.limits;
        member.mode = cfg.mode;
        cfg.chain.push_back(std::move(member));
    }
    if (cfg.chain.empty()) chain.fail("needs at least one planner");
    if (p.has("failures")) cfg.fallback.failures = static_cast<int>(p["failures"].as_int(1, 1000));
    if (p.has("latency_budget")) {
        const auto d = p["latency_budget"].as_duration();
        if (!d) p["latency_budget"].fail("must be a finite duration (0s for none)");
        cfg.fallback.latency_budget = std::chrono::duration_cast<std::chrono::milliseconds>(*d);
    }
    if (p.has("retry_primary")) cfg.fallback.retry_primary = as_millis(p["retry_primary"], false);
}

PlannerConfig parse_planner(const yaml::Node& p, const std::string& agent_id) {
    PlannerConfig cfg;
    cfg.agent_id = agent_id;
    cfg.source_file = p.file();
    if (!p.defined()) p.fail("missing: this agent has no planner");
    p.expect_map();
    cfg.kind = static_cast<PlannerKind>(
        p["kind"].as_choice({"openai", "scripted", "human", "replay", "environment", "fallback"}));
#define I2A_PLANNER_COMMON_KEYS "kind", "task", "instruction_mode", "limits", "budget"
    switch (cfg.kind) {
        case PlannerKind::OpenAi:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "base_url", "model", "api_key_env", "headers", "temperature",
                           "max_tokens", "emit_max_tokens", "timeout", "connect_timeout", "frames", "detail",
                           "jpeg_quality", "low_detail_max_side", "max_features", "json_mode", "emit", "retry",
                           "prompts"});
            parse_openai(p, cfg.openai);
            break;
        case PlannerKind::Scripted:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "rules"});
            if (!p.has("rules")) p["rules"].fail("missing: a rules file or a list of rules");
            if (p["rules"].is_scalar()) {
                cfg.scripted = load_referenced(p["rules"], "rules file", load_rules_file);
            } else {
                cfg.scripted.rules = parse_rules(p["rules"]);
                cfg.scripted.rules_file = p.file();
            }
            break;
        case PlannerKind::Replay:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "file"});
            if (!p.has("file")) p["file"].fail("missing: the replay file");
            cfg.replay = load_referenced(p["file"], "replay file", load_replay_file);
            break;
        case PlannerKind::Human:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "show_observations"});
            if (p.has("show_observations")) cfg.human.show_observations = p["show_observations"].as_bool();
            break;
        case PlannerKind::Fallback:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "chain", "failures", "latency_budget", "retry_primary"});
            break;
        case PlannerKind::Environment:
            p.expect_keys({I2A_PLANNER_COMMON_KEYS, "params"});
            if (p.has("params")) {
                for (const auto& [key, value] : p["params"].entries()) cfg.environment_params[key] = value.as_string();
            }
            break;
    }
#undef I2A_PLANNER_COMMON_KEYS
    if (p.has("task")) cfg.task = p["task"].as_string();
    if (cfg.kind == PlannerKind::Human) {
        // A person expects what they type to go out at once, not at the next stop event.
        cfg.mode.kind = InstructionMode::Kind::Proactive;
        cfg.mode.min_gap = 0;
    }
    if (p.has("instruction_mode")) cfg.mode = parse_mode(p["instruction_mode"]);
    if (p.has("limits")) cfg.limits = parse_limits(p["limits"]);
    if (cfg.kind == PlannerKind::Fallback) parse_fallback(p, cfg);
    // A chain spends what its first (preferred) planner would.
    const PlannerKind budget_kind = cfg.kind == PlannerKind::Fallback ? cfg.chain.front().kind : cfg.kind;
    cfg.budget = p.has("budget") ? parse_budget(p["budget"], budget_kind) : AdvanceBudget::defaults_for(budget_kind);
    return cfg;
}

ChatConfig parse_chat(const yaml::Node& c, const std::vector<std::string>& agents) {
    ChatConfig chat;
    if (!c.defined()) return chat;
    c.expect_keys({"mode", "room", "hub", "replies"});
    if (c.has("mode")) chat.mode = static_cast<ChatConfig::Mode>(c["mode"].as_choice({"off", "decentralised", "centralised"}));
    if (c.has("room")) {
        chat.room = c["room"].as_string();
        if (chat.room.empty() || chat.room.find_first_of("/*?[]") != std::string::npos) {
            c["room"].fail("must be a non-empty name without '/', '*', '?', '[' or ']'");
        }
    }
    const bool centralised = chat.mode == ChatConfig::Mode::Centralised;
    if (c.has("hub")) {
        if (!centralised) c["hub"].fail("only used with mode centralised");
        chat.hub = c["hub"].as_string();
        if (std::find(agents.begin(), agents.end(), chat.hub) == agents.end()) {
            c["hub"].fail("'" + chat.hub + "' is not one of the agents");
        }
    } else if (centralised) {
        c["hub"].fail("missing: centralised chat needs a hub agent");
    }
    if (c.has("replies")) {
        if (!centralised) c["replies"].fail("only used with mode centralised");
        chat.replies = c["replies"].as_bool();
    }
    return chat;
}

GatewayConfig parse_root(const yaml::Node& root, const std::string& agent_id) {
    GatewayConfig out;
    if (!root.defined()) root.fail("empty scenario: expected a mapping with 'agents'");
    root.expect_scenario_sections();
    const yaml::Node agents = root["agents"];
    if (!agents.defined()) agents.fail("missing: the list of agents");
    std::set<std::string> seen;
    std::optional<yaml::Node> mine;
    for (const yaml::Node& a : agents.elements()) {
        a.expect_map();
        const std::string id = a["id"].as_string();
        if (id.empty() || id == "@all" || id.find_first_of("/*?[]") != std::string::npos) {
            a["id"].fail("must be a non-empty name without '/', '*', '?', '[' or ']' (and not \"@all\")");
        }
        if (!seen.insert(id).second) a["id"].fail("duplicate agent id '" + id + "'");
        out.agents.push_back(id);
        if (id == agent_id) mine = a;
    }
    if (!mine) {
        std::string list;
        for (const auto& id : out.agents) list += (list.empty() ? "" : ", ") + id;
        agents.fail("no agent '" + agent_id + "' (agents: " + list + ")");
    }
    out.planner = parse_planner((*mine)["planner"], agent_id);
    if (mine->has("planning")) {
        out.planner.planning = static_cast<PlanningMode>((*mine)["planning"].as_choice({"online", "offline"}));
    } else if (root.has("run") && root["run"].is_map() && root["run"].has("planning")) {
        out.planner.planning = static_cast<PlanningMode>(root["run"]["planning"].as_choice({"online", "offline"}));
    }
    out.chat = parse_chat(root["chat"], out.agents);
    return out;
}

}  // namespace

GatewayConfig load_gateway_config(const std::string& yaml_path, const std::string& agent_id) {
    return parse_root(yaml::Node::load_file(yaml_path), agent_id);
}

GatewayConfig parse_gateway_config(const std::string& yaml_text, const std::string& name, const std::string& agent_id) {
    return parse_root(yaml::Node::load_string(yaml_text, name), agent_id);
}

ReplayConfig load_replay_file(const std::string& path) { return parse_replay_root(yaml::Node::load_file(path)); }

ScriptedConfig load_rules_file(const std::string& path) { return parse_rules_root(yaml::Node::load_file(path)); }

}  // namespace i2a::planner
