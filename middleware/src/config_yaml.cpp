// The middleware's YAML: the `transport:` and `qos:` sections of a scenario file.
#include <filesystem>

#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "i2a/middleware/config.hpp"
#include "security_yaml.hpp"
#include "yaml_node.hpp"

namespace i2a::mw {

namespace {

constexpr MessageKind all_kinds[] = {MessageKind::Observation, MessageKind::Action, MessageKind::Instruction,
                                     MessageKind::StopEvent,   MessageKind::Chat,   MessageKind::Status};

std::optional<MessageKind> kind_by_short_name(const std::string& name) {
    for (MessageKind k : all_kinds) {
        if (short_name(k) == name) return k;
    }
    return std::nullopt;
}

// Applies the fields present in `node` on top of `q`.
void apply_fields(const yaml::Node& node, QosProfile& q) {
    if (node.has("reliability")) {
        q.reliability = node["reliability"].as_choice({"best_effort", "reliable"}) == 0 ? Reliability::BestEffort
                                                                                        : Reliability::Reliable;
    }
    if (node.has("durability")) {
        q.durability = static_cast<Durability>(
            node["durability"].as_choice({"volatile", "transient_local", "transient", "persistent"}));
    }
    if (node.has("history")) {
        q.history = node["history"].as_choice({"keep_last", "keep_all"}) == 0 ? HistoryKind::KeepLast
                                                                             : HistoryKind::KeepAll;
    }
    if (node.has("depth")) q.depth = static_cast<std::int32_t>(node["depth"].as_int(1, 1 << 20));
    if (node.has("deadline")) q.deadline = node["deadline"].as_duration();
    if (node.has("lifespan")) q.lifespan = node["lifespan"].as_duration();
    if (node.has("liveliness")) {
        q.liveliness = static_cast<LivelinessKind>(
            node["liveliness"].as_choice({"automatic", "manual_by_participant", "manual_by_topic"}));
    }
    if (node.has("lease")) q.lease = node["lease"].as_duration();
    if (node.has("partitions")) q.partitions = node["partitions"].as_string_list();
    if (node.has("max_sample_bytes")) {
        q.max_sample_bytes = node["max_sample_bytes"].as_bytes();
        if (q.max_sample_bytes == 0) node["max_sample_bytes"].fail("must be greater than 0");
    }
}

#define I2A_QOS_FIELDS \
    "reliability", "durability", "history", "depth", "deadline", "lifespan", "liveliness", "lease", "partitions", \
        "max_sample_bytes"

void check_against_vendor(const yaml::Node& where, const QosProfile& q, QosCheck check) {
    if (const auto problem = check(q)) where.fail(*problem);
}

TransportConfig parse_transport(const yaml::Node& t) {
    TransportConfig out;
    if (!t.defined()) return out;
    t.expect_keys({"vendor", "domain", "vendor_xml", "participant_name", "network"});
    if (t.has("vendor")) out.vendor = t["vendor"].as_string();
    if (t.has("domain")) out.domain_id = static_cast<std::int32_t>(t["domain"].as_int(0, max_domain_id));
    if (t.has("participant_name")) out.participant_name = t["participant_name"].as_string();
    if (t.has("vendor_xml")) {
        std::filesystem::path p(t["vendor_xml"].as_string());
        if (p.is_relative()) p = std::filesystem::path(t.file()).parent_path() / p;
        out.vendor_xml_file = p.lexically_normal().string();
    }
    if (t.has("network")) {
        const yaml::Node n = t["network"];
        n.expect_keys({"interfaces", "multicast", "initial_peers", "max_participant_index", "shared_memory"});
        if (n.has("interfaces")) out.network.interfaces = n["interfaces"].as_string_list();
        if (n.has("multicast")) out.network.multicast = n["multicast"].as_bool();
        if (n.has("shared_memory")) out.network.shared_memory = n["shared_memory"].as_bool();
        if (n.has("initial_peers")) out.network.initial_peers = n["initial_peers"].as_string_list();
        if (n.has("max_participant_index")) {
            out.network.max_participant_index = static_cast<std::int32_t>(n["max_participant_index"].as_int(1, 120));
        }
    }
    if (!has_vendor(out.vendor)) {
        try {
            (void)qos_check_for(out.vendor, "transport.vendor");
        } catch (const ConfigError& e) {
            // Re-throw with the file and line of the offending key.
            t["vendor"].fail(std::string(e.what()).substr(std::string("'transport.vendor': ").size()));
        }
    }
    return out;
}

QosSet parse_qos(const yaml::Node& q, QosCheck check) {
    QosSet set = QosSet::defaults();
    if (!q.defined()) return set;
    q.expect_keys({"profiles", "topics"});
    if (q.has("profiles")) {
        for (const auto& [name, node] : q["profiles"].entries()) {
            node.expect_keys({"base", I2A_QOS_FIELDS});
            QosProfile p;
            if (node.has("base")) {
                const std::string base = node["base"].as_string();
                if (!set.profiles.count(base)) node["base"].fail("unknown base profile '" + base + "'");
                p = set.profiles.at(base);
            }
            apply_fields(node, p);
            p.name = name;
            check_against_vendor(node, p, check);
            set.profiles[name] = p;
        }
    }
    if (q.has("topics")) {
        for (const auto& [topic, node] : q["topics"].entries()) {
            const auto kind = kind_by_short_name(topic);
            if (!kind) {
                throw ConfigError(node.file(), node.line(), node.path(),
                                  "unknown topic (expected one of: observation, action, instruction, stop_event, "
                                  "chat, status)");
            }
            QosProfile p;
            if (node.is_scalar()) {
                const std::string name = node.as_string();
                if (!set.profiles.count(name)) node.fail("unknown QoS profile '" + name + "'");
                p = set.profiles.at(name);
            } else {
                node.expect_keys({"profile", I2A_QOS_FIELDS});
                if (node.has("profile")) {
                    const std::string name = node["profile"].as_string();
                    if (!set.profiles.count(name)) node["profile"].fail("unknown QoS profile '" + name + "'");
                    p = set.profiles.at(name);
                } else {
                    p = default_qos(*kind);
                }
                apply_fields(node, p);
                p.name = topic;
            }
            check_against_vendor(node, p, check);
            set.topics[*kind] = p;
        }
    }
    return set;
}

MiddlewareConfig parse_root(const yaml::Node& root) {
    MiddlewareConfig out;
    if (!root.defined()) return out;
    root.expect_scenario_sections();
    out.transport = parse_transport(root["transport"]);
    out.qos = parse_qos(root["qos"], qos_check_for(out.transport.vendor));
    out.security = parse_security(root["security"]);
    return out;
}

}  // namespace

QosSet QosSet::defaults() {
    QosSet set;
    set.profiles["default"] = QosProfile{};
    for (MessageKind k : all_kinds) {
        QosProfile p = default_qos(k);
        set.profiles[p.name] = p;
        set.topics[k] = p;
    }
    return set;
}

const QosProfile& QosSet::for_topic(MessageKind kind) const {
    const auto it = topics.find(kind);
    if (it != topics.end()) return it->second;
    return profile(std::string(short_name(kind)));
}

const QosProfile& QosSet::profile(const std::string& name) const {
    const auto it = profiles.find(name);
    if (it != profiles.end()) return it->second;
    std::string known;
    for (const auto& [n, p] : profiles) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError("", 0, "qos.profiles", "unknown QoS profile '" + name + "' (known: " + known + ")");
}

MiddlewareConfig load_middleware_config(const std::string& yaml_path) {
    return parse_root(yaml::Node::load_file(yaml_path));
}

MiddlewareConfig parse_middleware_config(const std::string& yaml_text, const std::string& name) {
    return parse_root(yaml::Node::load_string(yaml_text, name));
}

void validate(const TransportConfig& transport, const QosSet& qos, const std::string& where) {
    const QosCheck check = qos_check_for(transport.vendor, where.empty() ? "transport.vendor" : where);
    if (transport.domain_id < 0 || transport.domain_id > max_domain_id) {
        throw ConfigError(where, 0, "transport.domain",
                          "domain id " + std::to_string(transport.domain_id) + " is out of range [0, " +
                              std::to_string(max_domain_id) + "]");
    }
    for (const auto& [name, p] : qos.profiles) {
        if (const auto problem = check(p)) throw ConfigError(where, 0, "qos.profiles." + name, *problem);
    }
    for (const auto& [kind, p] : qos.topics) {
        if (const auto problem = check(p)) {
            throw ConfigError(where, 0, "qos.topics." + std::string(short_name(kind)), *problem);
        }
    }
}

void override_transport(MiddlewareConfig& config, const std::string& vendor, std::int32_t domain_id,
                        const std::string& source) {
    if (!vendor.empty()) {
        (void)qos_check_for(vendor, "--vendor");  // throws, listing the compiled-in vendors
        if (config.security.enabled() && vendor != config.transport.vendor) {
            throw ConfigError(source, 0, "--vendor", mixed_vendor_refusal(config.transport.vendor, vendor));
        }
        config.transport.vendor = vendor;
    }
    if (domain_id > max_domain_id) {
        throw ConfigError(source, 0, "--domain",
                          "domain id " + std::to_string(domain_id) + " is out of range [0, " +
                              std::to_string(max_domain_id) + "]");
    }
    if (domain_id >= 0) config.transport.domain_id = domain_id;
    validate(config.transport, config.qos, source.empty() ? "--vendor" : source);
}

}  // namespace i2a::mw
