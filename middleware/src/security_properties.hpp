// DDS Security as the participant properties both vendors read (private to the backends).
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "i2a/core/error.hpp"
#include "i2a/middleware/security.hpp"
#include "i2a/middleware/transport.hpp"

namespace i2a::mw {

/// The `dds.sec.*` file properties of `s` (identity CA, certificate, key, permissions CA,
/// governance, permissions) as `file://` URIs, under the standard names of the DDS Security
/// specification that both Fast DDS and Cyclone DDS read. Empty when security is off. The plugin
/// selection differs per vendor and is added by each backend.
std::vector<std::pair<std::string, std::string>> security_file_properties(const ParticipantSecurity& s);

/// The text added to a refused writer or reader creation on a secured participant: which
/// permissions document refused what (the vendors say little or nothing themselves).
std::string security_refusal(const ParticipantSecurity& s, const EndpointSpec& spec, bool writer);

/// Whether the participant's permissions document grants the endpoint (publish for a writer,
/// subscribe for a reader) on `domain_id`: its rules in order, then its default, as the DDS
/// Security specification reads them. True when security is off or the document cannot be read
/// here (the vendor then decides). Reads the file on each call.
bool permissions_allow(const ParticipantSecurity& s, std::int32_t domain_id, const EndpointSpec& spec, bool writer);

/// `create()`, with security_refusal() added to the i2a::TransportError it throws on a secured
/// participant.
template <class Create>
auto explain_refusal(const ParticipantSecurity& s, const EndpointSpec& spec, bool writer, Create&& create)
    -> decltype(create()) {
    try {
        return create();
    } catch (const TransportError& e) {
        if (!s.enabled()) throw;
        throw TransportError(std::string(e.what()) + "; " + security_refusal(s, spec, writer));
    }
}

}  // namespace i2a::mw
