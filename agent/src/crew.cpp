// The agents of one process: participants and endpoints, the DDS thread (instructions, heartbeats,
// logs), the controller groups, and the public Agent and AgentGroup over them.
#include "clock.hpp"
#include "crew.hpp"

#include <algorithm>
#include <set>

#include "control_group.hpp"
#include "i2a/controller/weights.hpp"
#include "i2a/core/error.hpp"
#include "i2a/planner_gateway/embeddings_encoder.hpp"
#include "qos_defaults.hpp"

namespace i2a::agent {

namespace {

using Clock = std::chrono::steady_clock;

std::string ref_text(msg::InstructionRef r) {
    return "#" + std::to_string(r.id) + " (epoch " + std::to_string(r.epoch) + ")";
}

void build_member(Member& m) {
    AgentConfig& cfg = m.config;
    if (cfg.id.empty() || cfg.id == "@all" || cfg.id.find_first_of("/*?[]@") != std::string::npos) {
        throw ConfigError("", 0, "agents.id", "'" + cfg.id + "' is not a valid agent id");
    }
    derive_qos(cfg.qos, cfg.control_period, cfg.step_mode);
    if (cfg.transport.participant_name.empty() || cfg.transport.participant_name == "i2a") {
        cfg.transport.participant_name = "i2a-agent-" + cfg.id;
    }
    m.participant = std::make_unique<mw::Participant>(cfg.transport);
    using mw::MessageKind;
    // This agent's samples only: the others' observations are dropped by key before decoding.
    mw::ReaderOptions mine;
    mine.keys = {cfg.id};
    m.observations.emplace(m.participant->create_reader<msg::Observation>(
        cfg.qos.for_topic(MessageKind::Observation), mw::message_traits<msg::Observation>::topic, mine));
    m.instructions.emplace(m.participant->create_reader<msg::Instruction>(
        cfg.qos.for_topic(MessageKind::Instruction), mw::message_traits<msg::Instruction>::topic, mine));
    m.actions.emplace(m.participant->create_writer<msg::Action>(cfg.qos.for_topic(MessageKind::Action)));
    m.stops.emplace(m.participant->create_writer<msg::StopEvent>(cfg.qos.for_topic(MessageKind::StopEvent)));
    m.status.emplace(m.participant->create_writer<msg::AgentStatus>(cfg.qos.for_topic(MessageKind::Status)));
    if (cfg.controller.kind == ControllerSpec::Kind::Learned) {
        m.dds.embed_dim = static_cast<std::size_t>(cfg.controller.learned.hparams.embed_dim);
        const controller::ControllerConfig& cc = cfg.controller.learned;
        m.dds.encoder = planner::make_language_encoder(cc.encoder, m.dds.embed_dim);
        // Weights trained with one encoder only understand its embeddings: refuse another before anything runs.
        if (!cc.weights_path.empty()) {
            try {
                controller::check_encoder(controller::Weights::load(cc.weights_path, cc.hparams), *m.dds.encoder,
                                          cc.weights_path);
            } catch (const ConfigError&) {
                throw;
            } catch (const Error& e) {
                throw ConfigError(cc.encoder.source_file, cc.encoder.line, "agents." + cfg.id + ".controller.encoder",
                                  e.what());
            }
        }
    }
    if (cfg.gateway) {
        if (!cfg.make_planner) throw ConfigError("", 0, "agents." + cfg.id + ".planner", "no planner to run");
        planner::GatewayConfig gc = *cfg.gateway;
        gc.planner.agent_id = cfg.id;
        gc.planner.planning = cfg.planning;
        planner::GatewayOptions options;
        options.log = cfg.log;
        m.gateway = std::make_unique<planner::Gateway>(*m.participant, cfg.qos, gc, cfg.make_planner(), options);
    }
    m.dds.heartbeat.agent_id = cfg.id;
    m.dds.heartbeat.counters = {{"steps", 0}, {"instructions", 0}, {"stop_events", 0}};
    // What the actuation guard did to this agent's own actions (the environment counts its own).
    if (cfg.guard.enabled) {
        for (const char* name : {"guard_clamped", "guard_rejected"}) m.dds.heartbeat.counters.push_back({name, 0});
    }
    // With the gateway in this process, its planner's health goes out with the heartbeat too.
    if (m.gateway) {
        for (const char* name : {"planner_failures", "planner_fallback_switches", "planner_fallback_active"}) {
            m.dds.heartbeat.counters.push_back({name, 0});
        }
    }
    m.counters.id = cfg.id;
}

}  // namespace

const char* to_string(StepMode mode) noexcept { return mode == StepMode::RealTime ? "realtime" : "lockstep"; }

planner::LatencyStats StepStats::stats() const {
    planner::LatencyStats s;
    s.count = count_;
    if (count_ == 0) return s;
    s.mean = sum_ / static_cast<double>(count_);
    std::array<double, 1024> v = ring_;
    std::sort(v.begin(), v.begin() + static_cast<long>(filled_));
    s.p95 = v[std::min(filled_ - 1, static_cast<std::size_t>(0.95 * static_cast<double>(filled_)))];
    s.max = v[filled_ - 1];
    return s;
}

std::vector<double> StepStats::values() const {
    std::vector<double> out;
    const std::size_t start = filled_ < ring_.size() ? 0 : next_;
    for (std::size_t k = 0; k < filled_; ++k) out.push_back(ring_[(start + k) % ring_.size()]);
    return out;
}

Crew::Crew(std::vector<AgentConfig> configs) {
    if (configs.empty()) throw ConfigError("", 0, "agents", "no agent to run");
    std::set<std::string> ids;
    for (AgentConfig& c : configs) {
        if (!ids.insert(c.id).second) throw ConfigError("", 0, "agents", "agent '" + c.id + "' is named twice");
        auto m = std::make_unique<Member>();
        m->config = std::move(c);
        build_member(*m);
        members_.push_back(std::move(m));
    }
    // Agents whose learned controllers are configured alike share one model and one batched pass;
    // scripted agents share one controller thread.
    std::vector<std::vector<Member*>> grouping;
    for (auto& m : members_) {
        auto fits = [&](const std::vector<Member*>& g) {
            const ControllerSpec& a = g.front()->config.controller;
            const ControllerSpec& b = m->config.controller;
            if (a.kind != b.kind) return false;
            return a.kind == ControllerSpec::Kind::Scripted || same_learned_controller(a.learned, b.learned);
        };
        auto it = std::find_if(grouping.begin(), grouping.end(), fits);
        if (it == grouping.end()) {
            grouping.push_back({m.get()});
        } else {
            it->push_back(m.get());
        }
    }
    for (auto& g : grouping) groups_.push_back(std::make_unique<ControlGroup>(std::move(g)));
    for (auto& g : groups_) {
        const std::string what = g->describe();
        for (Member* m : g->members()) m->counters.controller = what;
    }
    for (auto& m : members_) instruction_index_.push_back(instruction_set_.attach(*m->instructions));
}

Crew::~Crew() { stop(); }

void Crew::start() {
    std::lock_guard<std::mutex> lock(lifecycle_);
    if (started_ || stopping_.load()) return;
    started_ = true;
    for (auto& g : groups_) g->start();
    dds_thread_ = std::thread([this] { dds_loop(); });
    for (auto& m : members_) {
        if (m->gateway) m->gateway->start();
    }
}

void Crew::stop() {
    std::lock_guard<std::mutex> lock(lifecycle_);
    stopping_.store(true);
    for (auto& m : members_) {
        if (m->gateway) m->gateway->stop();
    }
    instruction_set_.wake();
    if (dds_thread_.joinable()) dds_thread_.join();
    for (auto& g : groups_) g->stop();
    if (started_) {
        for (auto& m : members_) send_heartbeat(*m, msg::AgentState::Stopped);
    }
}

void Crew::take_instruction(Member& m) {
    Member::Dds& d = m.dds;
    while (m.instructions->take_one(d.sample)) {
        const msg::Instruction& ins = d.sample;
        if (ins.agent_id != m.config.id) continue;
        const msg::InstructionRef ref = msg::ref(ins);
        if (!msg::supersedes(ref, d.received)) {
            {
                std::lock_guard<std::mutex> lock(m.metrics_mutex);
                ++m.counters.instructions_dropped;
            }
            m.log("instruction " + ref_text(ref) + " dropped: not newer than " + ref_text(d.received) +
                  " (a duplicate, or a replaced gateway's)");
            continue;
        }
        InstructionSlot slot;
        const std::uint64_t local = d.local_ids + 1;
        std::string error;
        if (d.encoder) {
            controller::EncodeResult r;
            if (!ins.embedding.empty()) {
                if (ins.embedding.size() != d.embed_dim) {
                    r.error = "its embedding has " + std::to_string(ins.embedding.size()) + " values; the controller takes " +
                              std::to_string(d.embed_dim);
                } else {
                    r = controller::make_setpoint(local, ins.embedding.data(), ins.embedding.size(), slot.setpoint);
                }
            } else {
                r = d.encoder->encode(ins.text, slot.setpoint.embedding.data());
                slot.setpoint.instruction_id = local;
                slot.setpoint.dim = static_cast<std::uint32_t>(d.embed_dim);
            }
            error = r.error;
        } else {
            slot.setpoint.instruction_id = local;
        }
        if (!error.empty()) {
            {
                std::lock_guard<std::mutex> lock(m.metrics_mutex);
                ++m.counters.instructions_dropped;
            }
            m.log("instruction " + ref_text(ref) + " dropped: " + error);
            continue;
        }
        slot.setpoint.active = true;
        slot.ref = ref;
        slot.issued_step = ins.issued_step;
        slot.text_size = static_cast<std::uint32_t>(std::min(ins.text.size(), slot.text.size()));
        std::copy_n(ins.text.data(), slot.text_size, slot.text.data());
        d.received = ref;
        d.local_ids = local;
        m.mailbox.publish(slot);
        {
            std::lock_guard<std::mutex> lock(m.metrics_mutex);
            ++m.counters.instructions_received;
        }
        if (m.group != nullptr) m.group->wake();
    }
}

namespace {

// Sets the heartbeat counter of that name, when the heartbeat carries it.
void set_counter(msg::AgentStatus& h, std::string_view name, std::uint64_t value) {
    for (auto& c : h.counters) {
        if (c.name == name) c.value = static_cast<std::int64_t>(value);
    }
}

}  // namespace

void Crew::send_heartbeat(Member& m, msg::AgentState state) {
    msg::AgentStatus& h = m.dds.heartbeat;
    h.state = state;
    // A waiting agent names the step it holds, as its own announcement did: a lock-step
    // environment holds only that step, and a heartbeat naming the last step acted on would undo
    // the announcement (the environment then misses the held step at its deadline).
    h.step = state == msg::AgentState::Waiting ? m.waiting_step.load(std::memory_order_relaxed)
                                               : m.last_step.load(std::memory_order_relaxed);
    h.stamp_ns = wall_ns();
    {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        h.counters[0].value = static_cast<std::int64_t>(m.counters.steps);
        h.counters[1].value = static_cast<std::int64_t>(m.counters.instructions);
        h.counters[2].value = static_cast<std::int64_t>(m.counters.stop_events);
        set_counter(h, "guard_clamped", m.counters.guard.clamped);
        set_counter(h, "guard_rejected", m.counters.guard.rejected);
    }
    if (m.gateway) {
        try {
            const planner::PlannerMetrics p = m.gateway->metrics().planner;
            set_counter(h, "planner_failures", p.total_failures());
            set_counter(h, "planner_fallback_switches", p.fallback_switches);
            set_counter(h, "planner_fallback_active", p.fallback_active);
        } catch (...) {
            // A planner whose metrics throw keeps the last values; the heartbeat still goes out.
        }
    }
    if (!m.status->write(h)) {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        ++m.counters.write_failures;
    }
}

void Member::log(const std::string& line) const {
    if (!config.log) return;
    try {
        config.log(config.id + ": " + line);
    } catch (...) {
    }
}

namespace {

void log_event(const Member& m, const ControlEvent& e) {
    const std::string at = "step " + std::to_string(e.step) + (e.episode ? " of episode " + std::to_string(e.episode) : "");
    switch (e.kind) {
        case ControlEvent::Kind::Consumed:
            m.log(at + ": instruction " + ref_text(e.ref) + " in force" +
                  (e.staleness ? " (" + std::to_string(e.staleness) + " steps after the stop)" : ""));
            break;
        case ControlEvent::Kind::Stopped: {
            char p[16];
            std::snprintf(p, sizeof p, "%.3f", static_cast<double>(e.p_stop));
            m.log(at + ": stop event for " + ref_text(e.ref) + ", cause " + msg::to_string(e.cause) + ", p_stop " + p);
            break;
        }
        case ControlEvent::Kind::Refused:
            m.log(at + ": instruction " + ref_text(e.ref) + " refused by the scripted controller (not in its vocabulary)");
            break;
        case ControlEvent::Kind::Waiting:
            m.log(at + ": waiting for an instruction (offline planning)");
            break;
    }
}

}  // namespace

void Crew::dds_loop() {
    std::vector<std::size_t> ready;
    auto next_heartbeat = Clock::now();
    const auto period = members_.front()->config.status_period;
    while (!stopping_.load()) {
        try {
            const auto wait = std::max(std::chrono::nanoseconds(0), next_heartbeat - Clock::now());
            if (instruction_set_.wait(ready, wait)) {
                for (std::size_t index : ready) {
                    for (std::size_t i = 0; i < members_.size(); ++i) {
                        if (instruction_index_[i] == index) take_instruction(*members_[i]);
                    }
                }
            }
            for (auto& m : members_) {
                ControlEvent e;
                while (m->events.pop(e)) log_event(*m, e);
            }
            if (Clock::now() >= next_heartbeat) {
                for (auto& m : members_) {
                    send_heartbeat(*m, m->waiting.load(std::memory_order_acquire) ? msg::AgentState::Waiting
                                                                                  : msg::AgentState::Running);
                }
                next_heartbeat = Clock::now() + period;
            }
        } catch (const std::exception& e) {
            members_.front()->log(std::string("agent DDS thread: ") + e.what() + " (going on)");
        }
    }
}

AgentMetrics Crew::metrics(std::size_t i) const {
    const Member& m = *members_[i];
    AgentMetrics out;
    {
        std::lock_guard<std::mutex> lock(m.metrics_mutex);
        out = m.counters;
        out.staleness = m.staleness.stats();
        out.staleness_series = m.staleness.values();
        const double span = std::chrono::duration<double>(m.control.last_step - m.control.first_step).count();
        out.steps_per_s = out.steps > 1 && span > 0 ? static_cast<double>(out.steps - 1) / span : 0.0;
    }
    if (m.gateway) out.planner = m.gateway->metrics();
    return out;
}

// ---- the public faces ----

Agent::Agent(AgentConfig config) {
    std::vector<AgentConfig> one;
    one.push_back(std::move(config));
    crew_ = std::make_unique<Crew>(std::move(one));
}
Agent::~Agent() = default;
void Agent::start() { crew_->start(); }
void Agent::stop() { crew_->stop(); }
const std::string& Agent::id() const noexcept { return crew_->member(0).config.id; }
AgentMetrics Agent::metrics() const { return crew_->metrics(0); }

AgentGroup::AgentGroup(std::vector<AgentConfig> configs) : crew_(std::make_unique<Crew>(std::move(configs))) {}
AgentGroup::~AgentGroup() = default;
void AgentGroup::start() { crew_->start(); }
void AgentGroup::stop() { crew_->stop(); }
std::vector<std::string> AgentGroup::ids() const {
    std::vector<std::string> out;
    for (std::size_t i = 0; i < crew_->size(); ++i) out.push_back(crew_->member(i).config.id);
    return out;
}
std::vector<AgentMetrics> AgentGroup::metrics() const {
    std::vector<AgentMetrics> out;
    for (std::size_t i = 0; i < crew_->size(); ++i) out.push_back(crew_->metrics(i));
    return out;
}
std::size_t AgentGroup::controller_groups() const noexcept { return crew_->groups(); }

}  // namespace i2a::agent
