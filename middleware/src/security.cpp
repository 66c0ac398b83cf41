// The `security:` section of a scenario, and picking one participant's identity from it.
#include <fnmatch.h>
#include <tinyxml2.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "i2a/core/error.hpp"
#include "i2a/middleware/config.hpp"
#include "security_properties.hpp"
#include "security_yaml.hpp"

namespace i2a::mw {

namespace {

// An existing file named by `node`, as an absolute path (relative to the scenario's folder).
std::string existing_file(const yaml::Node& node) {
    std::filesystem::path p(node.as_string());
    if (p.is_relative()) p = std::filesystem::absolute(std::filesystem::path(node.file()).parent_path() / p);
    p = p.lexically_normal();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) node.fail("no such file: " + p.string());
    return p.string();
}

}  // namespace

SecurityConfig parse_security(const yaml::Node& s) {
    SecurityConfig out;
    if (!s.defined()) return out;
    s.expect_keys({"identity_ca", "permissions_ca", "governance", "participants"});
    out.file = s.file();
    out.line = s.line();
    for (const char* key : {"identity_ca", "permissions_ca", "governance", "participants"}) {
        if (!s.has(key))
            s.fail(std::string("missing '") + key +
                   "' (security needs all of identity_ca, "
                   "permissions_ca, governance and participants)");
    }
    out.identity_ca = existing_file(s["identity_ca"]);
    out.permissions_ca = existing_file(s["permissions_ca"]);
    out.governance = existing_file(s["governance"]);
    const auto entries = s["participants"].entries();
    if (entries.empty()) s["participants"].fail("needs at least one participant");
    for (const auto& [name, node] : entries) {
        node.expect_keys({"certificate", "private_key", "permissions"});
        for (const char* key : {"certificate", "private_key", "permissions"}) {
            if (!node.has(key)) node.fail(std::string("missing '") + key + "'");
        }
        SecurityConfig::Identity id;
        id.certificate = existing_file(node["certificate"]);
        id.private_key = existing_file(node["private_key"]);
        id.permissions = existing_file(node["permissions"]);
        id.line = node.line();
        out.participants.emplace(name, std::move(id));
    }
    return out;
}

ParticipantSecurity SecurityConfig::for_participant(const std::string& name) const {
    ParticipantSecurity p;
    if (!enabled()) return p;
    const auto it = participants.find(name);
    if (it == participants.end()) {
        std::string names;
        for (const auto& [n, id] : participants) names += (names.empty() ? "" : ", ") + n;
        throw ConfigError(file, line, "security.participants." + name,
                          "no identity for participant '" + name + "' (the section has: " + names +
                              "); `i2a security init` makes one for every agent, the environment and the gateway");
    }
    p.name = name;
    p.identity_ca = identity_ca;
    p.permissions_ca = permissions_ca;
    p.governance = governance;
    p.certificate = it->second.certificate;
    p.private_key = it->second.private_key;
    p.permissions = it->second.permissions;
    return p;
}

std::string mixed_vendor_refusal(const std::string& vendor, const std::string& other) {
    if (vendor == other) return "";
    return "DDS Security is on and this puts a " + other + " participant next to the scenario's " + vendor +
           " ones: Fast DDS 2.9 and Cyclone DDS 0.10 complete the authentication handshake only when the Cyclone "
           "participant starts it, and which one starts is decided by the GUIDs (hashes of the certificate "
           "subjects), not by any setting, so a mixed secured scenario would authenticate some pairs and silently "
           "not others; run every participant of a secured scenario on one vendor (transport.vendor)";
}

std::string file_uri(const std::string& absolute_path) { return "file://" + absolute_path; }

std::vector<std::pair<std::string, std::string>> security_file_properties(const ParticipantSecurity& s) {
    if (!s.enabled()) return {};
    return {{"dds.sec.auth.identity_ca", file_uri(s.identity_ca)},
            {"dds.sec.auth.identity_certificate", file_uri(s.certificate)},
            {"dds.sec.auth.private_key", file_uri(s.private_key)},
            {"dds.sec.access.permissions_ca", file_uri(s.permissions_ca)},
            {"dds.sec.access.governance", file_uri(s.governance)},
            {"dds.sec.access.permissions", file_uri(s.permissions)}};
}

namespace {

bool named(const tinyxml2::XMLElement* e, const char* name) { return std::strcmp(e->Name(), name) == 0; }

bool matches_any(const tinyxml2::XMLElement* list, const char* item_name, const std::string& value) {
    for (auto* e = list->FirstChildElement(item_name); e != nullptr; e = e->NextSiblingElement(item_name)) {
        const char* pattern = e->GetText();
        if (pattern != nullptr && fnmatch(pattern, value.c_str(), 0) == 0) return true;
    }
    return false;
}

// Whether one <publish>/<subscribe> criteria covers the topic and every partition (a criteria
// without <partitions> covers the default partition only).
bool covers(const tinyxml2::XMLElement* criteria, const std::string& topic,
            const std::vector<std::string>& partitions) {
    const auto* topics = criteria->FirstChildElement("topics");
    if (topics == nullptr || !matches_any(topics, "topic", topic)) return false;
    const auto* parts = criteria->FirstChildElement("partitions");
    if (partitions.empty()) return parts == nullptr || matches_any(parts, "partition", "");
    if (parts == nullptr) return false;
    for (const std::string& p : partitions) {
        if (!matches_any(parts, "partition", p)) return false;
    }
    return true;
}

}  // namespace

bool permissions_allow(const ParticipantSecurity& s, std::int32_t domain_id, const EndpointSpec& spec, bool writer) {
    if (!s.enabled()) return true;
    std::ifstream in(s.permissions, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    // The S/MIME text carries the document in clear between its headers and the signature.
    const std::size_t begin = text.find("<dds"), end = text.find("</dds>");
    if (begin == std::string::npos || end == std::string::npos) return true;  // the vendor decides
    tinyxml2::XMLDocument doc;
    if (doc.Parse(text.data() + begin, end + 6 - begin) != tinyxml2::XML_SUCCESS) return true;
    const auto* permissions = doc.RootElement() ? doc.RootElement()->FirstChildElement("permissions") : nullptr;
    if (permissions == nullptr) return true;
    const char* kind = writer ? "publish" : "subscribe";
    for (auto* grant = permissions->FirstChildElement("grant"); grant != nullptr;
         grant = grant->NextSiblingElement("grant")) {
        for (auto* rule = grant->FirstChildElement(); rule != nullptr; rule = rule->NextSiblingElement()) {
            const bool allow = named(rule, "allow_rule");
            if (!allow && !named(rule, "deny_rule")) continue;
            bool in_domain = false;
            if (const auto* domains = rule->FirstChildElement("domains")) {
                for (auto* d = domains->FirstChildElement(); d != nullptr; d = d->NextSiblingElement()) {
                    if (named(d, "id") && d->IntText(-1) == domain_id) in_domain = true;
                    if (named(d, "id_range")) {
                        const auto* lo = d->FirstChildElement("min");
                        const auto* hi = d->FirstChildElement("max");
                        const int l = lo ? lo->IntText(0) : 0, h = hi ? hi->IntText(max_domain_id) : max_domain_id;
                        if (domain_id >= l && domain_id <= h) in_domain = true;
                    }
                }
            }
            if (!in_domain) continue;
            for (auto* c = rule->FirstChildElement(kind); c != nullptr; c = c->NextSiblingElement(kind)) {
                if (covers(c, spec.topic, spec.qos.partitions)) return allow;
            }
        }
        const auto* def = grant->FirstChildElement("default");
        return def != nullptr && def->GetText() != nullptr && std::strcmp(def->GetText(), "ALLOW") == 0;
    }
    return true;
}

std::string security_refusal(const ParticipantSecurity& s, const EndpointSpec& spec, bool writer) {
    std::string partitions;
    for (const std::string& p : spec.qos.partitions) partitions += (partitions.empty() ? "" : ", ") + p;
    return std::string("refused by DDS Security: the permissions of participant '") + s.name + "' (" + s.permissions +
           ") do not grant " + (writer ? "publishing" : "subscribing") + " on '" + spec.topic + "' in " +
           (partitions.empty() ? std::string("the default partition") : "partition(s) [" + partitions + "]");
}

}  // namespace i2a::mw
