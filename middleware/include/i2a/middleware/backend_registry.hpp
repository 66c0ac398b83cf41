// i2a — the compiled-in DDS backends, chosen by name at run time.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "i2a/middleware/transport.hpp"

namespace i2a::mw {

/// Names of the backends compiled into this build, e.g. {"cyclonedds", "fastdds"}.
std::vector<std::string> compiled_vendors();

/// Whether `vendor` is compiled in.
bool has_vendor(const std::string& vendor);

/// The backend's QoS capability check. Throws i2a::ConfigError listing the compiled-in vendors
/// when `vendor` is unknown (`where` names the file or flag it came from).
QosCheck qos_check_for(const std::string& vendor, const std::string& where = "transport.vendor");

/// Creates a participant of `config.vendor`. Throws i2a::ConfigError for an unknown vendor
/// (listing the compiled-in ones) or an out-of-range domain, i2a::TransportError when the vendor
/// refuses.
std::unique_ptr<ParticipantBackend> create_participant_backend(const TransportConfig& config);

/// Wraps a participant the application created with `vendor`'s own API (see Participant::adopt).
/// Throws i2a::ConfigError for an unknown vendor or a zero handle, i2a::TransportError when the
/// vendor says it is not a participant.
std::unique_ptr<ParticipantBackend> adopt_participant_backend(const std::string& vendor, std::intptr_t native);

}  // namespace i2a::mw
