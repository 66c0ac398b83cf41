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
#include "security_properties.hpp"

namespace i2a::mw::cyclonedds {

namespace {

class Participant final : public ParticipantBackend {
public:
    explicit Participant(const TransportConfig& config)
        : domain_(Domain::acquire(config)), security_(config.security) {
        Qos qos(dds_create_qos());
        if (!qos) check(DDS_RETCODE_OUT_OF_RESOURCES, "cannot allocate a QoS object");
        dds_qset_entity_name(qos.get(), config.participant_name.c_str());
        // Per participant, as QoS properties (so one process may hold several identities). The
        // builtin plugins by library name: libddsc finds them next to itself.
        if (security_.enabled()) {
            static const char* const plugins[][4] = {
                {"auth", "dds_security_auth", "init_authentication", "finalize_authentication"},
                {"crypto", "dds_security_crypto", "init_crypto", "finalize_crypto"},
                {"access", "dds_security_ac", "init_access_control", "finalize_access_control"}};
            for (const auto& p : plugins) {
                const std::string prefix = std::string("dds.sec.") + p[0] + ".library.";
                dds_qset_prop(qos.get(), (prefix + "path").c_str(), p[1]);
                dds_qset_prop(qos.get(), (prefix + "init").c_str(), p[2]);
                dds_qset_prop(qos.get(), (prefix + "finalize").c_str(), p[3]);
            }
        }
        for (const auto& [name, value] : security_file_properties(security_)) {
            dds_qset_prop(qos.get(), name.c_str(), value.c_str());
        }
        std::string what = "cannot create a participant on domain " + std::to_string(domain_->id());
        if (security_.enabled()) {
            what += " with DDS Security as '" + security_.name + "' (certificate " + security_.certificate +
                    ", permissions " + security_.permissions + "; Cyclone DDS's log says which check failed)";
        }
        domain_->admit(security_);
        try {
            owned_participant_ = make_entity(dds_create_participant(domain_->id(), qos.get(), nullptr), what);
        } catch (...) {
            domain_->leave(security_);
            throw;
        }
        admitted_ = true;
        participant_ = handle(owned_participant_);
        domain_id_ = domain_->id();
    }

    ~Participant() override {
        if (!admitted_) return;
        topics_.clear();  // before the participant, as the members would go
        owned_participant_ = Entity();
        domain_->leave(security_);
    }

    // The application's participant: used, never deleted; its domain is the application's too.
    Participant(dds_entity_t adopted, dds_domainid_t domain_id) : participant_(adopted), domain_id_(domain_id) {}

    const char* vendor() const noexcept override { return vendor_name; }
    std::int32_t domain_id() const noexcept override { return static_cast<std::int32_t>(domain_id_); }

    std::unique_ptr<WriterBackend> create_writer(const EndpointSpec& spec, EndpointState& state) override {
        return explain_refusal(security_, spec, true, [&] { return make_writer(participant_, topic(spec), spec, state); });
    }

    std::unique_ptr<ReaderBackend> create_reader(const EndpointSpec& spec, EndpointState& state) override {
        return explain_refusal(security_, spec, false, [&] { return make_reader(participant_, topic(spec), spec, state); });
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
    ParticipantSecurity security_;    // off for an adopted participant
    bool admitted_ = false;           // counted in domain_ (see Domain::admit)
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
