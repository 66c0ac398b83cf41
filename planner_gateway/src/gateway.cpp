#include "i2a/planner_gateway/gateway.hpp"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <optional>
#include <thread>

#include "i2a/core/error.hpp"

namespace i2a::planner {

namespace {

// One thread per reader: it waits for data, takes everything and hands it on. Only this thread
// takes from the reader (two takers would race for samples).
template <class T, class Handler>
std::thread watch(mw::Reader<T>& reader, const std::atomic<bool>& stopping, std::chrono::milliseconds poll,
                  Handler handler) {
    return std::thread([&reader, &stopping, poll, handler] {
        T sample;
        while (!stopping.load()) {
            if (!reader.wait_for_data(poll)) continue;
            while (!stopping.load() && reader.take_one(sample, nullptr)) handler(std::move(sample));
        }
    });
}

}  // namespace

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

struct Gateway::Impl {
    GatewayOptions options;
    ChatRoutes routes;
    std::optional<mw::Reader<msg::Observation>> observations;
    std::optional<mw::Reader<msg::StopEvent>> stops;
    std::optional<mw::Reader<msg::Action>> actions;
    std::optional<mw::Reader<msg::ChatMessage>> chat_in;
    std::optional<mw::Writer<msg::Instruction>> instructions;
    std::map<std::string, mw::Writer<msg::ChatMessage>> chat_out;  // by recipient
    std::unique_ptr<PlannerEngine> engine;
    std::atomic<bool> stopping{false};
    std::vector<std::thread> threads;
    std::mutex lifecycle;
    bool started = false;
};

Gateway::Gateway(mw::Participant& participant, const mw::QosSet& qos, const GatewayConfig& config,
                 std::unique_ptr<Planner> planner, GatewayOptions options)
    : impl_(std::make_unique<Impl>()) {
    if (!planner) throw Error("planner gateway: no planner");
    Impl& m = *impl_;
    m.options = std::move(options);
    const std::string& self = config.planner.agent_id;
    m.routes = chat_routes(config.chat, config.agents, self);

    using mw::MessageKind;
    m.observations.emplace(participant.create_reader<msg::Observation>(qos.for_topic(MessageKind::Observation)));
    m.stops.emplace(participant.create_reader<msg::StopEvent>(qos.for_topic(MessageKind::StopEvent)));
    if (m.options.watch_actions) {
        m.actions.emplace(participant.create_reader<msg::Action>(qos.for_topic(MessageKind::Action)));
    }
    m.instructions.emplace(participant.create_writer<msg::Instruction>(qos.for_topic(MessageKind::Instruction)));
    if (m.routes.enabled) {
        mw::QosProfile in = qos.for_topic(MessageKind::Chat);
        in.partitions = m.routes.read_partitions;
        m.chat_in.emplace(participant.create_reader<msg::ChatMessage>(in));
        for (const auto& [recipient, partition] : m.routes.write_partitions) {
            mw::QosProfile out = qos.for_topic(MessageKind::Chat);
            out.partitions = {partition};
            m.chat_out.emplace(recipient, participant.create_writer<msg::ChatMessage>(out));
        }
    }

    EngineOptions e;
    e.agent_id = self;
    e.planner_name = std::string(planner->kind()) + ":" + self;
    e.mode = config.planner.mode;
    e.limits = config.planner.limits;
    e.room = config.chat.room;
    e.peers = m.routes.peers;
    e.may_broadcast = m.routes.may_broadcast;
    e.multi_agent = m.routes.enabled;
    e.log = m.options.log;
    Impl* impl = impl_.get();
    m.engine = std::make_unique<PlannerEngine>(
        std::move(planner), std::move(e),
        [impl](msg::Instruction& i) { return static_cast<bool>(impl->instructions->write(i)); },
        [impl](msg::ChatMessage& c) {
            const auto it = impl->chat_out.find(c.recipient);
            return it != impl->chat_out.end() && static_cast<bool>(it->second.write(c));
        });
}

Gateway::~Gateway() { stop(); }

void Gateway::start() {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.lifecycle);
    if (m.started) return;
    m.started = true;
    m.engine->start();
    PlannerEngine* engine = m.engine.get();
    m.threads.push_back(watch(*m.observations, m.stopping, m.options.poll,
                              [engine](msg::Observation&& o) { engine->post_observation(std::move(o)); }));
    m.threads.push_back(
        watch(*m.stops, m.stopping, m.options.poll, [engine](msg::StopEvent&& s) { engine->post_stop_event(s); }));
    if (m.actions) {
        m.threads.push_back(
            watch(*m.actions, m.stopping, m.options.poll, [engine](msg::Action&& a) { engine->post_action(a); }));
    }
    if (m.chat_in) {
        m.threads.push_back(watch(*m.chat_in, m.stopping, m.options.poll,
                                  [engine](msg::ChatMessage&& c) { engine->post_chat(std::move(c)); }));
    }
}

void Gateway::stop() {
    Impl& m = *impl_;
    std::lock_guard<std::mutex> lock(m.lifecycle);
    m.stopping.store(true);
    for (std::thread& t : m.threads) {
        if (t.joinable()) t.join();
    }
    m.threads.clear();
    m.engine->stop();
}

GatewayMetrics Gateway::metrics() const { return impl_->engine->metrics(); }

const PlannerEngine& Gateway::engine() const noexcept { return *impl_->engine; }

const ChatRoutes& Gateway::routes() const noexcept { return impl_->routes; }

}  // namespace i2a::planner
