// Cyclone DDS backend — the YAML network section rendered as Cyclone configuration.
#pragma once

#include <string>

#include "i2a/middleware/config.hpp"

namespace i2a::mw::cyclonedds {

/// A Cyclone XML fragment (<CycloneDDS><Domain id="any">...) for `network`:
/// - interfaces: one <NetworkInterface> each, by address when the entry is an IPv4 address,
///   by name otherwise;
/// - multicast off: AllowMulticast false, and 127.0.0.1 as the only peer when none is given;
/// - initial peers: <Peers>, with ParticipantIndex auto so that peers can be probed at known ports;
/// - max participant index: MaxAutoParticipantIndex (Cyclone's default, 9, finds only 10
///   participants per host by unicast).
/// Throws i2a::ConfigError naming the key for an empty entry or an index outside [0, 120].
/// Pure; thread-safe.
std::string render_network_xml(const NetworkConfig& network);

/// The configuration string given to dds_create_domain, as comma-separated sources that Cyclone
/// reads in order: `environment_uri` (the value of CYCLONEDDS_URI, may be empty), then
/// `network_xml`, then `vendor_xml_file` (may be empty). For a setting that takes one value the
/// last source that sets it wins, so the vendor file overrides the YAML, which overrides the
/// environment; list settings (peers, interfaces) accumulate over all sources.
/// Throws i2a::ConfigError when the file name contains a comma (Cyclone splits sources on commas).
std::string compose_domain_config(const std::string& environment_uri, const std::string& network_xml,
                                  const std::string& vendor_xml_file);

}  // namespace i2a::mw::cyclonedds
