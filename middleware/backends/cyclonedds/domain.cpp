#include "domain.hpp"

#include <cstdlib>
#include <map>
#include <mutex>

#include "host_interfaces.hpp"
#include "i2a/core/error.hpp"
#include "network_xml.hpp"

namespace i2a::mw::cyclonedds {

// Domains by id, with the number of i2a participants holding each. A reference count of our own
// rather than weak_ptr: a domain is deleted under the registry lock, so a participant created at
// the same moment either shares it or creates it anew, never meets one that is half gone.
struct DomainRegistry {
    std::mutex mutex;
    std::map<dds_domainid_t, std::pair<std::unique_ptr<Domain>, int>> domains;

    static DomainRegistry& get() {
        // Leaked on purpose: participants held by static objects may outlive any static registry.
        static DomainRegistry* r = new DomainRegistry;
        return *r;
    }

    static std::unique_ptr<Domain> make(dds_domainid_t id, std::string config, Entity domain) {
        return std::unique_ptr<Domain>(new Domain(id, std::move(config), std::move(domain)));
    }
};

namespace {

std::string describe_sources(const TransportConfig& config) {
    std::string s = "the transport.network section";
    if (!config.vendor_xml_file.empty()) s += " and vendor XML file '" + config.vendor_xml_file + "'";
    const char* env = std::getenv("CYCLONEDDS_URI");
    if (env != nullptr && *env != '\0') s += " over CYCLONEDDS_URI";
    return s;
}

// Whether the configuration asks for nothing beyond Cyclone's own configuration (which, for a
// domain the application created, is what is in force).
bool asks_nothing(const TransportConfig& config) {
    const NetworkConfig plain;
    const NetworkConfig& n = config.network;
    return config.vendor_xml_file.empty() && n.interfaces == plain.interfaces && n.multicast == plain.multicast &&
           n.initial_peers == plain.initial_peers && n.max_participant_index == plain.max_participant_index;
}

// Refuses to join the application's domain with a configuration i2a would have to apply.
void require_nothing_asked(const TransportConfig& transport, const std::string& where) {
    if (asks_nothing(transport)) return;
    check(DDS_RETCODE_PRECONDITION_NOT_MET,
          where + " was created in this process by the application, whose configuration is in force, so " +
              describe_sources(transport) + " cannot be applied (leave them out to share the domain)");
}

// Whether entities i2a did not make live in `domain` (its last i2a participant is gone by now).
bool has_other_participants(dds_entity_t domain) {
    return dds_get_children(domain, nullptr, 0) > 0;
}

}  // namespace

Domain::Domain(dds_domainid_t id, std::string config, Entity domain)
    : id_(id), config_(std::move(config)), domain_(std::move(domain)) {}

Domain::~Domain() = default;

void Domain::admit(const ParticipantSecurity& security) {
    std::lock_guard<std::mutex> lock(members_mutex_);
    const std::string where = std::string(vendor_name) + ": domain " + std::to_string(id_) + ": ";
    if (security.enabled()) {
        if (plain_ > 0) {
            throw TransportError(where + "a participant with DDS Security as '" + security.name +
                                 "' cannot join unsecured participants of this process (Cyclone DDS 0.10 refuses "
                                 "the mix in one domain and process; run it in a process of its own)");
        }
        if (secured_ > 0 && security.permissions != identity_) {
            throw TransportError(where + "a participant with DDS Security as '" + security.name +
                                 "' cannot join the secured participants of this process, which use the "
                                 "permissions " + identity_ +
                                 ": Cyclone DDS 0.10 applies the first secured participant's permissions to every "
                                 "participant of a domain in a process; run each identity in its own process");
        }
        identity_ = security.permissions;
        ++secured_;
    } else {
        if (secured_ > 0) {
            throw TransportError(where + "an unsecured participant cannot join the participants of this process that "
                                 "use DDS Security (" + identity_ +
                                 "): Cyclone DDS 0.10 refuses the mix in one domain and process");
        }
        ++plain_;
    }
}

void Domain::leave(const ParticipantSecurity& security) noexcept {
    std::lock_guard<std::mutex> lock(members_mutex_);
    if (security.enabled()) {
        if (--secured_ == 0) identity_.clear();
    } else {
        --plain_;
    }
}

std::shared_ptr<Domain> Domain::acquire(const TransportConfig& transport) {
    const dds_domainid_t id = static_cast<dds_domainid_t>(transport.domain_id);
    const std::string where = "domain " + std::to_string(id);
    const char* env = std::getenv("CYCLONEDDS_URI");
    const std::string config = compose_domain_config(env != nullptr ? env : "", render_network_xml(transport.network),
                                                     transport.vendor_xml_file);
    DomainRegistry& r = DomainRegistry::get();
    std::lock_guard<std::mutex> lock(r.mutex);
    auto it = r.domains.find(id);
    if (it != r.domains.end()) {
        const Domain& held = *it->second.first;
        if (!held.owned()) require_nothing_asked(transport, where);
        if (held.owned() && held.config() != config) {
            throw TransportError(std::string(vendor_name) + ": " + where +
                                 " is already in use in this process with another network configuration or vendor "
                                 "XML (Cyclone DDS runs one configuration per domain and process); in use: " +
                                 held.config() + "; asked for: " + config);
        }
    } else {
        // Cyclone reports a configuration it refuses only in its log, whose sinks belong to the
        // application: what can be checked beforehand is checked here, the rest names the sources.
        const ResolvedInterfaces interfaces = resolve_interfaces(transport.network.interfaces);
        if (!interfaces.problem.empty()) {
            check(DDS_RETCODE_BAD_PARAMETER,
                  "cannot create " + where + " from the transport.network section: " + interfaces.problem);
        }
        const dds_entity_t rc = dds_create_domain(id, config.c_str());
        std::unique_ptr<Domain> domain;
        if (rc == DDS_RETCODE_PRECONDITION_NOT_MET) {
            // The application created it (or Cyclone did, for one of the application's participants).
            require_nothing_asked(transport, where);
            domain = DomainRegistry::make(id, "", Entity());
        } else {
            check(rc, "cannot create " + where + " from " + describe_sources(transport) +
                          " (Cyclone DDS's log, on the process's log sink, names the setting it refused)");
            domain = DomainRegistry::make(id, config, Entity(EntityDeleter::pointer(rc)));
        }
        it = r.domains.emplace(id, std::make_pair(std::move(domain), 0)).first;
    }
    ++it->second.second;
    return std::shared_ptr<Domain>(it->second.first.get(), [id](Domain*) {
        DomainRegistry& reg = DomainRegistry::get();
        std::lock_guard<std::mutex> guard(reg.mutex);
        auto found = reg.domains.find(id);
        if (found == reg.domains.end() || --found->second.second > 0) return;
        const Domain& d = *found->second.first;
        // The application's participants in a domain i2a created keep it (deleting it would delete
        // them): it stays, shared by later i2a participants of the same configuration.
        if (d.owned() && has_other_participants(handle(d.domain_))) return;
        reg.domains.erase(found);
    });
}

}  // namespace i2a::mw::cyclonedds
