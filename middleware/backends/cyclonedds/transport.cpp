// The Cyclone DDS participant, and the entry points backend_registry.cpp expects.
#include "i2a/middleware/transport.hpp"

#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "convert.hpp"
#include "cyclone.hpp"
#include "domain.hpp"
#include "endpoints.hpp"
#include "i2a/core/error.hpp"

namespace i2a::mw::cyclonedds {

namespace {

class Participant final : public ParticipantBackend {
public:
    explicit Participant(const TransportConfig& config) : domain_(Domain::acquire(config)) {
        Qos qos(dds_create_qos());
        if (!qos) check(DDS_RETCODE_OUT_OF_RESOURCES, "cannot allocate a QoS object");
        dds_qset_entity_name(qos.get(), config.participant_name.c_str());
        participant_ = make_entity(dds_create_participant(domain_->id(), qos.get(), nullptr),
                                   "cannot create a participant on domain " + std::to_string(domain_->id()));
    }

    const char* vendor() const noexcept override { return vendor_name; }

    std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec, EndpointState& state) override {
        return make_writer(handle(participant_), topic(spec), spec, state);
    }

    std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec, EndpointState& state) override {
        return make_reader(handle(participant_), topic(spec), spec, state);
    }

private:
    // One topic entity per name, shared by the participant's writers and readers.
    dds_entity_t topic(const EndpointSpec& spec) {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = topics_.find(spec.topic);
        if (it != topics_.end()) {
            if (it->second.first != spec.kind) {
                throw TransportError(std::string(vendor_name) + ": topic '" + spec.topic + "' already carries " +
                                     std::string(type_name(it->second.first)) + ", not " +
                                     std::string(type_name(spec.kind)));
            }
            return handle(it->second.second);
        }
        Entity topic =
            make_entity(dds_create_topic(handle(participant_), type_support(spec.kind).descriptor, spec.topic.c_str(),
                                         nullptr, nullptr),
                        "cannot create topic '" + spec.topic + "' of type " + std::string(type_name(spec.kind)));
        const dds_entity_t h = handle(topic);
        topics_.emplace(spec.topic, std::make_pair(spec.kind, std::move(topic)));
        return h;
    }

    // Declaration order is destruction order reversed: topics go before the participant, the
    // participant before the domain it lives in.
    std::shared_ptr<Domain> domain_;
    Entity participant_;
    std::mutex mutex_;
    std::map<std::string, std::pair<MessageKind, Entity>> topics_;
};

}  // namespace

std::unique_ptr<ParticipantBackend> create_participant(const TransportConfig& config) {
    return std::make_unique<Participant>(config);
}

}  // namespace i2a::mw::cyclonedds
