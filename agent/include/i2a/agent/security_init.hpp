// i2a — making the DDS Security files of a scenario (`i2a security init`) with the openssl binary.
//
// One identity CA and one permissions CA (ECDSA P-256), one certificate and key per participant,
// a governance document (ENCRYPT everywhere, no unauthenticated participants, the scenario's
// domain) and one permissions document per participant that grants the i2a topics and, for chat,
// exactly the partitions the participant's chat routes use (planner::chat_routes): in hub mode a
// spoke may write only `<room>/to/<hub>`, and that only with replies on.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "i2a/agent/scenario.hpp"
#include "i2a/middleware/security.hpp"

namespace i2a::agent {

/// What one participant may do, and who it is.
struct SecurityGrant {
    std::string name;                                ///< agent id, "environment" or "gateway"
    std::vector<std::string> chat_write_partitions;  ///< partitions of i2a/chat it may publish in
    std::vector<std::string> chat_read_partitions;   ///< partitions of i2a/chat it may subscribe to
    /// Topics granted like the i2a topics other than chat (publish and subscribe, any partition),
    /// for an application's own topics.
    std::vector<std::string> extra_topics;
};

struct SecurityInitOptions {
    std::string dir;              ///< output folder, created when missing
    std::int32_t domain_min = 0;  ///< governance and permissions cover domains [domain_min, domain_max]
    std::int32_t domain_max = 0;
    std::string organisation = "i2a";  ///< the O= of every subject
    int days = 3650;                   ///< certificate and permissions validity
    std::string openssl = "openssl";   ///< the binary (looked up on PATH)
};

/// The subject of participant `name` in RFC 2253 order without spaces, as the permissions
/// documents name it: "CN=<name>,O=<organisation>".
std::string subject_name(const std::string& name, const std::string& organisation);

/// One grant per agent of `scenario` (its chat routes), one for "environment" (no chat) and one
/// for "gateway" (`i2a planner`, which may serve any agent: the union of their routes). Pure.
std::vector<SecurityGrant> scenario_grants(const Scenario& scenario);

/// The governance document (unsigned XML). Pure.
std::string governance_xml(std::int32_t domain_min, std::int32_t domain_max);
/// The permissions document of `grant` (unsigned XML). Pure.
std::string permissions_xml(const SecurityGrant& grant, const SecurityInitOptions& options);

/// Writes the CAs, every grant's certificate, key and signed permissions, and the signed
/// governance into `options.dir`, running `options.openssl`. Returns the section with absolute
/// paths (file and line empty). Throws i2a::Error naming the openssl command and its output when
/// it fails, i2a::ConfigError for a name that cannot be a subject (only letters, digits, '_', '-',
/// '.') or a duplicate name.
mw::SecurityConfig make_security_files(const std::vector<SecurityGrant>& grants, const SecurityInitOptions& options);

/// The `security:` YAML of `config`, with paths relative to `base_dir` when they lie under it.
std::string security_yaml(const mw::SecurityConfig& config, const std::string& base_dir);

}  // namespace i2a::agent
