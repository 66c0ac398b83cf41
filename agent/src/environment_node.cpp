#include "i2a/agent/environment_node.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <set>
#include <optional>
#include <thread>
#include <unordered_map>

#include "clock.hpp"
#include "crew.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a/middleware/waitset.hpp"
#include "qos_defaults.hpp"

namespace i2a::agent {

namespace {

using Clock = std::chrono::steady_clock;

struct Seat {
    std::string id;
    msg::Observation obs;
    msg::Action action;   // the action applied at this step
    bool answered = false;  // an action for the current step arrived
    bool have_latest = false;  // real-time: an action of this episode arrived
    Clock::time_point heard{};
    bool ever_heard = false;
    bool lost = false;
    msg::AgentState state = msg::AgentState::Starting;
    std::uint64_t status_step = 0;
    std::optional<ActionGuard> guard;
    bool violation_logged = false;
};

}  // namespace

struct EnvironmentNode::Impl {
    std::unique_ptr<Environment> env;
    EnvironmentNodeOptions options;
    EnvironmentInfo info;
    std::unique_ptr<mw::Participant> participant;
    std::optional<mw::Writer<msg::Observation>> observations;
    std::optional<mw::Reader<msg::Action>> actions;
    std::optional<mw::Reader<msg::AgentStatus>> statuses;
    std::optional<mw::Writer<msg::AgentStatus>> own_status;
    mw::WaitSet waitset;
    std::size_t action_index = 0, status_index = 0;
    std::vector<Seat> seats;
    std::unordered_map<std::string, std::size_t> seat_of;
    std::set<std::string> observers_ready;  ///< ids of observers that said they are ready
    std::chrono::nanoseconds lease{std::chrono::seconds(3)};

    std::uint64_t episode = 0, step = 0;
    msg::Action incoming_action;
    msg::AgentStatus incoming_status;
    Clock::time_point first_step{}, last_step{};

    mutable std::mutex mutex;
    mutable std::condition_variable done_cv;
    bool done = false;
    EnvironmentMetrics metrics;

    std::mutex lifecycle;
    bool started = false;
    std::atomic<bool> stopping{false};
    std::thread thread;

    void log(const std::string& line) const {
        if (!options.log) return;
        try {
            options.log(line);
        } catch (...) {
        }
    }

    msg::Action noop(const Seat& s) const {
        msg::Action a;
        a.agent_id = s.id;
        a.episode = episode;
        a.step = step;
        a.has_discrete = info.actions.discrete > 0;
        a.discrete = info.actions.noop;
        a.continuous.assign(info.actions.continuous, 0.0f);
        return a;
    }

    // ---- input ----

    void heard(Seat& s) {
        s.heard = Clock::now();
        s.ever_heard = true;
        if (s.lost) {
            s.lost = false;
            log("agent '" + s.id + "' is back");
        }
    }

    void take_actions() {
        while (actions->take_one(incoming_action)) {
            const msg::Action& a = incoming_action;
            const auto it = seat_of.find(a.agent_id);
            std::lock_guard<std::mutex> lock(mutex);
            if (it == seat_of.end()) {
                ++metrics.refused_unknown_agent;
                continue;
            }
            Seat& s = seats[it->second];
            heard(s);
            if (a.episode != episode) {
                ++metrics.refused_other_episode;
                continue;
            }
            if (options.mode == StepMode::LockStep && (a.step != step || s.answered)) {
                ++metrics.refused_stale_step;
                continue;
            }
            if (options.mode == StepMode::RealTime && s.have_latest && a.step < s.action.step) {
                ++metrics.refused_stale_step;  // older than what it already sent
                continue;
            }
            if (s.guard && s.guard->apply(incoming_action, Clock::now()) != ActionGuard::Verdict::Passed) {
                const std::size_t i = it->second;
                metrics.guard[i] = s.guard->counters();
                if (!s.violation_logged) {
                    s.violation_logged = true;
                    pending_log.push_back("agent '" + s.id + "': an action broke its guard limits and was " +
                                          (metrics.guard[i].rejected > 0 ? "replaced by the no-op" : "clamped") +
                                          " (counted in env.guard; logged once)");
                }
            } else if (s.guard) {
                metrics.guard[it->second] = s.guard->counters();
            }
            if (options.mode == StepMode::LockStep) {
                s.action = a;
                s.answered = true;
            } else {
                s.action = a;
                s.have_latest = true;
                s.answered = a.step == step;
            }
        }
    }

    std::vector<std::string> pending_log;  // lines found under the mutex, logged after it

    void flush_log() {
        for (const std::string& line : pending_log) log(line);
        pending_log.clear();
    }

    void take_statuses() {
        while (statuses->take_one(incoming_status)) {
            const auto it = seat_of.find(incoming_status.agent_id);
            if (it == seat_of.end()) {  // an observer, the environment's own, or another run's
                // Every agent has an action writer of its own.
                if (observes_run_of(incoming_status, options.agents, static_cast<std::int64_t>(seats.size()))) {
                    observers_ready.insert(incoming_status.agent_id);
                }
                continue;
            }
            Seat& s = seats[it->second];
            s.state = incoming_status.state;
            s.status_step = incoming_status.step;
            if (s.state == msg::AgentState::Stopped) {
                if (!s.lost) log("agent '" + s.id + "' stopped");
                s.lost = true;
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.lost[it->second];
                continue;
            }
            std::lock_guard<std::mutex> lock(mutex);
            heard(s);
        }
    }

    void take_input(std::chrono::nanoseconds wait) {
        std::vector<std::size_t> ready;
        waitset.wait(ready, std::max(std::chrono::nanoseconds(0), wait));
        take_actions();
        flush_log();
        take_statuses();
    }

    // Agents whose heartbeats stopped for the lease are lost until heard again.
    void check_lost() {
        const auto now = Clock::now();
        for (std::size_t i = 0; i < seats.size(); ++i) {
            Seat& s = seats[i];
            if (s.lost || !s.ever_heard || now - s.heard < lease) continue;
            s.lost = true;
            {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.lost[i];
            }
            log("agent '" + s.id + "' lost: nothing heard for " +
                std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(lease).count()) +
                " ms; the run goes on without it");
        }
    }

    // ---- output ----

    bool episode_over() const {
        const std::uint64_t horizon = options.horizon > 0 ? options.horizon : info.horizon;
        return env->done() || (horizon > 0 && step >= horizon);
    }

    void publish(std::size_t i, bool over) {
        Seat& s = seats[i];
        env->observe(i, s.obs);
        s.obs.agent_id = s.id;
        s.obs.episode = episode;
        s.obs.step = step;
        s.obs.stamp_ns = wall_ns();
        s.obs.done = s.obs.done || over;
        if (!observations->write(s.obs)) {
            std::lock_guard<std::mutex> lock(mutex);
            ++metrics.write_failures;
        }
    }

    // ---- the run ----

    bool wait_for_agents() {
        const auto until = Clock::now() + options.start_timeout;
        for (;;) {
            std::vector<std::string> missing;
            for (const Seat& s : seats) {
                if (!s.ever_heard) missing.push_back(s.id);
            }
            if (missing.empty()) break;
            if (stopping.load()) return false;
            if (Clock::now() >= until) {
                std::string list;
                for (const auto& id : missing) list += (list.empty() ? "" : ", ") + id;
                std::lock_guard<std::mutex> lock(mutex);
                metrics.error = "no heartbeat from agent(s) " + list + " within " +
                                std::to_string(std::chrono::duration_cast<std::chrono::seconds>(options.start_timeout).count()) +
                                " s: are they running on this domain and vendor-compatible transport?";
                return false;
            }
            take_input(std::chrono::milliseconds(100));
        }
        // Their observation readers: a heartbeat proves the agent runs, not that this writer matched
        // its reader yet. Lock-step resends cover a late match; this only avoids the first resend.
        // Heartbeats are taken meanwhile, or the first lease check would find every agent silent.
        const auto matched_by = Clock::now() + std::chrono::seconds(5);
        while (!stopping.load() && Clock::now() < matched_by &&
               !observations->wait_for_matched(static_cast<std::int32_t>(seats.size()), std::chrono::milliseconds(100))) {
            take_input(std::chrono::nanoseconds(0));
        }
        // Observers (a recorder) are waited for in full: what they miss of a short run is lost to them.
        while (observers_ready.size() < options.observers) {
            if (stopping.load()) return false;
            if (Clock::now() >= until) {
                std::lock_guard<std::mutex> lock(mutex);
                metrics.error = "run.observers: " + std::to_string(options.observers) + " observer(s) expected, " +
                                std::to_string(observers_ready.size()) + " ready within " +
                                std::to_string(std::chrono::duration_cast<std::chrono::seconds>(options.start_timeout).count()) +
                                " s: is the recorder (i2a record) running on this domain, for these agents?";
                return false;
            }
            take_input(std::chrono::milliseconds(50));
        }
        std::lock_guard<std::mutex> lock(mutex);
        metrics.started = true;
        return true;
    }

    void collect_lockstep(bool& stop_now) {
        const auto t0 = Clock::now();
        const auto deadline_at = t0 + options.deadline;
        const auto hold_until = t0 + options.max_hold;
        auto next_resend = t0 + options.resend;
        bool held = false;
        for (;;) {
            check_lost();
            std::vector<std::size_t> pending;
            bool holding = false;
            const auto now = Clock::now();
            for (std::size_t i = 0; i < seats.size(); ++i) {
                Seat& s = seats[i];
                if (s.answered || s.lost) continue;
                const bool waiting = s.state == msg::AgentState::Waiting && s.status_step == step;
                if (now >= deadline_at && !(waiting && now < hold_until)) continue;
                pending.push_back(i);
                holding = holding || (waiting && now >= deadline_at);
            }
            held = held || holding;
            if (pending.empty() || stopping.load()) break;
            if (now >= next_resend) {
                for (std::size_t i : pending) publish(i, false);
                std::lock_guard<std::mutex> lock(mutex);
                metrics.resends += pending.size();
                next_resend = now + options.resend;
            }
            auto wake = std::min(next_resend, holding ? hold_until : deadline_at);
            take_input(wake - Clock::now());
        }
        if (held) {
            std::lock_guard<std::mutex> lock(mutex);
            ++metrics.holds;
            metrics.hold_ms += std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        }
        stop_now = stopping.load();
    }

    void collect_realtime(Clock::time_point tick_end) {
        while (!stopping.load()) {
            const auto now = Clock::now();
            if (now >= tick_end) break;
            take_input(tick_end - now);
        }
        check_lost();
    }

    void apply_step() {
        std::vector<msg::Action> joint;
        joint.reserve(seats.size());
        for (std::size_t i = 0; i < seats.size(); ++i) {
            Seat& s = seats[i];
            const bool have = options.mode == StepMode::LockStep ? s.answered : s.have_latest;
            if (!have || (options.mode == StepMode::RealTime && !s.answered)) {
                std::lock_guard<std::mutex> lock(mutex);
                ++metrics.missed_steps[i];
            }
            joint.push_back(have ? s.action : noop(s));
            s.answered = false;
        }
        env->step(joint);
        const auto now = Clock::now();
        std::lock_guard<std::mutex> lock(mutex);
        if (metrics.steps == 0) first_step = now;
        last_step = now;
        ++metrics.steps;
        metrics.step_times_s.push_back(std::chrono::duration<double>(now - first_step).count());
    }

    void run_episode() {
        env->reset(options.seed + episode);
        step = 0;
        for (Seat& s : seats) {
            s.answered = false;
            s.have_latest = false;
            if (s.guard) s.guard->reset();
        }
        auto next_tick = Clock::now();
        for (;;) {
            // A lock-step step lasts at least the period, publishing and applying included.
            const auto step_start = Clock::now();
            const bool over = episode_over();
            for (std::size_t i = 0; i < seats.size(); ++i) publish(i, over);
            if (over || stopping.load()) break;
            if (options.mode == StepMode::LockStep) {
                bool stop_now = false;
                collect_lockstep(stop_now);
                if (stop_now) break;
                if (options.period.count() > 0) {
                    const auto next = step_start + options.period;
                    while (!stopping.load() && Clock::now() < next) take_input(next - Clock::now());
                }
            } else {
                next_tick += options.period;
                collect_realtime(next_tick);
                if (stopping.load()) break;
            }
            apply_step();
            ++step;
            if (options.on_step) options.on_step(episode, step);
        }
        const std::vector<Figure> figures = env->summary();
        {
            std::lock_guard<std::mutex> lock(mutex);
            metrics.last_episode = figures;
            metrics.episode_figures.push_back(figures);
            if (!stopping.load()) ++metrics.episodes;
        }
        if (options.on_episode) options.on_episode(episode, figures);
    }

    void announce_end() {
        msg::AgentStatus s;
        s.agent_id = environment_status_id;
        s.state = msg::AgentState::Stopped;
        s.step = step;
        for (const Seat& seat : seats) s.counters.push_back({"agent:" + seat.id, 1});
        {
            std::lock_guard<std::mutex> lock(mutex);
            for (std::size_t i = 0; i < seats.size(); ++i) {
                if (!seats[i].guard) continue;
                s.counters.push_back({"guard_violations:" + seats[i].id, static_cast<std::int64_t>(metrics.guard[i].total_violations())});
                s.counters.push_back({"guard_rejected:" + seats[i].id, static_cast<std::int64_t>(metrics.guard[i].rejected)});
            }
        }
        // Best-effort by default: say it a few times.
        for (int k = 0; k < 5; ++k) {
            s.stamp_ns = wall_ns();
            (void)own_status->write(s);
            std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
    }

    void run() {
        try {
            if (wait_for_agents()) {
                log("every agent is here; " + std::to_string(options.episodes) + " episode(s) of " +
                    std::string(env->kind()) + ", " + to_string(options.mode));
                for (episode = 0; episode < options.episodes && !stopping.load(); ++episode) run_episode();
            }
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex);
            metrics.error = std::string("the environment failed: ") + e.what();
        }
        {
            std::lock_guard<std::mutex> lock(mutex);
            if (!metrics.error.empty()) log("error: " + metrics.error);
        }
        try {
            announce_end();
        } catch (...) {
        }
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
        done_cv.notify_all();
    }
};

EnvironmentNode::EnvironmentNode(std::unique_ptr<Environment> environment, EnvironmentNodeOptions options)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    if (!environment) throw Error("environment node: no environment");
    m.env = std::move(environment);
    m.options = std::move(options);
    m.info = m.env->info();
    if (m.options.agents.size() != m.info.agents) {
        throw ConfigError("", 0, "agents",
                          "the " + std::string(m.env->kind()) + " environment takes " + std::to_string(m.info.agents) +
                              " agent(s); the scenario names " + std::to_string(m.options.agents.size()));
    }
    if (m.options.mode == StepMode::RealTime && m.options.period.count() <= 0) {
        throw ConfigError("", 0, "run.control_period", "real-time mode needs a positive control period");
    }
    derive_qos(m.options.qos, m.options.period, m.options.mode, true);
    if (const auto lease = m.options.qos.for_topic(mw::MessageKind::Status).lease) m.lease = *lease;
    mw::TransportConfig transport = m.options.transport;
    if (transport.participant_name.empty() || transport.participant_name == "i2a") {
        transport.participant_name = "i2a-environment-" + std::string(m.env->kind());
    }
    m.participant = std::make_unique<mw::Participant>(transport);
    using mw::MessageKind;
    const mw::QosSet& qos = m.options.qos;
    m.observations.emplace(m.participant->create_writer<msg::Observation>(qos.for_topic(MessageKind::Observation)));
    m.actions.emplace(m.participant->create_reader<msg::Action>(qos.for_topic(MessageKind::Action)));
    m.statuses.emplace(m.participant->create_reader<msg::AgentStatus>(qos.for_topic(MessageKind::Status)));
    m.own_status.emplace(m.participant->create_writer<msg::AgentStatus>(qos.for_topic(MessageKind::Status)));
    m.action_index = m.waitset.attach(*m.actions);
    m.status_index = m.waitset.attach(*m.statuses);
    for (std::size_t i = 0; i < m.options.agents.size(); ++i) {
        Seat s;
        s.id = m.options.agents[i];
        if (!m.seat_of.emplace(s.id, i).second) throw ConfigError("", 0, "agents", "agent '" + s.id + "' is named twice");
        m.seats.push_back(std::move(s));
    }
    m.metrics.kind = std::string(m.env->kind());
    m.metrics.missed_steps.assign(m.seats.size(), 0);
    m.metrics.lost.assign(m.seats.size(), 0);
    m.metrics.guard.assign(m.seats.size(), GuardCounters{});
    m.metrics.guarded.assign(m.seats.size(), false);
    if (!m.options.guards.empty() && m.options.guards.size() != m.seats.size()) {
        throw ConfigError("", 0, "agents[].guard", "one guard per agent expected");
    }
    for (std::size_t i = 0; i < m.options.guards.size(); ++i) {
        if (!m.options.guards[i].enabled) continue;
        m.seats[i].guard.emplace(m.options.guards[i], m.info.actions);
        m.metrics.guarded[i] = true;
    }
}

EnvironmentNode::~EnvironmentNode() { stop(); }

void EnvironmentNode::start() {
    std::lock_guard<std::mutex> lock(impl_->lifecycle);
    if (impl_->started || impl_->stopping.load()) return;
    impl_->started = true;
    impl_->thread = std::thread([this] { impl_->run(); });
}

void EnvironmentNode::stop() {
    std::lock_guard<std::mutex> lock(impl_->lifecycle);
    impl_->stopping.store(true);
    impl_->waitset.wake();
    if (impl_->thread.joinable()) impl_->thread.join();
}

bool EnvironmentNode::wait(std::chrono::nanoseconds timeout) const {
    std::unique_lock<std::mutex> lock(impl_->mutex);
    return impl_->done_cv.wait_for(lock, timeout, [this] { return impl_->done; });
}

bool EnvironmentNode::finished() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    return impl_->done;
}

EnvironmentMetrics EnvironmentNode::metrics() const {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    EnvironmentMetrics out = impl_->metrics;
    const double span = std::chrono::duration<double>(impl_->last_step - impl_->first_step).count();
    out.steps_per_s = out.steps > 1 && span > 0 ? static_cast<double>(out.steps - 1) / span : 0.0;
    return out;
}

Environment& EnvironmentNode::environment() noexcept { return *impl_->env; }

namespace {

// Whether one of `status`'s counters is "agent:<id>" (non-zero) for one of `agents`.
bool names_an_agent_of(const msg::AgentStatus& status, const std::vector<std::string>& agents) {
    for (const msg::Counter& c : status.counters) {
        if (c.value == 0 || c.name.rfind("agent:", 0) != 0) continue;
        if (std::find(agents.begin(), agents.end(), c.name.substr(6)) != agents.end()) return true;
    }
    return false;
}

}  // namespace

bool observes_run_of(const msg::AgentStatus& status, const std::vector<std::string>& agents,
                     std::int64_t action_writers) {
    if (status.agent_id.rfind(observer_status_prefix, 0) != 0 || status.state != msg::AgentState::Running ||
        !names_an_agent_of(status, agents)) {
        return false;
    }
    std::int64_t observations = 0, actions = 0;
    for (const msg::Counter& c : status.counters) {
        if (c.name == "observation_writers") observations = c.value;
        if (c.name == "action_writers") actions = c.value;
    }
    return observations >= 1 && actions >= action_writers;
}

bool ends_run_of(const msg::AgentStatus& status, const std::vector<std::string>& agents) {
    return status.agent_id == environment_status_id && status.state == msg::AgentState::Stopped &&
           names_an_agent_of(status, agents);
}

}  // namespace i2a::agent
