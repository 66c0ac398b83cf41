// Cyclone DDS backend — one Cyclone domain per domain id and process, shared by participants, and
// shared with the application's own Cyclone entities when it has them.
#pragma once

#include <memory>
#include <mutex>
#include <string>

#include "cyclone.hpp"
#include "i2a/middleware/config.hpp"

namespace i2a::mw::cyclonedds {

/// The Cyclone domain a TransportConfig's participants live in.
///
/// Cyclone runs one domain per id and process, with one configuration, and deleting it deletes
/// every participant in it. So: the first i2a participant of a domain id creates the domain with
/// the rendered configuration, later ones with the same configuration share it, and it is deleted
/// with the last of them — unless participants the application created are in it by then, which
/// keeps it. A domain the application created first (e.g. with a plain dds_create_participant) is
/// joined as it is, never deleted, when the TransportConfig asks for nothing it would have to
/// apply (default network section, no vendor XML).
class Domain {
public:
    /// The domain for `config.domain_id`. Throws i2a::TransportError naming the vendor when Cyclone
    /// refuses the configuration (naming the sources; Cyclone's log, on the process's log sink, says
    /// which setting), when an interface of the network section is not one of this host's, when the
    /// domain is already held with a different configuration (Cyclone cannot run two on one domain
    /// id in one process), or when the application created the domain and the TransportConfig asks
    /// for a network section or vendor XML i2a could not apply. i2a::ConfigError for a network
    /// section that cannot be rendered. Never touches Cyclone's log sinks. Thread-safe.
    static std::shared_ptr<Domain> acquire(const TransportConfig& config);

    Domain(const Domain&) = delete;
    Domain& operator=(const Domain&) = delete;
    ~Domain();

    dds_domainid_t id() const noexcept { return id_; }
    /// The configuration string i2a created the domain from (empty for the application's domain).
    const std::string& config() const noexcept { return config_; }
    /// Whether i2a created the domain (and may delete it).
    bool owned() const noexcept { return static_cast<bool>(domain_); }

    /// Counts a participant of this process in the domain, refusing (i2a::TransportError) what
    /// Cyclone DDS 0.10 cannot do: its access control keeps one permissions document per domain and
    /// process — the first secured participant's — and applies it to every later one, and it
    /// refuses an unsecured participant next to a secured one. So the participants of one domain in
    /// one process are all unsecured or all of one identity. Thread-safe.
    void admit(const ParticipantSecurity& security);
    /// Undoes admit(). Thread-safe.
    void leave(const ParticipantSecurity& security) noexcept;

private:
    Domain(dds_domainid_t id, std::string config, Entity domain);
    friend struct DomainRegistry;

    dds_domainid_t id_;
    std::string config_;
    Entity domain_;  // empty for a domain the application created
    std::mutex members_mutex_;
    std::string identity_;  // the permissions file of the secured participants, if any
    int secured_ = 0;
    int plain_ = 0;
};

}  // namespace i2a::mw::cyclonedds
