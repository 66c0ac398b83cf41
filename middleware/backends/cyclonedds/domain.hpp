// Cyclone DDS backend — one Cyclone domain per domain id and process, shared by participants.
#pragma once

#include <memory>
#include <string>

#include "cyclone.hpp"
#include "i2a/middleware/config.hpp"

namespace i2a::mw::cyclonedds {

/// A Cyclone domain created with the configuration of a TransportConfig.
///
/// Cyclone lets a process create a domain once, and deleting it deletes every participant in it,
/// so domains are shared: the first participant of a domain id creates it, later ones with the
/// same configuration share it, and it is deleted with its last participant.
class Domain {
public:
    /// The domain for `config.domain_id`, created if no participant holds it. Throws
    /// i2a::TransportError naming the vendor when Cyclone refuses the configuration (with the
    /// vendor XML file, if any, and what Cyclone logged), when the domain is already held with a
    /// different configuration (Cyclone cannot run two on one domain id in one process), or when
    /// something outside i2a created the domain in this process. i2a::ConfigError for a network
    /// section that cannot be rendered. Thread-safe.
    static std::shared_ptr<Domain> acquire(const TransportConfig& config);

    Domain(const Domain&) = delete;
    Domain& operator=(const Domain&) = delete;
    ~Domain();

    dds_domainid_t id() const noexcept { return id_; }
    /// The configuration string the domain was created from.
    const std::string& config() const noexcept { return config_; }

private:
    Domain(dds_domainid_t id, std::string config, Entity domain);

    dds_domainid_t id_;
    std::string config_;
    Entity domain_;
};

}  // namespace i2a::mw::cyclonedds
