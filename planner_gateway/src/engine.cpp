#include "i2a/planner_gateway/engine.hpp"

#include <algorithm>
#include <array>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

using Clock = std::chrono::steady_clock;

// Mean over every sample; p95 and max over a ring of the last 1024.
class Recorder {
public:
    void add(double v) {
        ++count_;
        sum_ += v;
        ring_[next_] = v;
        next_ = (next_ + 1) % ring_.size();
        filled_ = std::min(filled_ + 1, ring_.size());
    }
    LatencyStats stats() const {
        LatencyStats s;
        s.count = count_;
        if (count_ == 0) return s;
        s.mean = sum_ / static_cast<double>(count_);
        std::vector<double> v(ring_.begin(), ring_.begin() + static_cast<long>(filled_));
        std::sort(v.begin(), v.end());
        s.p95 = v[std::min(v.size() - 1, static_cast<std::size_t>(0.95 * static_cast<double>(v.size())))];
        s.max = v.back();
        return s;
    }

private:
    std::array<double, 1024> ring_{};
    std::size_t next_ = 0;
    std::size_t filled_ = 0;
    std::uint64_t count_ = 0;
    double sum_ = 0.0;
};

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

}  // namespace

struct PlannerEngine::Impl {
    std::unique_ptr<Planner> planner;
    EngineOptions options;
    InstructionSink instruction_sink;
    ChatSink chat_sink;

    mutable std::mutex mutex;
    mutable std::condition_variable changed;
    bool started = false;
    bool stopping = false;
    std::thread advance_thread;
    std::thread emit_thread;

    // ---- loop state (mutex) ----
    std::shared_ptr<const msg::Observation> latest;
    std::uint64_t observation_seq = 0;  // counts observations (steps may restart with an episode)
    std::uint64_t advanced_seq = 0;
    float p_stop = 0.0f;
    std::optional<msg::StopEvent> last_stop;
    std::uint64_t instruction_id = 0;
    std::string instruction_text;
    std::uint64_t instruction_step = 0;
    bool issued_any = false;
    bool emit_pending = false;
    EmitReason emit_reason = EmitReason::First;
    std::uint64_t pending_stop_step = 0;
    Clock::time_point stop_received_at{};
    std::uint64_t draft_generation = 0;  // bumped when the planner's draft may have changed
    std::uint64_t attempted_generation = ~0ull;
    Clock::time_point attempted_at{};
    std::deque<msg::ChatMessage> pending_chat;  // waiting for their round
    // Released messages; each call kind has its cursor, so advance and emit each see every message.
    std::deque<msg::ChatMessage> released;
    std::uint64_t released_base = 0;  // index of released.front()
    std::uint64_t advance_cursor = 0;
    std::uint64_t emit_cursor = 0;
    std::uint64_t chat_sequence = 0;
    GatewayMetrics metrics;
    Recorder advance_ms, emit_ms, staleness;

    void log(const std::string& line) const {
        if (!options.log) return;
        try {
            options.log(line);
        } catch (...) {
            // A failing log sink must not take the loop down.
        }
    }

    std::uint64_t step() const { return latest ? latest->step : 0; }

    void request_emit(EmitReason reason) {
        // A stop outranks a cadence or proactive request that is still waiting.
        if (emit_pending && emit_reason == EmitReason::Stop) return;
        emit_pending = true;
        emit_reason = reason;
    }

    PlannerContext context(EmitReason reason, bool for_emit) {
        PlannerContext c;
        c.agent_id = options.agent_id;
        c.step = step();
        // An instruction that answers a stop event is issued at the stop's step at the earliest, even when the
        // observation of that step is late (observations and stop events travel on different topics).
        if (for_emit && reason == EmitReason::Stop && pending_stop_step > c.step) c.step = pending_stop_step;
        c.observation = latest;
        c.p_stop = p_stop;
        c.last_stop = last_stop;
        c.instruction_id = instruction_id;
        c.instruction = instruction_text;
        c.instruction_step = instruction_step;
        c.peers = options.peers;
        c.may_broadcast = options.may_broadcast;
        c.multi_agent = options.multi_agent;
        c.reason = reason;
        // Step-aligned rounds: messages from rounds before the current step, all at once.
        const std::uint64_t now = c.step;
        for (auto it = pending_chat.begin(); it != pending_chat.end();) {
            if (it->round < now) {
                released.push_back(std::move(*it));
                it = pending_chat.erase(it);
            } else {
                ++it;
            }
        }
        std::uint64_t& cursor = for_emit ? emit_cursor : advance_cursor;
        cursor = std::max(cursor, released_base);
        for (std::uint64_t i = cursor; i < released_base + released.size(); ++i) {
            c.inbox.push_back(released[static_cast<std::size_t>(i - released_base)]);
        }
        cursor = released_base + released.size();
        // Drop what both calls have seen; a call kind that never runs cannot hold more than the cap.
        while (!released.empty() &&
               (released_base < std::min(advance_cursor, emit_cursor) || released.size() > options.max_pending_chat)) {
            released.pop_front();
            ++released_base;
        }
        return c;
    }

    void send_chat(const PlannerContext& c, const ChatOut& out) {
        const std::string text = trim(out.text);
        const bool known_peer = std::find(options.peers.begin(), options.peers.end(), out.to) != options.peers.end();
        const bool allowed = out.to == "@all" ? options.may_broadcast : known_peer;
        std::string problem;
        if (!options.multi_agent) problem = "chat is off";
        else if (!allowed) problem = "recipient '" + out.to + "' is not allowed";
        else if (text.empty()) problem = "empty text";
        else if (text.size() > options.limits.max_message_chars) problem = "longer than max_message_chars";
        if (!problem.empty()) {
            {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.chat_rejected;
            }
            log("chat message dropped: " + problem);  // outside the lock: the sink may read metrics
            return;
        }
        msg::ChatMessage m;
        m.room = options.room;
        m.sender = options.agent_id;
        m.recipient = out.to;
        m.round = c.step;
        m.text = text;
        m.stamp_ns = now_ns();
        {
            std::lock_guard<std::mutex> lock(mutex);
            m.sequence_number = ++chat_sequence;
        }
        bool ok = false;
        try {
            ok = chat_sink && chat_sink(m);
        } catch (...) {
            ok = false;
        }
        std::lock_guard<std::mutex> lock(mutex);
        ++(ok ? metrics.chat_sent : metrics.chat_rejected);
    }

    void advance_loop() {
        for (;;) {
            PlannerContext c;
            {
                std::unique_lock<std::mutex> lock(mutex);
                changed.wait(lock, [this] { return stopping || (latest && observation_seq != advanced_seq); });
                if (stopping) return;
                advanced_seq = observation_seq;
                c = context(EmitReason::First, false);
            }
            const auto t0 = Clock::now();
            const std::uint64_t failures_before = planner->metrics().total_failures();
            AdvanceResult r;
            try {
                r = planner->advance(c);
            } catch (const std::exception& e) {
                count_exception("advance", e.what());
            } catch (...) {
                count_exception("advance", "unknown exception");
            }
            const double ms = ms_since(t0);
            log_failures(failures_before);
            if (r.message) send_chat(c, *r.message);
            std::lock_guard<std::mutex> lock(mutex);
            advance_ms.add(ms);
            ++draft_generation;
            if (r.wants_emit && options.mode.kind == InstructionMode::Kind::Proactive) {
                const bool gap_ok = !issued_any || c.step >= instruction_step + options.mode.min_gap;
                if (gap_ok) request_emit(EmitReason::Proactive);
            }
            changed.notify_all();
        }
    }

    bool waiting_for_stop_observation() const {
        return emit_reason == EmitReason::Stop && (!latest || latest->step < pending_stop_step) &&
               Clock::now() - stop_received_at < options.stop_observation_grace;
    }

    bool emit_due() const {
        if (stopping) return true;
        if (!emit_pending) return false;
        if (waiting_for_stop_observation()) return false;
        if (draft_generation != attempted_generation) return true;
        // Time-based as well: in offline (blocking) mode no new observation comes until an
        // instruction does, so waiting for one would deadlock the agent.
        return Clock::now() - attempted_at >= options.emit_retry_interval;
    }

    void emit_loop() {
        for (;;) {
            PlannerContext c;
            EmitReason reason;
            std::uint64_t stop_step = 0;
            {
                std::unique_lock<std::mutex> lock(mutex);
                while (!emit_due()) {
                    if (emit_pending) {
                        changed.wait_for(lock, waiting_for_stop_observation() ? options.stop_observation_grace
                                                                              : options.emit_retry_interval);
                    } else {
                        changed.wait(lock);
                    }
                }
                if (stopping) return;
                attempted_generation = draft_generation;
                attempted_at = Clock::now();
                reason = emit_reason;
                stop_step = pending_stop_step;
                c = context(reason, true);
            }
            const auto t0 = Clock::now();
            const std::uint64_t failures_before = planner->metrics().total_failures();
            EmitResult r;
            try {
                r = planner->emit(c);
            } catch (const std::exception& e) {
                count_exception("emit", e.what());
            } catch (...) {
                count_exception("emit", "unknown exception");
            }
            const double ms = ms_since(t0);
            log_failures(failures_before);
            {
                std::lock_guard<std::mutex> lock(mutex);
                emit_ms.add(ms);
            }
            if (r.instruction) issue(c, reason, stop_step, trim(*r.instruction));
            else {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.emits_without_instruction;
            }
            if (r.message) send_chat(c, *r.message);
        }
    }

    void issue(const PlannerContext& c, EmitReason reason, std::uint64_t stop_step, const std::string& text) {
        if (text.empty() || text.size() > options.limits.max_instruction_chars) {
            {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.instructions_rejected;
            }
            log(std::string("instruction rejected: ") + (text.empty() ? "empty" : "longer than max_instruction_chars"));
            return;
        }
        msg::Instruction out;
        out.agent_id = options.agent_id;
        out.text = text;
        out.issued_step = c.step;
        out.planner = options.planner_name;
        out.stamp_ns = now_ns();
        {
            std::lock_guard<std::mutex> lock(mutex);
            out.instruction_id = ++instruction_id;
            instruction_text = text;
            instruction_step = c.step;
            issued_any = true;
            emit_pending = false;
            ++metrics.instructions_issued;
            if (reason == EmitReason::Stop && c.step >= stop_step) staleness.add(static_cast<double>(c.step - stop_step));
        }
        bool ok = false;
        try {
            ok = instruction_sink && instruction_sink(out);
        } catch (...) {
            ok = false;
        }
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (!ok) ++metrics.publish_failures;
            changed.notify_all();
        }
        log("instruction #" + std::to_string(out.instruction_id) + " at step " + std::to_string(c.step) + " (" +
            to_string(reason) + "): " + text + (ok ? "" : " [publish failed]"));
    }

    // One line per call that met failures (the planner counts each; this says what the last was).
    void log_failures(std::uint64_t before) const {
        if (!options.log) return;
        try {
            const std::uint64_t after = planner->metrics().total_failures();
            if (after > before) {
                log("planner failure (" + std::to_string(after - before) + " this call, " + std::to_string(after) +
                    " in all): " + planner->last_failure());
            }
        } catch (...) {
        }
    }

    void count_exception(const char* call, const std::string& what) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            ++metrics.planner_exceptions;
        }
        log(std::string("planner ") + call + " threw: " + what);
    }
};

PlannerEngine::PlannerEngine(std::unique_ptr<Planner> planner, EngineOptions options, InstructionSink instructions,
                             ChatSink chat)
    : impl_(std::make_unique<Impl>()) {
    if (!planner) throw Error("planner engine: no planner");
    impl_->planner = std::move(planner);
    impl_->options = std::move(options);
    impl_->instruction_sink = std::move(instructions);
    impl_->chat_sink = std::move(chat);
}

PlannerEngine::~PlannerEngine() { stop(); }

void PlannerEngine::start() {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    if (impl_->started) return;
    impl_->started = true;
    impl_->advance_thread = std::thread([this] { impl_->advance_loop(); });
    impl_->emit_thread = std::thread([this] { impl_->emit_loop(); });
}

void PlannerEngine::stop() {
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        impl_->stopping = true;
        impl_->changed.notify_all();
    }
    impl_->planner->interrupt();
    if (impl_->advance_thread.joinable()) impl_->advance_thread.join();
    if (impl_->emit_thread.joinable()) impl_->emit_thread.join();
}

void PlannerEngine::post_observation(msg::Observation observation) {
    Impl& m = *impl_;
    if (observation.agent_id != m.options.agent_id) {
        std::lock_guard<std::mutex> lock(m.mutex);
        ++m.metrics.observations_ignored;
        return;
    }
    auto shared = std::make_shared<const msg::Observation>(std::move(observation));
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.metrics.observations;
    ++m.observation_seq;
    const std::uint64_t step = shared->step;
    // A step below the last instruction's means a new episode: count the cadence from there.
    if (m.issued_any && step < m.instruction_step) m.instruction_step = step;
    m.latest = std::move(shared);
    if (!m.issued_any) {
        m.request_emit(EmitReason::First);
    } else if (m.options.mode.kind == InstructionMode::Kind::FixedCadence && step >= m.instruction_step + m.options.mode.every) {
        m.request_emit(EmitReason::Cadence);
    }
    m.changed.notify_all();
}

void PlannerEngine::post_stop_event(const msg::StopEvent& stop) {
    Impl& m = *impl_;
    if (stop.agent_id != m.options.agent_id) return;
    std::lock_guard<std::mutex> lock(m.mutex);
    ++m.metrics.stop_events;
    if (stop.instruction_id != m.instruction_id) {
        // The controller finished an instruction that has been replaced already.
        ++m.metrics.stale_stop_events;
        return;
    }
    m.last_stop = stop;
    m.p_stop = stop.p_stop;
    ++m.draft_generation;
    if (m.options.mode.kind != InstructionMode::Kind::FixedCadence) {
        m.request_emit(EmitReason::Stop);
        m.pending_stop_step = stop.step;
        m.stop_received_at = Clock::now();
    }
    m.changed.notify_all();
}

void PlannerEngine::post_action(const msg::Action& action) {
    if (action.agent_id != impl_->options.agent_id) return;
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->p_stop = action.p_stop;
}

void PlannerEngine::post_chat(msg::ChatMessage message) {
    Impl& m = *impl_;
    if (message.sender == m.options.agent_id) return;  // our own broadcast coming back
    std::lock_guard<std::mutex> lock(m.mutex);
    if (message.room != m.options.room) {
        ++m.metrics.chat_dropped;
        return;
    }
    ++m.metrics.chat_received;
    m.pending_chat.push_back(std::move(message));
    while (m.pending_chat.size() > m.options.max_pending_chat) {
        m.pending_chat.pop_front();
        ++m.metrics.chat_dropped;
    }
}

GatewayMetrics PlannerEngine::metrics() const {
    GatewayMetrics out;
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        out = impl_->metrics;
        out.advance_ms = impl_->advance_ms.stats();
        out.emit_ms = impl_->emit_ms.stats();
        out.staleness_steps = impl_->staleness.stats();
    }
    out.planner = impl_->planner->metrics();
    return out;
}

std::uint64_t PlannerEngine::last_instruction_id() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->instruction_id;
}

bool PlannerEngine::wait_for_instructions(std::uint64_t count, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(impl_->mutex);
    return impl_->changed.wait_for(lock, timeout, [&] { return impl_->metrics.instructions_issued >= count; });
}

const Planner& PlannerEngine::planner() const noexcept { return *impl_->planner; }

}  // namespace i2a::planner
