// The controller thread of a group of agents (algorithms 1 and 2 of the paper, appendix C).
//
// Per observation of each agent: a new episode resets that agent's recurrent state; the mailbox is
// read at the step boundary (an instruction that arrived mid-step waits for the next one); offline
// agents without an instruction wait (their status says so, so a lock-step environment holds the
// step); the others step, all of a learned group in one batched pass; the action goes out, and the
// stop gating may end the instruction with a stop event. Nothing here formats text or allocates
// after the first steps (logs go through the member's event ring to the DDS thread).
#include "clock.hpp"
#include "control_group.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "i2a/core/error.hpp"

namespace i2a::agent {

namespace {

using Clock = std::chrono::steady_clock;

// Whether `o` is newer than what `c` handled (the environment may publish a step again).
// A step below the last one of the same episode cannot be a late sample of the same writer (DDS
// keeps a writer's samples in order): it is an environment started again, whose run begins anew.
bool restarted(const Member::Control& c, const msg::Observation& o) {
    return c.seen_any && o.episode == c.episode && o.step < c.step;
}

bool is_new(const Member::Control& c, const msg::Observation& o) {
    return !c.seen_any || o.episode != c.episode || o.step > c.step || restarted(c, o);
}

}  // namespace

bool same_learned_controller(const controller::ControllerConfig& a, const controller::ControllerConfig& b) {
    const auto& x = a.options;
    const auto& y = b.options;
    return a.hparams == b.hparams && a.weights_path == b.weights_path && a.init_seed == b.init_seed &&
           a.model.precision == b.model.precision && a.model.simd == b.model.simd &&
           x.temperature == y.temperature && x.stop_threshold == y.stop_threshold && x.strict == y.strict &&
           x.greedy == y.greedy && x.latent_mode == y.latent_mode && x.compute_value == y.compute_value &&
           x.noop_action == y.noop_action && x.seed == y.seed;
}

ControlGroup::ControlGroup(std::vector<Member*> members) : members_(std::move(members)) {
    learned_ = members_.front()->config.controller.kind == ControllerSpec::Kind::Learned;
    if (learned_) {
        const controller::ControllerConfig& cc = members_.front()->config.controller.learned;
        model_ = controller::load_model(cc);
        controller::ControllerOptions options = cc.options;
        // The runtime gates stops itself (threshold, minimum and maximum steps, stuck): the
        // controller never ends an instruction on its own; an ended one is passed as inactive.
        options.stop_threshold = 1.0f;  // p_stop is clamped into (0, 1): never reached
        controller_ = std::make_unique<controller::Controller>(model_, options, members_.size());
        views_.resize(members_.size());
        setpoints_.resize(members_.size());
        results_.resize(members_.size());
    } else {
        for (Member* m : members_) {
            if (!m->config.controller.make_scripted) {
                throw ConfigError("", 0, "agents." + m->config.id + ".controller",
                                  "a scripted controller needs an environment that provides one");
            }
            m->control.scripted = m->config.controller.make_scripted();
            if (!m->control.scripted) {
                throw ConfigError("", 0, "agents." + m->config.id + ".controller",
                                  "the environment made no scripted controller");
            }
        }
    }
    for (Member* m : members_) {
        m->group = this;
        waitset_.attach(*m->observations);
        m->control.action.agent_id = m->config.id;
        m->control.stop.agent_id = m->config.id;
        m->control.waiting_status.agent_id = m->config.id;
        m->control.waiting_status.state = msg::AgentState::Waiting;
        if (m->config.guard.enabled) {
            ActionSpace space;
            space.discrete = m->config.discrete_actions;
            space.continuous = m->config.continuous_actions;
            space.noop = m->config.noop_action;
            m->control.guard.emplace(m->config.guard, space);
            m->counters.guarded = true;
        }
    }
}

ControlGroup::~ControlGroup() { stop(); }

std::string ControlGroup::describe() const {
    if (!learned_) return "scripted";
    const controller::ControllerConfig& cc = members_.front()->config.controller.learned;
    return "learned " + cc.preset + " " + controller::to_string(model_->precision()) + " (" + model_->kernel_name() +
           ")" + (cc.weights_path.empty() ? ", seeded untrained weights" : ", weights " + cc.weights_path);
}

void ControlGroup::start() { thread_ = std::thread([this] { run(); }); }

void ControlGroup::stop() {
    stopping_.store(true);
    waitset_.wake();
    if (thread_.joinable()) thread_.join();
}

void ControlGroup::wake() noexcept { waitset_.wake(); }

// Takes every observation the woken readers hold; marks members with a new one fresh.
void ControlGroup::drain(const std::vector<std::size_t>& ready) {
    for (std::size_t i : ready) {
        Member& m = *members_[i];
        Member::Control& c = m.control;
        while (m.observations->take_one(incoming_)) {
            if (incoming_.agent_id != m.config.id || !is_new(c, incoming_)) continue;
            // Swapping keeps both buffers alive: after the first steps nothing is allocated.
            std::swap(c.obs, incoming_);
            c.fresh = true;
            c.hold_counted = false;
        }
    }
}

bool ControlGroup::gather(std::vector<std::size_t>& stepping) {
    stepping.clear();
    std::vector<std::size_t>& ready = ready_;
    if (!waitset_.wait(ready, std::chrono::hours(1)) && !waitset_.woken()) return false;
    drain(ready);
    // Agents of a lock-step environment get their observations together: give the rest of the
    // group a moment to arrive, so that one batched pass serves them all.
    if (learned_ && members_.size() > 1) {
        const auto until = Clock::now() + std::chrono::microseconds(500);
        for (;;) {
            const bool all = std::all_of(members_.begin(), members_.end(),
                                         [](const Member* m) { return m->control.fresh || m->control.waiting; });
            if (all || Clock::now() >= until) break;
            if (waitset_.wait(ready, until - Clock::now())) drain(ready);
        }
    }
    for (std::size_t i = 0; i < members_.size(); ++i) {
        Member& m = *members_[i];
        if (m.control.fresh || m.control.waiting) {
            if (prepare(i)) stepping.push_back(i);
        }
    }
    return true;
}

void ControlGroup::start_waiting(Member& m, std::uint64_t step) {
    Member::Control& c = m.control;
    if (c.waiting && c.waiting_status.step == step) return;
    const bool began = !c.waiting;
    if (began) {
        c.waiting = true;
        c.wait_start = Clock::now();
        m.waiting_step.store(step, std::memory_order_relaxed);
        m.waiting.store(true, std::memory_order_release);
    }
    // At once rather than at the next heartbeat: a lock-step environment holds the step named
    // here for it (the one whose action is withheld), so a wait that began at a stop event is
    // announced again when the next observation comes.
    c.waiting_status.step = step;
    c.waiting_status.stamp_ns = wall_ns();
    m.waiting_step.store(step, std::memory_order_relaxed);
    if (!m.status->write(c.waiting_status)) {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        ++m.counters.write_failures;
    }
    if (!began) return;
    ControlEvent e;
    e.kind = ControlEvent::Kind::Waiting;
    e.episode = c.episode;
    e.step = c.step;
    m.events.push(e);
}

void ControlGroup::consume_instruction(Member& m, std::size_t i) {
    if (!m.mailbox.refresh()) return;
    Member::Control& c = m.control;
    c.slot = m.mailbox.current();
    c.in_force = true;
    c.steps_in_instruction = 0;
    c.unchanged_steps = 0;
    ControlEvent e;
    e.kind = ControlEvent::Kind::Consumed;
    e.episode = c.episode;
    e.step = c.step;
    e.ref = c.slot.ref;
    double waited_ms = 0.0;
    if (c.waiting) {
        waited_ms = std::chrono::duration<double, std::milli>(Clock::now() - c.wait_start).count();
        c.waiting = false;
        m.waiting.store(false, std::memory_order_release);
    }
    bool staled = false;
    if (c.stop_step) {
        e.staleness = c.stop_episode == c.episode && c.step >= *c.stop_step ? c.step - *c.stop_step : c.step;
        staled = true;
        c.stop_step.reset();
    }
    if (learned_) {
        setpoints_[i] = c.slot.setpoint;
    } else {
        const std::string reason = c.scripted->set_instruction(std::string(c.slot.text.data(), c.slot.text_size));
        if (!reason.empty()) {
            // Not understood: the controller acts as with no instruction, and the planner learns of
            // it by a stop event (cause stuck), so that it issues another.
            {
                std::lock_guard<std::mutex> lock(m.metrics_mutex);
                ++m.counters.refused_instructions;
            }
            ControlEvent r = e;
            r.kind = ControlEvent::Kind::Refused;
            m.events.push(r);
            publish_stop(m, i, 0.0f, msg::StopCause::Stuck);
        }
    }
    std::lock_guard<std::mutex> lock(m.metrics_mutex);
    ++m.counters.instructions;
    m.counters.blocking_ms += waited_ms;
    if (staled) m.staleness.add(static_cast<double>(e.staleness));
    m.events.push(e);
}

bool ControlGroup::prepare(std::size_t i) {
    Member& m = *members_[i];
    Member::Control& c = m.control;
    if (c.fresh) {
        const msg::Observation& o = c.obs;
        if (!c.seen_any || o.episode != c.episode || restarted(c, o)) {
            if (c.seen_any) {
                if (learned_) {
                    controller_->reset(i);
                } else {
                    c.scripted->reset();
                }
            }
            c.episode = o.episode;
            c.seen_any = true;
            if (c.guard) c.guard->reset();
            c.steps_in_instruction = 0;
            c.unchanged_steps = 0;
            c.last_features.clear();
            std::lock_guard<std::mutex> lock(m.metrics_mutex);
            ++m.counters.episodes;
        }
        c.step = o.step;
        m.last_step.store(o.step, std::memory_order_relaxed);
    }
    // The step boundary: the only place an instruction is taken.
    consume_instruction(m, i);
    if (c.obs.done) {
        // The episode is over: nothing to act on. A host whose lock-step waits for an answer to
        // every observation gets the no-op (counted as a step, not a controller pass).
        if (c.fresh && m.config.answer_final_observation) {
            const float zeros[1] = {0.0f};
            finish(m, i, m.config.noop_action, zeros, 0, 0.0f, false, false);
        }
        c.fresh = false;
        return false;
    }
    if (m.config.planning == PlanningMode::Offline && !c.in_force) {
        if (c.fresh && !c.hold_counted) {
            c.hold_counted = true;
            start_waiting(m, c.step);
            {
                std::lock_guard<std::mutex> lock(m.metrics_mutex);
                ++m.counters.blocking_steps;
            }
            if (m.config.step_mode == StepMode::RealTime) {
                // The environment does not wait: tell it to do nothing rather than repeat the last action.
                const float zeros[1] = {0.0f};
                finish(m, i, m.config.noop_action, zeros, 0, 0.0f, false, false);
                c.fresh = false;
                return false;
            }
        }
        // Lock-step: the observation is held until the instruction comes (the DDS thread wakes us).
        return false;
    }
    if (!c.fresh) return false;
    c.fresh = false;
    return true;
}

void ControlGroup::step_learned(const std::vector<std::size_t>& stepping) {
    if (stepping.empty()) return;
    for (std::size_t i = 0; i < members_.size(); ++i) views_[i] = controller::Observation{};
    for (std::size_t i : stepping) {
        const msg::Observation& o = members_[i]->control.obs;
        controller::Observation& v = views_[i];
        v.features = o.features.data();
        v.size = o.features.size();
        if (o.image_encoding == msg::ImageEncoding::Rgb8 || o.image_encoding == msg::ImageEncoding::Gray8) {
            v.image.data = o.image_data.data();
            v.image.width = static_cast<int>(o.image_width);
            v.image.height = static_cast<int>(o.image_height);
            v.image.channels = o.image_encoding == msg::ImageEncoding::Rgb8 ? 3 : 1;
        }
        if (v.features == nullptr) {
            // An agent whose observation has no features must still be told apart from one that
            // does not step now (null data): give it an empty, non-null view.
            static const float none[1] = {0.0f};
            v.features = none;
        }
    }
    // Agents that do not step now pass a null observation: the controller refuses them and keeps
    // their state, and steps the others.
    (void)controller_->step_batch(views_.data(), setpoints_.data(), results_.data(), members_.size());
    for (std::size_t i : stepping) {
        Member& m = *members_[i];
        const controller::StepResult& r = results_[i];
        if (!r.ok()) {
            std::lock_guard<std::mutex> lock(m.metrics_mutex);
            ++m.counters.refused_steps;
            continue;
        }
        finish(m, i, r.action.discrete, r.action.continuous.data(), r.action.continuous_size, r.p_stop, false, true);
    }
}

void ControlGroup::step_scripted(const std::vector<std::size_t>& stepping) {
    for (std::size_t i : stepping) {
        Member& m = *members_[i];
        ScriptedController::Decision d;
        try {
            d = m.control.scripted->step(m.control.obs);
        } catch (const std::exception&) {
            std::lock_guard<std::mutex> lock(m.metrics_mutex);
            ++m.counters.refused_steps;
            continue;
        }
        const std::int32_t discrete = d.has_discrete ? d.discrete : -1;
        finish(m, i, discrete, d.continuous.data(), static_cast<std::uint32_t>(d.continuous.size()), d.p_stop, d.stopped,
               true);
    }
}

void ControlGroup::finish(Member& m, std::size_t i, std::int32_t discrete, const float* continuous,
                          std::uint32_t continuous_size, float p_stop, bool scripted_stop, bool gate) {
    Member::Control& c = m.control;
    msg::Action& a = c.action;
    a.episode = c.episode;
    a.step = c.step;
    a.stamp_ns = wall_ns();
    a.has_discrete = discrete >= 0;
    a.discrete = discrete >= 0 ? discrete : 0;
    a.continuous.assign(continuous, continuous + continuous_size);
    a.instruction_id = c.in_force ? c.slot.ref.id : 0;
    a.p_stop = p_stop;
    // The actuation guard sees every action this agent writes, whatever produced it.
    if (c.guard) (void)c.guard->apply(a, Clock::now());
    const bool written = static_cast<bool>(m.actions->write(a));
    const auto now = Clock::now();
    {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        if (c.guard) m.counters.guard = c.guard->counters();
        if (!written) ++m.counters.write_failures;
        if (m.counters.steps == 0) c.first_step = now;
        c.last_step = now;
        ++m.counters.steps;
    }
    if (!gate) return;
    // Stuck: the features did not change for stuck_steps steps while an instruction was in force.
    const StopGating& g = m.config.stop;
    const std::vector<float>& f = c.obs.features;
    if (g.stuck_steps > 0) {
        bool unchanged = c.last_features.size() == f.size() && !f.empty();
        for (std::size_t k = 0; unchanged && k < f.size(); ++k) {
            unchanged = std::fabs(f[k] - c.last_features[k]) < g.stuck_epsilon;
        }
        c.unchanged_steps = unchanged ? c.unchanged_steps + 1 : 0;
        c.last_features.assign(f.begin(), f.end());
    }
    if (!c.in_force) return;
    ++c.steps_in_instruction;
    const bool head = learned_ ? p_stop >= g.threshold && c.steps_in_instruction >= g.min_steps : scripted_stop;
    const bool timer = g.max_steps > 0 && c.steps_in_instruction >= g.max_steps;
    const bool stuck = g.stuck_steps > 0 && c.unchanged_steps >= g.stuck_steps;
    if (head) {
        publish_stop(m, i, p_stop, msg::StopCause::Head);
    } else if (stuck) {
        publish_stop(m, i, p_stop, msg::StopCause::Stuck);
    } else if (timer) {
        publish_stop(m, i, p_stop, msg::StopCause::Timer);
    }
}

void ControlGroup::publish_stop(Member& m, std::size_t i, float p_stop, msg::StopCause cause) {
    Member::Control& c = m.control;
    msg::StopEvent& s = c.stop;
    s.epoch = c.slot.ref.epoch;
    s.instruction_id = c.slot.ref.id;
    s.step = c.step;
    s.p_stop = p_stop;
    s.cause = cause;
    s.stamp_ns = wall_ns();
    const bool written = static_cast<bool>(m.stops->write(s));
    c.in_force = false;
    c.stop_step = c.step;
    c.stop_episode = c.episode;
    if (learned_) {
        setpoints_[i].active = false;  // the null embedding (or the no-op in strict mode) from now on
    } else {
        c.scripted->clear_instruction();
    }
    {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        if (!written) ++m.counters.write_failures;
        ++m.counters.stop_events;
        ++m.counters.stops_by_cause[static_cast<std::size_t>(cause)];
    }
    ControlEvent e;
    e.kind = ControlEvent::Kind::Stopped;
    e.episode = c.episode;
    e.step = c.step;
    e.ref = c.slot.ref;
    e.p_stop = p_stop;
    e.cause = cause;
    m.events.push(e);
    if (m.config.planning == PlanningMode::Offline) start_waiting(m, c.step + 1);
}

void ControlGroup::run() {
    std::vector<std::size_t> stepping;
    stepping.reserve(members_.size());
    ready_.reserve(members_.size());
    while (!stopping_.load()) {
        if (!gather(stepping)) continue;
        if (stopping_.load()) break;
        if (learned_) {
            step_learned(stepping);
        } else {
            step_scripted(stepping);
        }
    }
}

}  // namespace i2a::agent
