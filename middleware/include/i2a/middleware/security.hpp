// i2a — DDS Security: the scenario's `security:` section and one participant's identity in it.
//
//   security:
//     identity_ca: pki/identity_ca.pem          # signs every participant's certificate
//     permissions_ca: pki/permissions_ca.pem    # signs the governance and permissions documents
//     governance: pki/governance.p7s
//     participants:                             # one identity per participant name
//       environment: {certificate: pki/environment.pem, private_key: pki/environment.key,
//                     permissions: pki/environment.permissions.p7s}
//       gateway: {...}                          # `i2a planner` (remote planner gateways)
//       chef_0: {...}                           # each agent, by id
//
// Both vendors run their builtin plugins (PKI-DH, Access-Permissions, AES-GCM-GMAC) from these
// files. `i2a security init` writes a consistent set (agent/README.md).
#pragma once

#include <map>
#include <string>

namespace i2a::mw {

/// The files one participant authenticates with and is checked against: absolute paths, all empty
/// when security is off.
struct ParticipantSecurity {
    std::string name;            ///< the entry of `security.participants` it came from
    std::string identity_ca;     ///< PEM certificate of the identity CA
    std::string permissions_ca;  ///< PEM certificate of the permissions CA
    std::string governance;      ///< S/MIME-signed governance document
    std::string certificate;     ///< PEM certificate of this participant, signed by the identity CA
    std::string private_key;     ///< PEM private key of that certificate
    std::string permissions;     ///< S/MIME-signed permissions document of this participant

    bool enabled() const noexcept { return !identity_ca.empty(); }
};

/// The `security:` section of a scenario. Empty (disabled) when the section is absent.
struct SecurityConfig {
    struct Identity {
        std::string certificate;
        std::string private_key;
        std::string permissions;
        int line = 0;  ///< of its entry in the file
    };

    std::string file;  ///< the scenario it came from
    int line = 0;      ///< of the `security:` key
    std::string identity_ca;
    std::string permissions_ca;
    std::string governance;
    std::map<std::string, Identity> participants;  ///< by participant name (agent id, environment, gateway)

    bool enabled() const noexcept { return !identity_ca.empty(); }

    /// The files of participant `name`. Disabled (all empty) when security is off. Throws
    /// i2a::ConfigError naming the file, the line and `security.participants.<name>` when security
    /// is on and the section has no such entry (listing the names it has).
    ParticipantSecurity for_participant(const std::string& name) const;
};

/// Why a secured scenario cannot put participants of `vendor` and `other` side by side (empty when
/// they are the same vendor): Fast DDS 2.9 and Cyclone DDS 0.10 authenticate each other only when
/// the Cyclone participant starts the handshake, which the GUIDs (hashes of the certificate
/// subjects) decide, not the configuration.
std::string mixed_vendor_refusal(const std::string& vendor, const std::string& other);

/// `file:///absolute/path`, the form of a file location both vendors accept.
std::string file_uri(const std::string& absolute_path);

}  // namespace i2a::mw
