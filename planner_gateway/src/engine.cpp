// The planner engine: the advance thread (background reasoning on the latest observation, within
// the advance budget), the emit thread (instructions per instruction mode, retried when the
// transport refuses them) and the inputs that feed both.
#include <cstdio>

#include "engine_impl.hpp"
#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

double ms_since(Clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

std::string id_text(std::uint64_t epoch, std::uint64_t id) {
    return "#" + std::to_string(id) + " of epoch " + std::to_string(epoch);
}

}  // namespace

LatencyStats Recorder::stats() const {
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

std::string trim(const std::string& s) {
    const auto first = s.find_first_not_of(" \t\r\n");
    if (first == std::string::npos) return {};
    return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

std::int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
        .count();
}

AdvanceBudget AdvanceBudget::defaults_for(PlannerKind kind) noexcept {
    AdvanceBudget b;
    if (kind == PlannerKind::OpenAi) {
        b.min_period = std::chrono::milliseconds(2000);
        b.max_requests = 1000;
        b.max_tokens = 2000000;
    }
    return b;
}

// ---- shared helpers ----

void PlannerEngine::Impl::log(const std::string& line) const noexcept {
    if (!options.log) return;
    try {
        std::lock_guard<std::mutex> lock(log_mutex);
        options.log(line);
    } catch (...) {
        // A failing log sink must not take the loop down.
    }
}

void PlannerEngine::Impl::request_emit(EmitReason reason) {
    // A stop outranks a cadence or proactive request that is still waiting.
    if (emit_pending && emit_reason == EmitReason::Stop) return;
    emit_pending = true;
    emit_reason = reason;
}

PlannerContext PlannerEngine::Impl::context(EmitReason reason, bool for_emit) {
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
    c.inbox = release_chat(c.step, for_emit);
    return c;
}

PlannerMetrics PlannerEngine::Impl::planner_metrics() const noexcept {
    try {
        return planner->metrics();
    } catch (...) {
        // Counted by the caller that can count (metrics() is const for the outside world).
        return PlannerMetrics{};
    }
}

void PlannerEngine::Impl::count_exception(const char* call, const std::string& what) {
    {
        std::lock_guard<std::mutex> lock(mutex);
        ++metrics.planner_exceptions;
    }
    log(std::string("planner ") + call + " threw: " + what);
}

// One line per call that met failures (the planner counts each; this says what the last was).
void PlannerEngine::Impl::log_failures(std::uint64_t before) const {
    if (!options.log) return;
    try {
        for (const std::string& event : planner->take_events()) log("planner: " + event);
        const std::uint64_t after = planner->metrics().total_failures();
        if (after > before) {
            log("planner failure (" + std::to_string(after - before) + " this call, " + std::to_string(after) +
                " in all): " + planner->last_failure());
        }
    } catch (...) {
    }
}

// ---- advance ----

std::optional<std::string> PlannerEngine::Impl::budget_spent(const PlannerMetrics& m) const {
    const AdvanceBudget& b = options.budget;
    if (b.max_requests > 0 && m.requests >= b.max_requests) return std::string("max_requests");
    if (b.max_tokens > 0 && m.prompt_tokens + m.completion_tokens >= b.max_tokens) return std::string("max_tokens");
    return std::nullopt;
}

// Waits for a new observation and for the budget's minimum period. Returns false when stopping.
bool PlannerEngine::Impl::wait_for_advance(std::unique_lock<std::mutex>& lock) {
    if (options.planning == PlanningMode::Offline) {
        // No background reasoning: the emit thread runs the planner's whole step when one is due.
        changed.wait(lock, [this] { return stopping; });
        return false;
    }
    changed.wait(lock, [this] { return stopping || (latest && observation_seq != advanced_seq); });
    if (stopping) return false;
    if (advanced_any && options.budget.min_period.count() > 0) {
        const auto next = last_advance_start + options.budget.min_period;
        if (Clock::now() < next) {
            ++metrics.advances_postponed;
            changed.wait_until(lock, next, [this] { return stopping; });
            if (stopping) return false;
        }
    }
    return true;
}

// The planner's advance, guarded: an exception is counted and logged, failures are logged, and a
// chat message it returns goes out (one per round). `ms` gets the call's time.
AdvanceResult PlannerEngine::Impl::call_advance(const PlannerContext& c, const PlannerMetrics& before, double& ms) {
    const auto t0 = Clock::now();
    AdvanceResult r;
    try {
        r = planner->advance(c);
    } catch (const std::exception& e) {
        count_exception("advance", e.what());
    } catch (...) {
        count_exception("advance", "unknown exception");
    }
    ms = ms_since(t0);
    log_failures(before.total_failures());
    if (r.message) send_chat(c.step, *r.message);
    return r;
}

// Algorithm 2's planner step, first half: reason on the context the emit will answer.
void PlannerEngine::Impl::offline_advance(const PlannerContext& c) {
    const PlannerMetrics before = planner_metrics();
    if (budget_spent(before)) return;
    double ms = 0.0;
    const AdvanceResult r = call_advance(c, before, ms);
    std::lock_guard<std::mutex> lock(mutex);
    advance_ms.add(ms);
    call_ms.add(ms);
    ++draft_generation;
}

void PlannerEngine::Impl::advance_once() {
    PlannerContext c;
    {
        std::unique_lock<std::mutex> lock(mutex);
        if (!wait_for_advance(lock)) return;
        advanced_seq = observation_seq;
        last_advance_start = Clock::now();
        advanced_any = true;
        c = context(EmitReason::First, false);
    }
    flush_held_chat(c.step);
    const PlannerMetrics before = planner_metrics();
    if (const auto spent = budget_spent(before)) {
        bool first = false;
        {
            std::lock_guard<std::mutex> lock(mutex);
            first = metrics.budget_exhausted_by.empty();
            metrics.budget_exhausted_by = *spent;
        }
        if (first) {
            log("advance budget spent (" + *spent + " " +
                std::to_string(*spent == "max_requests" ? options.budget.max_requests : options.budget.max_tokens) +
                "): no more advances in this run; emits answer from the stored draft");
        }
        return;
    }
    double ms = 0.0;
    const AdvanceResult r = call_advance(c, before, ms);
    std::lock_guard<std::mutex> lock(mutex);
    advance_ms.add(ms);
    call_ms.add(ms);
    ++draft_generation;
    if (r.wants_emit && options.mode.kind == InstructionMode::Kind::Proactive) {
        const bool gap_ok = !issued_any || c.step >= instruction_step + options.mode.min_gap;
        if (gap_ok) request_emit(EmitReason::Proactive);
    }
    changed.notify_all();
}


// ---- emit ----

// The observation an answer to a stop event is planned on. Online, the step the controller stopped
// at (the planner thread starts at once; the controller goes on). Offline, algorithm 2's planner
// step comes after the environment's step: the controller holds the next step until the
// instruction comes, so the planner sees the state the instruction will be executed from.
std::uint64_t PlannerEngine::Impl::stop_observation_step() const {
    return options.planning == PlanningMode::Offline ? pending_stop_step + 1 : pending_stop_step;
}

bool PlannerEngine::Impl::waiting_for_stop_observation() const {
    return emit_reason == EmitReason::Stop && (!latest || latest->step < stop_observation_step()) &&
           Clock::now() - stop_received_at < options.stop_observation_grace;
}

bool PlannerEngine::Impl::emit_due() const {
    if (!emit_pending) return false;
    if (waiting_for_stop_observation()) return false;
    if (draft_generation != attempted_generation) return true;
    // Time-based as well: in offline (blocking) mode no new observation comes until an
    // instruction does, so waiting for one would deadlock the agent.
    return Clock::now() - attempted_at >= options.emit_retry_interval;
}

std::optional<Clock::time_point> PlannerEngine::Impl::next_emit_wake() const {
    std::optional<Clock::time_point> t;
    auto earliest = [&t](Clock::time_point c) { t = t ? std::min(*t, c) : c; };
    if (emit_pending) {
        earliest(waiting_for_stop_observation() ? stop_received_at + options.stop_observation_grace
                                                : attempted_at + options.emit_retry_interval);
    }
    if (unsent) earliest(unsent_retry_at);
    return t;
}

void PlannerEngine::Impl::emit_once() {
    PlannerContext c;
    EmitReason reason;
    std::uint64_t stop_step = 0;
    {
        std::unique_lock<std::mutex> lock(mutex);
        for (;;) {
            if (stopping) return;
            if (unsent && Clock::now() >= unsent_retry_at) break;
            if (emit_due()) break;
            if (const auto wake = next_emit_wake()) {
                changed.wait_until(lock, *wake);
            } else {
                changed.wait(lock);
            }
        }
        if (!emit_due()) {
            lock.unlock();
            publish_unsent();
            return;
        }
        attempted_generation = draft_generation;
        attempted_at = Clock::now();
        reason = emit_reason;
        stop_step = pending_stop_step;
        c = context(reason, true);
    }
    publish_unsent();
    flush_held_chat(c.step);
    if (options.planning == PlanningMode::Offline) offline_advance(c);
    const auto t0 = Clock::now();
    const std::uint64_t failures_before = planner_metrics().total_failures();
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
        call_ms.add(ms);
        if (!r.instruction) ++metrics.emits_without_instruction;
    }
    if (r.instruction) issue(c, reason, stop_step, trim(*r.instruction));
    if (r.message) send_chat(c.step, *r.message);
}

void PlannerEngine::Impl::run_loop(const char* name, void (Impl::*once)()) {
    for (;;) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (stopping) return;
        }
        try {
            (this->*once)();
        } catch (const std::exception& e) {
            count_exception(name, e.what());  // e.g. out of memory while building a context
        } catch (...) {
            count_exception(name, "unknown exception");
        }
    }
}

void PlannerEngine::Impl::issue(const PlannerContext& c, EmitReason reason, std::uint64_t stop_step,
                                const std::string& text) {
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
    out.epoch = epoch;
    out.text = text;
    out.issued_step = c.step;
    out.planner = options.planner_name;
    out.stamp_ns = now_ns();
    std::optional<std::uint64_t> superseded;
    {
        std::lock_guard<std::mutex> lock(mutex);
        out.instruction_id = ++instruction_id;
        instruction_text = text;
        instruction_step = c.step;
        issued_any = true;
        emit_pending = false;
        ++metrics.instructions_issued;
        if (reason == EmitReason::Stop && c.step >= stop_step) staleness.add(static_cast<double>(c.step - stop_step));
        if (unsent) {
            superseded = unsent->instruction_id;
            ++metrics.instructions_superseded;
        }
        unsent = out;
        unsent_failures = 0;
        unsent_retry_at = Clock::now();
        changed.notify_all();
    }
    if (superseded) {
        log("instruction " + id_text(epoch, *superseded) + " was never written (the transport refused it); " +
            id_text(epoch, out.instruction_id) + " replaces it");
    }
    log("instruction #" + std::to_string(out.instruction_id) + " at step " + std::to_string(c.step) + " (" +
        to_string(reason) + "): " + text);
    publish_unsent();
}

// Writes the unsent instruction, if any and if due. Only the emit thread calls this, so the
// instruction sink is never called from two threads.
void PlannerEngine::Impl::publish_unsent() {
    msg::Instruction copy;
    {
        std::lock_guard<std::mutex> lock(mutex);
        if (!unsent || Clock::now() < unsent_retry_at) return;
        copy = *unsent;
    }
    bool ok = false;
    try {
        ok = instruction_sink && instruction_sink(copy);
    } catch (...) {
        ok = false;
    }
    int failures = 0;
    {
        std::lock_guard<std::mutex> lock(mutex);
        const bool current = unsent && unsent->instruction_id == copy.instruction_id;
        if (ok) {
            if (current) {
                if (unsent_failures > 0) ++metrics.publish_retries;
                failures = unsent_failures;
                unsent.reset();
            }
            ++written;
            changed.notify_all();
        } else {
            ++metrics.publish_failures;
            if (current) {
                failures = ++unsent_failures;
                const auto backoff = std::min<std::chrono::milliseconds>(
                    options.max_publish_backoff, options.publish_backoff * (1 << std::min(unsent_failures - 1, 16)));
                unsent_retry_at = Clock::now() + backoff;
            }
        }
    }
    if (ok && failures > 0) {
        log("instruction " + id_text(epoch, copy.instruction_id) + " written after " + std::to_string(failures) +
            " refused attempt" + (failures > 1 ? "s" : ""));
    } else if (!ok && failures == 1) {
        log("instruction " + id_text(epoch, copy.instruction_id) +
            " refused by the transport; retrying until it is written or replaced");
    }
}

// ---- the public face ----

PlannerEngine::PlannerEngine(std::unique_ptr<Planner> planner, EngineOptions options, InstructionSink instructions,
                             ChatSink chat)
    : impl_(std::make_unique<Impl>()) {
    if (!planner) throw Error("planner engine: no planner");
    impl_->planner = std::move(planner);
    impl_->options = std::move(options);
    impl_->instruction_sink = std::move(instructions);
    impl_->chat_sink = std::move(chat);
    impl_->epoch = impl_->options.epoch != 0 ? impl_->options.epoch : static_cast<std::uint64_t>(now_ns());
    impl_->metrics.epoch = impl_->epoch;
}

PlannerEngine::~PlannerEngine() { stop(); }

void PlannerEngine::start() {
    std::lock_guard<std::mutex> life(impl_->lifecycle_mutex);
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        if (impl_->started || impl_->stopping) return;
        impl_->started = true;
    }
    impl_->advance_thread = std::thread([this] { impl_->run_loop("advance loop", &Impl::advance_once); });
    impl_->emit_thread = std::thread([this] { impl_->run_loop("emit loop", &Impl::emit_once); });
}

void PlannerEngine::stop() {
    // Callers queue here; the first joins, the others find nothing left to join.
    std::lock_guard<std::mutex> life(impl_->lifecycle_mutex);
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
    if (observation.agent_id != impl_->options.agent_id) {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        ++impl_->metrics.observations_ignored;
        return;
    }
    post_observation(std::make_shared<const msg::Observation>(std::move(observation)));
}

void PlannerEngine::post_observation(std::shared_ptr<const msg::Observation> observation) {
    Impl& m = *impl_;
    if (!observation) return;
    std::lock_guard<std::mutex> lock(m.mutex);
    if (observation->agent_id != m.options.agent_id) {
        ++m.metrics.observations_ignored;
        return;
    }
    ++m.metrics.observations;
    ++m.observation_seq;
    const std::uint64_t step = observation->step;
    // A step below the last instruction's means a new episode: count the cadence from there.
    if (m.issued_any && step < m.instruction_step) m.instruction_step = step;
    m.latest = std::move(observation);
    if (!m.issued_any) {
        m.request_emit(EmitReason::First);
    } else if (m.options.mode.kind == InstructionMode::Kind::FixedCadence &&
               step >= m.instruction_step + m.options.mode.every) {
        m.request_emit(EmitReason::Cadence);
    }
    m.changed.notify_all();
}

void PlannerEngine::post_stop_event(const msg::StopEvent& stop) {
    Impl& m = *impl_;
    if (stop.agent_id != m.options.agent_id) return;
    std::string stale;
    {
        std::lock_guard<std::mutex> lock(m.mutex);
        ++m.metrics.stop_events;
        if (stop.epoch != m.epoch) {
            stale = "it ends an instruction of another gateway run (epoch " + std::to_string(stop.epoch) +
                    "); this gateway's epoch is " + std::to_string(m.epoch);
        } else if (stop.instruction_id != m.instruction_id) {
            stale = "it ends " + id_text(stop.epoch, stop.instruction_id) + ", but " +
                    (m.instruction_id == 0 ? std::string("none was issued yet") : id_text(m.epoch, m.instruction_id)) +
                    " is the newest";
        }
        if (!stale.empty()) {
            ++m.metrics.stale_stop_events;
        } else {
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
    }
    if (!stale.empty()) m.log("stop event at step " + std::to_string(stop.step) + " ignored: " + stale);
}

void PlannerEngine::post_action(const msg::Action& action) {
    if (action.agent_id != impl_->options.agent_id) return;
    std::lock_guard<std::mutex> lock(impl_->mutex);
    impl_->p_stop = action.p_stop;
}

void PlannerEngine::post_chat(msg::ChatMessage message) { impl_->receive_chat(std::move(message)); }

GatewayMetrics PlannerEngine::metrics() const {
    GatewayMetrics out;
    {
        std::lock_guard<std::mutex> lock(impl_->mutex);
        out = impl_->metrics;
        out.advance_ms = impl_->advance_ms.stats();
        out.emit_ms = impl_->emit_ms.stats();
        out.call_ms = impl_->call_ms.stats();
        out.staleness_steps = impl_->staleness.stats();
    }
    try {
        out.planner = impl_->planner->metrics();
    } catch (const std::exception& e) {
        impl_->count_exception("metrics", e.what());
        ++out.planner_exceptions;
    } catch (...) {
        impl_->count_exception("metrics", "unknown exception");
        ++out.planner_exceptions;
    }
    return out;
}

std::uint64_t PlannerEngine::epoch() const noexcept { return impl_->epoch; }

std::uint64_t PlannerEngine::last_instruction_id() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->instruction_id;
}

bool PlannerEngine::wait_for_instructions(std::uint64_t count, std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(impl_->mutex);
    return impl_->changed.wait_for(lock, timeout, [&] { return impl_->written >= count; });
}

const Planner& PlannerEngine::planner() const noexcept { return *impl_->planner; }

}  // namespace i2a::planner
