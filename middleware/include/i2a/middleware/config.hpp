// i2a — transport configuration: vendor, domain, network, QoS profiles. Loaded from the scenario YAML.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "i2a/middleware/qos.hpp"
#include "i2a/middleware/security.hpp"

namespace i2a::mw {

/// The small network section rendered into both vendors' configuration, so that a loopback-only
/// host, a unicast-only network and 30+ participants work without hand-written vendor XML.
struct NetworkConfig {
    /// Interface names ("lo", "eth0") or IPv4 addresses to use; empty = the vendor's choice.
    std::vector<std::string> interfaces;
    /// false = unicast only: discovery goes to `initial_peers` (and loopback when no peer is given).
    bool multicast = true;
    /// Unicast discovery peers (IPv4 addresses or host names). Added to multicast discovery when
    /// multicast is on.
    std::vector<std::string> initial_peers;
    /// Highest participant index probed on each unicast peer (participants per host per domain).
    std::int32_t max_participant_index = 32;
    /// Fast DDS only: its shared-memory transport between participants of one host, beside UDP.
    /// Off by default: over it, a process that is killed and restarted with the same participant
    /// index can stay unreachable from the processes that outlived it (they keep writing into the
    /// dead process's segment). Cyclone DDS ignores it (its iceoryx transport is vendor XML's to enable).
    bool shared_memory = false;
};

/// The vendor a TransportConfig names by default: "cyclonedds" when it is compiled in, else the other
/// compiled-in one ("none" when the build has no DDS backend, which every use then reports).
std::string default_vendor();

/// What a Participant is made from.
struct TransportConfig {
    std::string vendor = default_vendor();  ///< a name from compiled_vendors()
    std::int32_t domain_id = 0;         ///< 0..232
    /// Optional vendor XML passed through for what the YAML does not cover: a Fast DDS profiles
    /// file, or a Cyclone DDS configuration file. Checked for well-formedness first.
    std::string vendor_xml_file;
    NetworkConfig network;
    std::string participant_name = "i2a";
    /// DDS Security for this participant (off by default); SecurityConfig::for_participant
    /// picks one identity of the scenario's `security:` section.
    ParticipantSecurity security;
};

inline constexpr std::int32_t max_domain_id = 232;

/// Profiles by name and the profile each topic uses.
struct QosSet {
    std::map<std::string, QosProfile> profiles;  ///< includes the six topic defaults by short name
    std::map<MessageKind, QosProfile> topics;    ///< resolved profile per topic

    /// The project defaults only.
    static QosSet defaults();
    /// The profile for a topic (the default for its kind unless overridden).
    const QosProfile& for_topic(MessageKind kind) const;
    /// A named profile; throws i2a::ConfigError listing the known names when absent.
    const QosProfile& profile(const std::string& name) const;
};

/// The transport-related part of a scenario YAML.
struct MiddlewareConfig {
    TransportConfig transport;
    QosSet qos = QosSet::defaults();
    /// The `security:` section: every identity of the scenario. `transport.security` stays off
    /// until a component picks its own (`transport.security = security.for_participant(name)`).
    SecurityConfig security;
};

/// Reads the `transport:` and `qos:` sections of a YAML file (other top-level sections are
/// ignored; they belong to other components). Relative `vendor_xml` paths are resolved against
/// the YAML file's folder, and so are the files of the `security:` section, each of which must
/// exist. Validates the domain id and every QoS field against the chosen
/// vendor's capabilities.
///
/// Throws i2a::ConfigError naming the file, line and key for malformed YAML, an unknown key,
/// a bad value, an unknown vendor (listing the compiled-in ones) or a QoS field the vendor lacks.
MiddlewareConfig load_middleware_config(const std::string& yaml_path);
/// The same, from YAML text; `name` stands in for the file name in errors.
MiddlewareConfig parse_middleware_config(const std::string& yaml_text, const std::string& name);

/// Throws i2a::ConfigError when domain_id is out of range, the vendor is unknown, or a profile
/// uses a QoS the vendor does not support. `where` prefixes the error (a file name or "--vendor").
void validate(const TransportConfig& transport, const QosSet& qos, const std::string& where);

/// Command-line overrides of a loaded configuration: a non-empty `vendor` replaces
/// `transport.vendor` and `domain_id >= 0` replaces `transport.domain_id`; the result is validated
/// again (the QoS of the file must suit the new vendor). With security on, a vendor other than the
/// file's is refused: Fast DDS 2.9 and Cyclone DDS 0.10 cannot authenticate each other reliably
/// (middleware/README.md, "Security"). Throws i2a::ConfigError naming `--vendor`
/// (listing the compiled-in vendors) or `--domain`, and `source` (the file, or empty).
void override_transport(MiddlewareConfig& config, const std::string& vendor, std::int32_t domain_id,
                        const std::string& source);

}  // namespace i2a::mw
