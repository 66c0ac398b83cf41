// Cyclone DDS backend — QosProfile onto Cyclone QoS, field by field.
#pragma once

#include <optional>
#include <string>

#include "cyclone.hpp"
#include "i2a/middleware/qos.hpp"

namespace i2a::mw::cyclonedds {

/// A message naming the field and the vendor when `qos` asks for what Cyclone cannot do
/// (transient or persistent durability: no durability service; a max_sample_bytes beyond 32 bits)
/// or gives a non-positive duration; nullopt when it is fine. Pure; thread-safe.
std::optional<std::string> check_qos(const QosProfile& qos);

enum class EndpointRole { Writer, Reader };

/// The writer or reader QoS of `profile`: every policy the profile names is set explicitly (the
/// vendors' defaults differ), including the durability service Cyclone replays transient-local
/// history from. Throws i2a::TransportError when Cyclone cannot allocate the QoS.
Qos make_endpoint_qos(const QosProfile& profile, EndpointRole role);

/// The publisher or subscriber QoS of `profile`: its partitions (none = the default partition).
Qos make_group_qos(const QosProfile& profile);

}  // namespace i2a::mw::cyclonedds
