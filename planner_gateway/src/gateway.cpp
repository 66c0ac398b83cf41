#include "i2a/planner_gateway/gateway.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <set>
#include <thread>
#include <unordered_map>

#include "i2a/core/error.hpp"
#include "i2a/middleware/waitset.hpp"

namespace i2a::planner {

ChatRoutes chat_routes(const ChatConfig& chat, const std::vector<std::string>& agents, const std::string& self) {
    ChatRoutes r;
    if (chat.mode == ChatConfig::Mode::Off) return r;
    r.enabled = true;
    const std::string all = chat.room + "/all";
    auto to = [&](const std::string& id) { return chat.room + "/to/" + id; };
    r.read_partitions = {to(self), all};
    const bool centralised = chat.mode == ChatConfig::Mode::Centralised;
    if (!centralised || self == chat.hub) {
        for (const auto& id : agents) {
            if (id == self) continue;
            r.peers.push_back(id);
            r.write_partitions[id] = to(id);
        }
        r.may_broadcast = true;
        r.write_partitions["@all"] = all;
    } else if (chat.replies) {
        r.peers.push_back(chat.hub);
        r.write_partitions[chat.hub] = to(chat.hub);
    }
    return r;
}

namespace {

// At most this many samples are taken from one reader per wake, so that a busy topic cannot
// starve the others.
constexpr int max_takes_per_wake = 256;

}  // namespace

struct Gateway::Impl {
    struct Served {
        std::string id;
        ChatRoutes routes;
        std::unique_ptr<PlannerEngine> engine;
        std::optional<mw::Reader<msg::ChatMessage>> chat_in;
        std::map<std::string, mw::Writer<msg::ChatMessage>> chat_out;  // by recipient
        std::size_t chat_index = 0;                                   // in the wait set
    };

    GatewayOptions options;
    std::vector<std::unique_ptr<Served>> served;
    std::unordered_map<std::string, Served*> by_id;
    std::optional<mw::Reader<msg::Observation>> observations;
    std::optional<mw::Reader<msg::StopEvent>> stops;
    std::optional<mw::Reader<msg::Action>> actions;
    std::optional<mw::Writer<msg::Instruction>> instructions;
    mw::WaitSet waitset;
    std::size_t observation_index = 0, stop_index = 0, action_index = ~std::size_t{0};
    std::atomic<std::uint64_t> foreign{0};

    std::mutex lifecycle;
    bool started = false;
    std::atomic<bool> stopping{false};
    std::thread thread;

    Served* find(const std::string& id) const {
        const auto it = by_id.find(id);
        return it == by_id.end() ? nullptr : it->second;
    }

    const Served& at(const std::string& id) const {
        if (id.empty()) return *served.front();
        const Served* s = find(id);
        if (s == nullptr) throw Error("planner gateway: agent '" + id + "' is not served by this gateway");
        return *s;
    }

    void log(const std::string& line) const {
        if (!options.log) return;
        try {
            options.log(line);
        } catch (...) {
        }
    }

    template <class T, class Post>
    void drain(mw::Reader<T>& reader, Post post) {
        T sample;
        for (int n = 0; n < max_takes_per_wake && !stopping.load(); ++n) {
            if (!reader.take_one(sample)) return;
            if (!post(sample)) foreign.fetch_add(1, std::memory_order_relaxed);
        }
    }

    void serve(std::size_t index) {
        if (index == observation_index) {
            drain(*observations, [this](msg::Observation& o) {
                Served* s = find(o.agent_id);
                if (s == nullptr) return false;
                // The engine keeps the latest observation shared; the taken buffers go with it.
                s->engine->post_observation(std::make_shared<const msg::Observation>(std::move(o)));
                return true;
            });
        } else if (index == stop_index) {
            drain(*stops, [this](msg::StopEvent& e) {
                Served* s = find(e.agent_id);
                if (s != nullptr) s->engine->post_stop_event(e);
                return s != nullptr;
            });
        } else if (index == action_index) {
            drain(*actions, [this](msg::Action& a) {
                Served* s = find(a.agent_id);
                if (s != nullptr) s->engine->post_action(a);
                return s != nullptr;
            });
        } else {
            for (auto& s : served) {
                if (s->chat_in && s->chat_index == index) {
                    PlannerEngine& engine = *s->engine;
                    drain(*s->chat_in, [&engine](msg::ChatMessage& m) {
                        engine.post_chat(std::move(m));
                        return true;
                    });
                }
            }
        }
    }

    void run() {
        std::vector<std::size_t> ready;
        while (!stopping.load()) {
            try {
                // No timeout needed: stop() wakes the set.
                if (!waitset.wait(ready, std::chrono::hours(1))) continue;
                for (std::size_t i : ready) serve(i);
            } catch (const std::exception& e) {
                log(std::string("gateway: ") + e.what() + " (the sample is lost; serving goes on)");
            } catch (...) {
                log("gateway: unknown exception (the sample is lost; serving goes on)");
            }
        }
    }
};

Gateway::Gateway(mw::Participant& participant, const mw::QosSet& qos, const GatewayConfig& config,
                 std::unique_ptr<Planner> planner, GatewayOptions options)
    : Gateway(participant, qos,
              [&] {
                  std::vector<GatewayAgent> one;
                  one.push_back(GatewayAgent{config, std::move(planner), 0});
                  return one;
              }(),
              std::move(options)) {}

Gateway::Gateway(mw::Participant& participant, const mw::QosSet& qos, std::vector<GatewayAgent> agents,
                 GatewayOptions options)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.options = std::move(options);
    if (agents.empty()) throw ConfigError("", 0, "agents", "a planner gateway needs at least one agent");
    std::set<std::string> ids;
    for (const GatewayAgent& a : agents) {
        if (!a.planner) throw Error("planner gateway: no planner for agent '" + a.config.planner.agent_id + "'");
        if (!ids.insert(a.config.planner.agent_id).second) {
            throw ConfigError(a.config.planner.source_file, 0, "agents",
                              "agent '" + a.config.planner.agent_id + "' is named twice for one gateway");
        }
    }

    using mw::MessageKind;
    // Only the served agents' samples are deserialised: other agents' observations (images) on the
    // same topics are dropped by key before decoding.
    mw::ReaderOptions served_only;
    served_only.keys.assign(ids.begin(), ids.end());
    m.observations.emplace(participant.create_reader<msg::Observation>(
        qos.for_topic(MessageKind::Observation), mw::message_traits<msg::Observation>::topic, served_only));
    m.stops.emplace(participant.create_reader<msg::StopEvent>(qos.for_topic(MessageKind::StopEvent),
                                                              mw::message_traits<msg::StopEvent>::topic, served_only));
    if (m.options.watch_actions) {
        m.actions.emplace(participant.create_reader<msg::Action>(qos.for_topic(MessageKind::Action),
                                                                 mw::message_traits<msg::Action>::topic, served_only));
    }
    m.instructions.emplace(participant.create_writer<msg::Instruction>(qos.for_topic(MessageKind::Instruction)));
    m.observation_index = m.waitset.attach(*m.observations);
    m.stop_index = m.waitset.attach(*m.stops);
    if (m.actions) m.action_index = m.waitset.attach(*m.actions);

    const bool prefix = agents.size() > 1;
    for (GatewayAgent& a : agents) {
        auto s = std::make_unique<Impl::Served>();
        const GatewayConfig& config = a.config;
        s->id = config.planner.agent_id;
        s->routes = chat_routes(config.chat, config.agents, s->id);
        if (s->routes.enabled) {
            mw::QosProfile in = qos.for_topic(MessageKind::Chat);
            in.partitions = s->routes.read_partitions;
            s->chat_in.emplace(participant.create_reader<msg::ChatMessage>(in));
            s->chat_index = m.waitset.attach(*s->chat_in);
            for (const auto& [recipient, partition] : s->routes.write_partitions) {
                mw::QosProfile out = qos.for_topic(MessageKind::Chat);
                out.partitions = {partition};
                s->chat_out.emplace(recipient, participant.create_writer<msg::ChatMessage>(out));
            }
        }
        EngineOptions e;
        e.agent_id = s->id;
        e.planner_name = std::string(a.planner->kind()) + ":" + s->id;
        e.mode = config.planner.mode;
        e.planning = config.planner.planning;
        e.limits = config.planner.limits;
        e.budget = config.planner.budget;
        e.epoch = a.epoch;
        e.room = config.chat.room;
        e.peers = s->routes.peers;
        e.may_broadcast = s->routes.may_broadcast;
        e.multi_agent = s->routes.enabled;
        if (m.options.log) {
            const auto log = m.options.log;
            const std::string tag = prefix ? s->id + ": " : std::string();
            e.log = [log, tag](const std::string& line) { log(tag + line); };
        }
        Impl* impl = impl_.get();
        Impl::Served* self = s.get();
        s->engine = std::make_unique<PlannerEngine>(
            std::move(a.planner), std::move(e),
            [impl](const msg::Instruction& i) { return static_cast<bool>(impl->instructions->write(i)); },
            [self](const msg::ChatMessage& c) {
                const auto it = self->chat_out.find(c.recipient);
                return it != self->chat_out.end() && static_cast<bool>(it->second.write(c));
            });
        m.by_id.emplace(s->id, s.get());
        m.served.push_back(std::move(s));
    }
}

Gateway::~Gateway() { stop(); }

void Gateway::start() {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.lifecycle);
    if (m.started || m.stopping.load()) return;
    m.started = true;
    for (auto& s : m.served) s->engine->start();
    m.thread = std::thread([&m] { m.run(); });
}

void Gateway::stop() {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.lifecycle);
    m.stopping.store(true);
    m.waitset.wake();
    if (m.thread.joinable()) m.thread.join();
    for (auto& s : m.served) s->engine->stop();
}

std::vector<std::string> Gateway::agents() const {
    std::vector<std::string> out;
    for (const auto& s : impl_->served) out.push_back(s->id);
    return out;
}

GatewayMetrics Gateway::metrics(const std::string& agent) const {
    GatewayMetrics out = impl_->at(agent).engine->metrics();
    out.observations_ignored += impl_->foreign.load(std::memory_order_relaxed) + impl_->observations->counters().filtered;
    return out;
}

const PlannerEngine& Gateway::engine(const std::string& agent) const { return *impl_->at(agent).engine; }

const ChatRoutes& Gateway::routes(const std::string& agent) const { return impl_->at(agent).routes; }

std::uint64_t Gateway::foreign_samples() const noexcept {
    std::uint64_t n = impl_->foreign.load(std::memory_order_relaxed);
    n += impl_->observations->counters().filtered + impl_->stops->counters().filtered;
    if (impl_->actions) n += impl_->actions->counters().filtered;
    return n;
}

}  // namespace i2a::planner
