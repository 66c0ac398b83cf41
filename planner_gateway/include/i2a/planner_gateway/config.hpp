// i2a — planner and chat configuration, read from the scenario YAML (`agents[i].planner`, `chat`).
//
// Plain structs with defaults; the one parser (src/config_yaml.cpp) documents the YAML keys.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace i2a::planner {

enum class PlannerKind : std::uint8_t {
    OpenAi,
    Scripted,
    Human,
    Replay,
    Environment,  ///< the environment's own scripted planner, made by the agent runtime (which knows it)
    Fallback,     ///< a chain of planners: the first that works is used (PlannerConfig::chain)
};

/// "openai", "scripted", "human", "replay", "environment" or "fallback".
const char* to_string(PlannerKind kind) noexcept;

/// When instructions are issued (paper, appendix A, "Instruction modes").
struct InstructionMode {
    enum class Kind : std::uint8_t {
        OnStop,        ///< fully planner-controlled: on the controller's stop events
        FixedCadence,  ///< every `every` steps
        Proactive,     ///< when the planner asks (or on a stop event), at least `min_gap` steps apart
    };
    Kind kind = Kind::OnStop;
    std::uint64_t every = 16;    ///< fixed cadence K
    std::uint64_t min_gap = 32;  ///< proactive minimum gap
    /// Proactive: an openai planner asks to emit when 1 - confidence exceeds this (or says "emit").
    double uncertainty = 0.5;
};

/// "on_stop", "fixed_cadence" or "proactive".
const char* to_string(InstructionMode::Kind kind) noexcept;

/// How planning and control interleave (paper, appendix C).
enum class PlanningMode : std::uint8_t {
    Online,   ///< algorithm 1: the planner advances in the background; the controller never waits
    Offline,  ///< algorithm 2: no background reasoning; when an instruction is due the planner runs one
              ///< full step (advance, then emit) while the controller waits for its answer
};

/// "online" or "offline".
const char* to_string(PlanningMode mode) noexcept;

/// Bounds on planner state and on what is accepted from a planner.
struct PlannerLimits {
    std::size_t max_instruction_chars = 300;
    std::size_t max_message_chars = 500;
    std::size_t max_reply_bytes = 256 * 1024;  ///< an HTTP reply body larger than this is aborted
    std::size_t memory_entries = 16;           ///< memory bank entries kept (oldest dropped)
    std::size_t max_memory_entry_chars = 600;  ///< each entry is cut to this
    std::size_t max_plan_chars = 2000;         ///< the draft plan is cut to this
    std::size_t inbox_history = 16;            ///< received chat messages kept for prompts
    std::size_t outbox_history = 8;            ///< sent chat messages kept for prompts
    /// Longest quoted block of a prompt: each chat message, the environment's text, the draft and
    /// the instruction in force (the plan may take twice, the memory bank four times this).
    std::size_t max_quoted_chars = 1000;
};

/// What a planner may spend on `advance` (the background reasoning call, which for an `openai`
/// planner is a request with several frames). Enforced by the engine for every planner kind.
struct AdvanceBudget {
    /// At least this long from the start of one advance to the start of the next, however often
    /// observations arrive (0 = advance on every new observation as soon as the last one ends).
    std::chrono::milliseconds min_period{0};
    /// After this many HTTP requests (advance and emit, retries included) no further advance is
    /// made in this run; emits still answer from the stored draft. 0 = no cap.
    std::uint64_t max_requests = 0;
    /// After this many tokens (prompt + completion, as the endpoint reports them) no further
    /// advance is made in this run. 0 = no cap.
    std::uint64_t max_tokens = 0;

    /// The defaults for a planner kind: an `openai` planner advances at most every 2 s and stops
    /// advancing after 1,000 requests or 2,000,000 tokens per run (about an hour of a 4-frame
    /// planner at that period); the other kinds cost nothing and are not limited.
    static AdvanceBudget defaults_for(PlannerKind kind) noexcept;
};

/// Bounded exponential back-off for failed requests.
struct RetryPolicy {
    int max_retries = 2;  ///< re-sends after the first attempt
    std::chrono::milliseconds initial_backoff{250};
    std::chrono::milliseconds max_backoff{4000};
    /// A 429 whose Retry-After exceeds this is dropped instead of waited for.
    std::chrono::milliseconds max_retry_after{10000};
};

/// Prompt file overrides; an empty path means the prompt the project ships.
struct PromptPaths {
    std::string system;       ///< single-agent system prompt
    std::string multi_agent;  ///< appended to the system prompt in multi-agent mode
    std::string advance;      ///< the user turn of an advance request
    std::string emit;         ///< the user turn of an emit request
    std::string summarizer;   ///< training-time segment summarizer
};

/// The `openai` planner: any OpenAI-compatible chat-completions endpoint.
struct OpenAiConfig {
    std::string base_url = "http://127.0.0.1:8000/v1";  ///< "/chat/completions" is appended
    std::string model;
    /// The NAME of the environment variable that holds the API key (never the key itself).
    /// Empty = no Authorization header.
    std::string api_key_env;
    std::map<std::string, std::string> headers;  ///< extra request headers
    double temperature = 0.2;
    int max_tokens = 256;       ///< advance requests
    int emit_max_tokens = 64;   ///< emit requests
    std::chrono::milliseconds timeout{20000};
    std::chrono::milliseconds connect_timeout{5000};
    int frames = 4;                ///< the last K frames are sent; all but the newest at low detail
    std::string detail = "high";   ///< `detail` of the newest frame ("low", "high" or "auto")
    int jpeg_quality = 85;
    int low_detail_max_side = 512;  ///< older frames are scaled down to fit this
    std::size_t max_features = 32;  ///< feature values written into the text state (0 = none)
    /// Send `response_format: {"type": "json_object"}`. Auto = send it, and stop sending it when
    /// the server rejects it with a 400 that names response_format.
    enum class JsonMode : std::uint8_t { Auto, On, Off } json_mode = JsonMode::Auto;
    /// Draft = emit answers from the stored draft and only sends a request when there is none;
    /// Request = every emit sends a short request with the draft in it.
    enum class EmitStrategy : std::uint8_t { Draft, Request } emit = EmitStrategy::Draft;
    RetryPolicy retry;
    PromptPaths prompts;
};

/// One rule of a `scripted` planner: all present conditions must hold (first matching rule wins).
struct ScriptedRule {
    std::optional<std::string> text_contains;  ///< substring of the observation's text state
    std::optional<std::string> text_matches;   ///< ECMAScript regex searched in the text state
    std::optional<std::size_t> feature;        ///< index into the feature vector, with above/below
    std::optional<double> above;
    std::optional<double> below;
    std::optional<std::uint64_t> step_at_least;
    std::optional<std::uint64_t> step_below;
    std::optional<double> reward_above;
    std::optional<std::string> after_stop;     ///< last stop cause: "head", "timer", "stuck" or "any"
    std::optional<std::string> inbox_contains;  ///< substring of a message received in this call
    std::string say;                            ///< the instruction
    std::optional<std::string> message_to;      ///< optional chat message
    std::string message_text;
    int line = 0;  ///< where the rule is in its file (for diagnostics)
};

struct ScriptedConfig {
    std::vector<ScriptedRule> rules;
    std::string rules_file;  ///< where the rules came from (the scenario or a rules file)
};

/// One entry of a `replay` file.
struct ReplayEntry {
    std::string text;
    std::optional<std::uint64_t> at_step;  ///< not issued before this step; asks to be issued at it
    std::optional<std::string> message_to;
    std::string message_text;
};

/// A simulated call latency: fixed (`p95` zero or equal to `mean`), or log-normal with the given
/// mean and 95th percentile (what measured VLM latencies look like).
struct LatencyModel {
    std::chrono::milliseconds mean{0};
    std::chrono::milliseconds p95{0};
};

struct ReplayConfig {
    std::string file;
    std::vector<ReplayEntry> entries;
    LatencyModel advance_latency;  ///< simulated reasoning time per advance
    LatencyModel emit_latency;     ///< simulated time per emit
    std::uint64_t latency_seed = 1;  ///< seed of the log-normal draws
    bool loop = false;             ///< start again after the last entry
};

/// A `fallback` planner: the planners of `PlannerConfig::chain` in order of preference. The one in
/// use is replaced by the next after `failures` failed calls in a row, or at once by a call that
/// runs past `latency_budget`; the first is tried again every `retry_primary` while another is in use.
struct FallbackConfig {
    /// Failed calls in a row (a call that counted a failure and got no accepted reply, or threw)
    /// that move the chain to its next planner.
    int failures = 3;
    /// A call still running after this long is abandoned (it finishes on its own worker, its result
    /// is dropped) and the chain moves on at once. 0 = no bound: calls run on the caller's thread.
    std::chrono::milliseconds latency_budget{10000};
    /// While a later planner is in use, an advance is sent to the first planner at most this often;
    /// when it succeeds (within the latency budget) the chain goes back to it.
    std::chrono::milliseconds retry_primary{30000};
};

struct HumanConfig {
    bool show_observations = true;  ///< print the step and text state when they change
};

/// One agent's planner.
struct PlannerConfig {
    std::string agent_id;
    PlannerKind kind = PlannerKind::Replay;
    std::string task;  ///< optional natural-language task specification
    InstructionMode mode;
    PlanningMode planning = PlanningMode::Online;  ///< from `agents[i].planning`
    PlannerLimits limits;
    AdvanceBudget budget;  ///< AdvanceBudget::defaults_for(kind) unless the scenario sets `budget`
    OpenAiConfig openai;
    ScriptedConfig scripted;
    ReplayConfig replay;
    HumanConfig human;
    /// kind environment: the `params` mapping, handed to the environment's planner factory.
    std::map<std::string, std::string> environment_params;
    /// kind fallback: the chain's planners, in order of preference (none is itself a fallback).
    std::vector<PlannerConfig> chain;
    FallbackConfig fallback;
    std::string source_file;  ///< the scenario it came from (relative paths were resolved against it)
};

/// How planners talk to each other (planner_gateway/README.md, "Chat").
struct ChatConfig {
    enum class Mode : std::uint8_t { Off, Decentralised, Centralised };
    Mode mode = Mode::Off;
    std::string room = "room";
    std::string hub;       ///< centralised only: the agent that speaks
    bool replies = false;  ///< centralised only: spokes may answer the hub
};

/// "off", "decentralised" or "centralised".
const char* to_string(ChatConfig::Mode mode) noexcept;

/// What the gateway of one agent needs from the scenario.
struct GatewayConfig {
    PlannerConfig planner;
    ChatConfig chat;
    std::vector<std::string> agents;  ///< every agent id in the scenario, in file order
};

/// Reads `agents[i].id`, `agents[i].planner` (for `agent_id`) and `chat` from a scenario YAML;
/// every other key belongs to other components and is ignored. Relative paths (replay file,
/// rules file, prompt overrides) are resolved against the YAML file's folder, and the replay or
/// rules file is loaded and checked. Throws i2a::ConfigError naming the file, line and key.
GatewayConfig load_gateway_config(const std::string& yaml_path, const std::string& agent_id);
/// The same from YAML text; `name` stands in for the file name (and relative paths resolve
/// against its folder).
GatewayConfig parse_gateway_config(const std::string& yaml_text, const std::string& name, const std::string& agent_id);

/// Reads a replay file (see README). Throws i2a::ConfigError naming the file, line and key.
ReplayConfig load_replay_file(const std::string& path);
/// Reads a scripted-rules file (a list of rules). Throws i2a::ConfigError.
ScriptedConfig load_rules_file(const std::string& path);

}  // namespace i2a::planner
