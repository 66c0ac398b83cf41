#include "i2a/planner_gateway/openai_planner.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <random>

#include "context_text.hpp"
#include "http_client.hpp"
#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/prompts.hpp"
#include "image_encoding.hpp"
#include "openai_protocol.hpp"

namespace i2a::planner {

namespace {

using Clock = std::chrono::steady_clock;

struct Frame {
    std::uint64_t step = 0;
    std::string full_url;  // full size, sent while the frame is the newest
    std::string low_url;   // scaled to low_detail_max_side, sent once it is an older frame
};

struct Outcome {
    std::optional<PlannerReply> reply;
    std::optional<FailureKind> failure;
    std::string error;
    std::string content;
    int http_status = 0;
    int attempts = 0;
    bool interrupted = false;
    bool content_fault = false;  // the envelope was fine; the model's content was not
};

bool retryable(FailureKind k) {
    switch (k) {
        case FailureKind::Timeout:
        case FailureKind::Connection:
        case FailureKind::Http5xx:
        case FailureKind::RateLimited:
        case FailureKind::MalformedJson:
        case FailureKind::Truncated:
            return true;
        default:
            // A refusal, a missing field or an over-long answer comes back the same way when the
            // same prompt is sent again; the next advance (on a newer observation) is the retry.
            return false;
    }
}

std::optional<std::chrono::milliseconds> parse_retry_after(const std::string& value) {
    if (value.empty()) return std::nullopt;
    char* end = nullptr;
    const double seconds = std::strtod(value.c_str(), &end);
    if (end == value.c_str() || *end != '\0' || seconds < 0) return std::nullopt;  // HTTP-dates: use back-off
    return std::chrono::milliseconds(static_cast<std::int64_t>(seconds * 1000.0));
}

}  // namespace

struct OpenAiPlanner::Impl {
    PlannerConfig config;
    PromptSet prompts;
    std::string url;
    std::string api_key;  // never logged, never in errors: see redact()

    HttpClient advance_client;
    HttpClient emit_client;
    std::atomic<bool> interrupted{false};
    std::mutex sleep_mutex;
    std::condition_variable sleep_cv;

    mutable std::mutex mutex;  // guards everything below
    std::deque<std::string> memory;
    std::string plan;
    std::string draft;
    std::string last_emitted;
    std::uint64_t emit_generation = 0;
    double confidence = 1.0;
    std::deque<Frame> frames;
    std::deque<msg::ChatMessage> inbox;
    SeenMessages seen;
    std::deque<msg::ChatMessage> outbox;
    bool json_object = true;
    PlannerMetrics metrics;
    Exchange last;
    std::string last_failure;

    std::string redact(std::string text) const {
        if (api_key.empty()) return text;
        for (std::size_t pos; (pos = text.find(api_key)) != std::string::npos;) text.replace(pos, api_key.size(), "***");
        return text;
    }

    // ---- frames: encoded without the mutex, so a concurrent emit never waits for OpenCV ----
    std::optional<Frame> encode_frame(const PlannerContext& c, bool& bad) const {
        bad = false;
        if (!c.observation || config.openai.frames <= 0) return std::nullopt;
        std::string error;
        const auto full = observation_jpeg(*c.observation, config.openai.jpeg_quality, 0, error);
        if (!full) {
            bad = c.observation->image_encoding != msg::ImageEncoding::None;
            return std::nullopt;
        }
        Frame f{c.observation->step, jpeg_data_url(*full), {}};
        if (config.openai.frames > 1) {
            const auto low = observation_jpeg(*c.observation, config.openai.jpeg_quality,
                                              config.openai.low_detail_max_side, error);
            f.low_url = low ? jpeg_data_url(*low) : f.full_url;
        } else {
            f.low_url = f.full_url;
        }
        return f;
    }

    // ---- state updates (mutex held) ----
    void add_frame(std::optional<Frame> f, bool bad) {
        if (bad) ++metrics.bad_frames;
        if (!f || (!frames.empty() && frames.back().step >= f->step)) return;
        frames.push_back(std::move(*f));
        while (frames.size() > static_cast<std::size_t>(config.openai.frames)) frames.pop_front();
    }

    void take_inbox(const PlannerContext& c) {
        for (const auto& m : c.inbox) {
            if (seen.first_time(m)) inbox.push_back(m);
        }
        while (inbox.size() > config.limits.inbox_history) inbox.pop_front();
    }

    void remember_sent(const PlannerContext& c, const ChatOut& out) {
        msg::ChatMessage m;
        m.sender = c.agent_id;
        m.recipient = out.to;
        m.round = c.step;
        m.text = out.text;
        outbox.push_back(std::move(m));
        while (outbox.size() > config.limits.outbox_history) outbox.pop_front();
    }

    void apply(const PlannerReply& r) {
        if (!r.reasoning.empty() && config.limits.memory_entries > 0) {
            memory.push_back(cut_utf8(r.reasoning, config.limits.max_memory_entry_chars));
            while (memory.size() > config.limits.memory_entries) memory.pop_front();
        }
        if (r.plan) plan = cut_utf8(*r.plan, config.limits.max_plan_chars);
        if (r.confidence) confidence = *r.confidence;
    }

    std::vector<ImagePart> images(bool newest_only) const {
        std::vector<ImagePart> out;
        if (frames.empty()) return out;
        const std::size_t first = newest_only ? frames.size() - 1 : 0;
        for (std::size_t i = first; i < frames.size(); ++i) {
            const bool newest = i + 1 == frames.size();
            if (newest && !newest_only) {
                out.push_back({frames[i].full_url, config.openai.detail});
            } else {
                out.push_back({frames[i].low_url, "low"});
            }
        }
        return out;
    }

    std::map<std::string, std::string> values(const PlannerContext& c) const {
        std::string memory_text;
        for (std::size_t i = 0; i < memory.size(); ++i) {
            memory_text += (i ? "\n" : "") + std::to_string(i + 1) + ". " + memory[i];
        }
        std::string peers;
        for (const auto& p : c.peers) peers += (peers.empty() ? "" : ", ") + p;
        if (c.may_broadcast) peers += peers.empty() ? "@all" : " (or @all for everyone)";
        char p_stop[16];
        std::snprintf(p_stop, sizeof p_stop, "%.2f", static_cast<double>(c.p_stop));
        // Everything below that the scenario's author did not write enters the prompt quoted.
        const std::size_t quote = config.limits.max_quoted_chars;
        // A block starts on a line of its own (the placeholders end their lines in the prompts).
        const auto block = [](const std::string& label, const std::string& text, std::size_t n) {
            return "\n" + quote_untrusted(label, text, n);
        };
        return {
            {"agent_id", c.agent_id},
            {"task", config.task.empty() ? "(not given: infer it from what you see)" : config.task},
            {"step", std::to_string(c.step)},
            {"memory", memory_text.empty() ? "(empty)" : block("your notes", memory_text, quote * 4)},
            {"plan", plan.empty() ? "(none yet)" : block("your plan", plan, quote * 2)},
            {"draft", draft.empty() ? "(none yet)" : block("your draft", draft, quote)},
            {"p_stop", p_stop},
            {"feedback", block("controller feedback", feedback_text(c), quote)},
            {"instruction", c.instruction.empty() ? "(none: the controller acts on its own)"
                                                  : block("instruction in force", c.instruction, quote)},
            {"inbox", chat_lines(inbox, c.agent_id, "(none)", quote)},
            {"outbox", chat_lines(outbox, c.agent_id, "(none)", quote)},
            {"peers", peers.empty() ? "(you may not send messages)" : peers},  // the scenario's agent ids
            {"text_state", text_state(c, config.openai.max_features, quote)},
            {"frames", std::to_string(frames.size())},
            {"max_instruction_chars", std::to_string(config.limits.max_instruction_chars)},
        };
    }

    RequestInput request(const PlannerContext& c, bool emit_call) {
        const auto v = values(c);
        RequestInput in;
        in.model = config.openai.model;
        in.temperature = config.openai.temperature;
        in.max_tokens = emit_call ? config.openai.emit_max_tokens : config.openai.max_tokens;
        in.json_object = json_object;
        in.system_text = render_prompt(prompts.system, v);
        if (c.multi_agent) in.system_text += render_prompt(prompts.multi_agent, v);
        in.user_text = render_prompt(emit_call ? prompts.emit : prompts.advance, v);
        in.images = images(emit_call);
        return in;
    }

    // ---- the request loop (mutex not held) ----
    void sleep_for(std::chrono::milliseconds d) {
        std::unique_lock<std::mutex> lock(sleep_mutex);
        sleep_cv.wait_for(lock, d, [this] { return interrupted.load(); });
    }

    std::chrono::milliseconds backoff(int attempt) {
        thread_local std::minstd_rand rng{std::random_device{}()};
        const RetryPolicy& r = config.openai.retry;
        const std::chrono::milliseconds d =
            std::min(std::chrono::milliseconds(r.initial_backoff.count() << std::min(attempt, 20)), r.max_backoff);
        // +-20% so that agents that failed together do not retry together.
        std::uniform_real_distribution<double> jitter(0.8, 1.2);
        return std::chrono::milliseconds(static_cast<std::int64_t>(static_cast<double>(d.count()) * jitter(rng)));
    }

    void count(FailureKind k) {
        std::lock_guard<std::mutex> lock(mutex);
        ++metrics.failures[static_cast<std::size_t>(k)];
    }

    Outcome call(HttpClient& client, RequestInput input, bool emit_call) {
        Outcome out;
        HttpRequest req;
        req.url = url;
        // "Expect:" turns off libcurl's Expect: 100-continue, which costs a round trip (or a wait)
        // on every request body over 1 KiB.
        req.headers = {"Content-Type: application/json", "Accept: application/json", "Expect:"};
        if (!api_key.empty()) req.headers.push_back("Authorization: Bearer " + api_key);
        for (const auto& [name, value] : config.openai.headers) req.headers.push_back(name + ": " + value);
        req.timeout = config.openai.timeout;
        req.connect_timeout = config.openai.connect_timeout;
        req.max_reply_bytes = config.limits.max_reply_bytes;
        req.cancel = &interrupted;
        req.body = build_request_body(input);

        for (int attempt = 0;; ++attempt) {
            if (interrupted.load()) {
                out.interrupted = true;
                return out;
            }
            {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.requests;
                if (attempt > 0) ++metrics.retries;
            }
            ++out.attempts;
            const HttpResponse resp = client.post(req);
            out.http_status = resp.status;
            std::optional<std::chrono::milliseconds> wait;
            FailureKind kind = FailureKind::Exception;
            switch (resp.outcome) {
                case HttpResponse::Outcome::Cancelled:
                    out.interrupted = true;
                    return out;
                case HttpResponse::Outcome::Timeout:
                    kind = FailureKind::Timeout;
                    out.error = "no reply from " + url + " within " + std::to_string(req.timeout.count()) + " ms";
                    break;
                case HttpResponse::Outcome::Connection:
                    kind = FailureKind::Connection;
                    out.error = "cannot reach " + url + ": " + resp.error;
                    break;
                case HttpResponse::Outcome::TooLarge:
                    kind = FailureKind::ReplyTooLarge;
                    out.error = "reply from " + url + " is larger than max_reply_bytes " +
                                std::to_string(req.max_reply_bytes) + "; transfer aborted";
                    break;
                case HttpResponse::Outcome::Truncated:
                    kind = FailureKind::Truncated;
                    out.error = "reply from " + url + " ended early: " + resp.error;
                    break;
                case HttpResponse::Outcome::Ok:
                    out.content = reply_content(resp.body);
                    if (resp.status >= 200 && resp.status < 300) {
                        auto parsed = parse_reply(resp.body, emit_call, config.limits);
                        if (auto* reply = std::get_if<PlannerReply>(&parsed)) {
                            const TokenUsage usage = reply_usage(resp.body);
                            std::lock_guard<std::mutex> lock(mutex);
                            ++metrics.replies_ok;
                            metrics.prompt_tokens += usage.prompt;
                            metrics.completion_tokens += usage.completion;
                            out.content_fault = false;
                            out.reply = std::move(*reply);
                            out.failure.reset();
                            out.error.clear();
                            return out;
                        }
                        const auto& f = std::get<ReplyFailure>(parsed);
                        kind = f.kind;
                        out.error = f.message;
                        out.content_fault = f.in_content;
                        if (out.content.empty()) out.content = resp.body.substr(0, 4096);
                        break;
                    }
                    out.content = resp.body.substr(0, 4096);
                    out.error = "HTTP " + std::to_string(resp.status) + " from " + url + ": " + resp.body.substr(0, 200);
                    if (resp.status == 429) {
                        kind = FailureKind::RateLimited;
                        wait = parse_retry_after(resp.retry_after);
                        if (wait && *wait > config.openai.retry.max_retry_after) {
                            count(kind);
                            out.failure = kind;
                            out.error += " (Retry-After " + resp.retry_after + " s exceeds max_retry_after; dropped)";
                            return give_up(out);
                        }
                    } else if (resp.status >= 500) {
                        kind = FailureKind::Http5xx;
                    } else {
                        kind = FailureKind::HttpClientError;
                        const bool format_rejected = resp.status == 400 && input.json_object &&
                                                     config.openai.json_mode == OpenAiConfig::JsonMode::Auto &&
                                                     resp.body.find("response_format") != std::string::npos;
                        if (format_rejected) {
                            // The server does not do JSON mode: ask again without it (the prompt asks for
                            // JSON anyway), and stop sending it from now on.
                            count(kind);
                            {
                                std::lock_guard<std::mutex> lock(mutex);
                                json_object = false;
                            }
                            input.json_object = false;
                            req.body = build_request_body(input);
                            continue;
                        }
                    }
                    break;
            }
            count(kind);
            out.failure = kind;
            if (!retryable(kind) || attempt >= config.openai.retry.max_retries) return give_up(out);
            sleep_for(wait.value_or(backoff(attempt)));
        }
    }

    Outcome& give_up(Outcome& out) {
        std::lock_guard<std::mutex> lock(mutex);
        ++metrics.dropped;
        return out;
    }

    void record(const char* what, const Outcome& o, Clock::time_point start, const std::string& instruction) {
        Exchange e;
        e.url = url;
        e.call = what;
        e.http_status = o.http_status;
        e.content = redact(o.content.substr(0, 4096));
        e.failure = o.failure;
        e.content_fault = o.failure.has_value() && o.content_fault;
        e.error = redact(o.error);
        e.attempts = o.attempts;
        e.latency = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
        e.instruction = instruction;
        if (e.failure) last_failure = std::string(what) + ": " + to_string(*e.failure) + ": " + e.error;
        last = std::move(e);
    }
};

OpenAiPlanner::OpenAiPlanner(const PlannerConfig& config) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.config = config;
    const std::string key = "agents." + config.agent_id + ".planner";
    const OpenAiConfig& o = config.openai;
    if (o.model.empty()) throw ConfigError(config.source_file, 0, key + ".model", "missing: the model name");
    if (o.base_url.empty()) throw ConfigError(config.source_file, 0, key + ".base_url", "missing: the endpoint");
    m.url = o.base_url;
    while (!m.url.empty() && m.url.back() == '/') m.url.pop_back();
    m.url += "/chat/completions";
    if (!o.api_key_env.empty()) {
        const char* value = std::getenv(o.api_key_env.c_str());
        if (value == nullptr || *value == '\0') {
            throw ConfigError(config.source_file, 0, key + ".api_key_env",
                              "environment variable " + o.api_key_env + " is not set (it should hold the API key)");
        }
        m.api_key = value;
    }
    m.json_object = o.json_mode != OpenAiConfig::JsonMode::Off;
    m.prompts = load_prompts(o.prompts, key + ".prompts");
    m.last.url = m.url;
}

OpenAiPlanner::~OpenAiPlanner() { interrupt(); }

AdvanceResult OpenAiPlanner::advance(const PlannerContext& context) {
    Impl& m = *impl_;
    const auto start = Clock::now();
    RequestInput input;
    std::uint64_t generation = 0;
    bool bad_frame = false;
    std::optional<Frame> frame = m.encode_frame(context, bad_frame);
    {
        std::lock_guard<std::mutex> lock(m.mutex);
        ++m.metrics.advance_calls;
        m.add_frame(std::move(frame), bad_frame);
        m.take_inbox(context);
        input = m.request(context, false);
        generation = m.emit_generation;
    }
    Outcome o = m.call(m.advance_client, std::move(input), false);
    AdvanceResult result;
    std::lock_guard<std::mutex> lock(m.mutex);
    if (o.reply) {
        const PlannerReply& r = *o.reply;
        m.apply(r);
        // An emit that ran while this request was in flight consumed the draft this request was
        // built on; the same instruction coming back is not a new draft.
        const bool stale = generation != m.emit_generation && r.instruction == m.last_emitted;
        if (!r.instruction.empty() && !stale) m.draft = r.instruction;
        result.updated = true;
        const bool unsure = r.confidence && (1.0 - *r.confidence) > m.config.mode.uncertainty;
        result.wants_emit = !m.draft.empty() && (r.emit || unsure);
        if (r.message) {
            result.message = r.message;
            m.remember_sent(context, *r.message);
        }
    }
    if (!o.interrupted) m.record("advance", o, start, o.reply ? o.reply->instruction : std::string());
    return result;
}

EmitResult OpenAiPlanner::emit(const PlannerContext& context) {
    Impl& m = *impl_;
    const auto start = Clock::now();
    RequestInput input;
    {
        std::lock_guard<std::mutex> lock(m.mutex);
        ++m.metrics.emit_calls;
        m.take_inbox(context);
        if (m.config.openai.emit == OpenAiConfig::EmitStrategy::Draft && !m.draft.empty()) {
            EmitResult result;
            result.instruction = m.draft;
            m.last_emitted = m.draft;
            m.draft.clear();
            ++m.emit_generation;
            ++m.metrics.drafts_from_store;
            Outcome none;
            m.record("emit", none, start, *result.instruction);
            return result;
        }
    }
    // No draft to answer from: a short request, with the current frame.
    bool bad_frame = false;
    std::optional<Frame> frame = m.encode_frame(context, bad_frame);
    {
        std::lock_guard<std::mutex> lock(m.mutex);
        m.add_frame(std::move(frame), bad_frame);
        input = m.request(context, true);
    }
    Outcome o = m.call(m.emit_client, std::move(input), true);
    EmitResult result;
    std::lock_guard<std::mutex> lock(m.mutex);
    if (o.reply) {
        m.apply(*o.reply);
        result.instruction = o.reply->instruction;
        m.last_emitted = o.reply->instruction;
        m.draft.clear();
        ++m.emit_generation;
        if (o.reply->message) {
            result.message = o.reply->message;
            m.remember_sent(context, *o.reply->message);
        }
    }
    if (!o.interrupted) m.record("emit", o, start, result.instruction.value_or(""));
    return result;
}

PlannerMetrics OpenAiPlanner::metrics() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->metrics;
}

PlannerState OpenAiPlanner::state() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    PlannerState s;
    s.memory.assign(impl_->memory.begin(), impl_->memory.end());
    s.plan = impl_->plan;
    s.draft_instruction = impl_->draft;
    s.confidence = impl_->confidence;
    s.frames = impl_->frames.size();
    return s;
}

void OpenAiPlanner::interrupt() noexcept {
    impl_->interrupted.store(true);
    std::lock_guard<std::mutex> lock(impl_->sleep_mutex);
    impl_->sleep_cv.notify_all();
}

std::string OpenAiPlanner::last_failure() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->last_failure;
}

Exchange OpenAiPlanner::last_exchange() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->last;
}

const std::string& OpenAiPlanner::url() const noexcept { return impl_->url; }

}  // namespace i2a::planner
