// This host's IPv4 interfaces, for the backends' renderings of transport.network.interfaces.
// Private to the middleware.
#pragma once

#include <string>
#include <vector>

namespace i2a::mw {

struct HostAddress {
    std::string interface;  ///< e.g. "lo"
    std::string ipv4;       ///< e.g. "127.0.0.1"
};

/// Every IPv4 address of this host with its interface (empty when getifaddrs fails).
std::vector<HostAddress> host_addresses();

struct ResolvedInterfaces {
    std::vector<std::string> addresses;  ///< IPv4 addresses, in the entries' order, without repeats
    std::string problem;                 ///< empty, or why the first unknown entry is refused
};

/// Interface names or IPv4 addresses of this host (transport.network.interfaces) as addresses.
/// An entry the host lacks gives `problem`, which names it and lists what the host has.
ResolvedInterfaces resolve_interfaces(const std::vector<std::string>& entries);

}  // namespace i2a::mw
