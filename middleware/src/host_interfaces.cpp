#include "host_interfaces.hpp"

#include <arpa/inet.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>

namespace i2a::mw {

std::vector<HostAddress> host_addresses() {
    std::vector<HostAddress> out;
    ifaddrs* list = nullptr;
    if (getifaddrs(&list) != 0) return out;
    for (const ifaddrs* it = list; it != nullptr; it = it->ifa_next) {
        if (it->ifa_addr == nullptr || it->ifa_addr->sa_family != AF_INET) continue;
        char text[INET_ADDRSTRLEN] = {};
        const auto* addr = reinterpret_cast<const sockaddr_in*>(it->ifa_addr);
        if (inet_ntop(AF_INET, &addr->sin_addr, text, sizeof(text)) != nullptr) out.push_back({it->ifa_name, text});
    }
    freeifaddrs(list);
    return out;
}

ResolvedInterfaces resolve_interfaces(const std::vector<std::string>& entries) {
    const std::vector<HostAddress> host = host_addresses();
    ResolvedInterfaces out;
    for (const std::string& entry : entries) {
        bool found = false;
        for (const HostAddress& h : host) {
            if (h.interface != entry && h.ipv4 != entry) continue;
            if (std::find(out.addresses.begin(), out.addresses.end(), h.ipv4) == out.addresses.end()) {
                out.addresses.push_back(h.ipv4);
            }
            found = true;
        }
        if (!found) {
            std::string have;
            for (const HostAddress& h : host) have += (have.empty() ? "" : ", ") + h.interface + " " + h.ipv4;
            out.problem = "'" + entry + "' is neither an IPv4 interface nor an address of this host (it has: " + have + ")";
            return out;
        }
    }
    return out;
}

}  // namespace i2a::mw
