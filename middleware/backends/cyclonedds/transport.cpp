// The Cyclone DDS participant, and the entry points backend_registry.cpp expects.
#include "i2a/middleware/transport.hpp"

#include <climits>
#include <cstdint>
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
        owned_participant_ = make_entity(dds_create_participant(domain_->id(), qos.get(), nullptr),
                                         "cannot create a participant on domain " + std::to_string(domain_->id()));
        participant_ = handle(owned_participant_);
        domain_id_ = domain_->id();
    }

    // The application's participant: used, never deleted; its domain is the application's too.
    Participant(dds_entity_t adopted, dds_domainid_t domain_id) : participant_(adopted), domain_id_(domain_id) {}

    const char* vendor() const noexcept override { return vendor_name; }
    std::int32_t domain_id() const noexcept override { return static_cast<std::int32_t>(domain_id_); }

    std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec, EndpointState& state) override {
        return make_writer(participant_, topic(spec), spec, state);
    }

    std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec, EndpointState& state) override {
        return make_reader(participant_, topic(spec), spec, state);
    }

private:
    // One topic entity of our own per name, shared by the participant's writers and readers (on an
    // adopted participant, next to any topic entity of the application for the same topic).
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
        Entity topic = make_entity(
            dds_create_topic(participant_, type_support(spec.kind).descriptor, spec.topic.c_str(), nullptr, nullptr),
            "cannot create topic '" + spec.topic + "' of type " + std::string(type_name(spec.kind)));
        const dds_entity_t h = handle(topic);
        topics_.emplace(spec.topic, std::make_pair(spec.kind, std::move(topic)));
        return h;
    }

    // Declaration order is destruction order reversed: topics go before the participant, the
    // participant before the domain it lives in.
    std::shared_ptr<Domain> domain_;  // null for an adopted participant
    Entity owned_participant_;        // empty for an adopted participant
    dds_entity_t participant_ = 0;
    dds_domainid_t domain_id_ = 0;
    std::mutex mutex_;
    std::map<std::string, std::pair<MessageKind, Entity>> topics_;
};

}  // namespace

std::unique_ptr<ParticipantBackend> create_participant(const TransportConfig& config) {
    return std::make_unique<Participant>(config);
}

std::unique_ptr<ParticipantBackend> adopt_participant(std::intptr_t native) {
    const std::string what = "handle " + std::to_string(native);
    if (native <= 0 || native > INT32_MAX) {
        throw TransportError(std::string(vendor_name) + ": " + what + " is not a dds_entity_t (they are positive int32)");
    }
    const auto entity = static_cast<dds_entity_t>(native);
    const dds_entity_t participant = dds_get_participant(entity);
    if (participant != entity) {
        throw TransportError(std::string(vendor_name) + ": " + what +
                             (participant < 0 ? std::string(" is not an entity: ") + dds_strretcode(participant)
                                              : std::string(" is not a participant (it belongs to participant ") +
                                                    std::to_string(participant) + ")"));
    }
    dds_domainid_t domain = 0;
    check(dds_get_domainid(entity, &domain), "cannot read the domain of participant " + std::to_string(entity));
    return std::make_unique<Participant>(entity, domain);
}

}  // namespace i2a::mw::cyclonedds
