#include "network_xml.hpp"

#include <arpa/inet.h>

#include "i2a/core/error.hpp"

namespace i2a::mw::cyclonedds {

namespace {

// Cyclone maps participant index i of domain d to UDP port 7400 + 250 d + 10 + 2 i (and + 1):
// beyond 120 the ports of one domain run into the next one's.
constexpr std::int32_t max_participant_index_limit = 120;

bool is_ipv4(const std::string& s) {
    in_addr addr{};
    return inet_pton(AF_INET, s.c_str(), &addr) == 1;
}

std::string escape(const std::string& s) {
    std::string out;
    out.reserve(s.size());
    for (char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            case '\'':
                out += "&apos;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

void require_non_empty(const std::vector<std::string>& entries, const char* key) {
    for (std::size_t i = 0; i < entries.size(); ++i) {
        if (entries[i].empty()) {
            throw ConfigError("", 0, std::string("transport.network.") + key + "[" + std::to_string(i) + "]",
                              "empty entry");
        }
    }
}

}  // namespace

std::string render_network_xml(const NetworkConfig& network) {
    require_non_empty(network.interfaces, "interfaces");
    require_non_empty(network.initial_peers, "initial_peers");
    if (network.max_participant_index < 0 || network.max_participant_index > max_participant_index_limit) {
        throw ConfigError("", 0, "transport.network.max_participant_index",
                          std::to_string(network.max_participant_index) + " is outside [0, " +
                              std::to_string(max_participant_index_limit) + "]");
    }
    std::vector<std::string> peers = network.initial_peers;
    if (!network.multicast && peers.empty()) peers.emplace_back("127.0.0.1");

    std::string xml = "<CycloneDDS><Domain id=\"any\"><General>";
    if (!network.interfaces.empty()) {
        xml += "<Interfaces>";
        for (const std::string& i : network.interfaces) {
            xml += std::string("<NetworkInterface ") + (is_ipv4(i) ? "address" : "name") + "=\"" + escape(i) + "\"/>";
        }
        xml += "</Interfaces>";
    }
    xml += network.multicast ? "<AllowMulticast>default</AllowMulticast>" : "<AllowMulticast>false</AllowMulticast>";
    xml += "</General><Discovery>";
    if (!peers.empty()) xml += "<ParticipantIndex>auto</ParticipantIndex>";
    xml += "<MaxAutoParticipantIndex>" + std::to_string(network.max_participant_index) + "</MaxAutoParticipantIndex>";
    if (!peers.empty()) {
        xml += "<Peers>";
        for (const std::string& p : peers) xml += "<Peer address=\"" + escape(p) + "\"/>";
        xml += "</Peers>";
    }
    xml += "</Discovery></Domain></CycloneDDS>";
    return xml;
}

std::string compose_domain_config(const std::string& environment_uri, const std::string& network_xml,
                                  const std::string& vendor_xml_file) {
    if (vendor_xml_file.find(',') != std::string::npos) {
        throw ConfigError(vendor_xml_file, 0, "transport.vendor_xml",
                          "Cyclone DDS cannot read a configuration file whose name contains ','");
    }
    std::string config;
    if (!environment_uri.empty()) config += environment_uri + ",";
    config += network_xml;
    // "file://" keeps a name that starts with '<' from being read as XML.
    if (!vendor_xml_file.empty()) config += ",file://" + vendor_xml_file;
    return config;
}

}  // namespace i2a::mw::cyclonedds
