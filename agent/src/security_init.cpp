// The DDS Security files of a scenario: grants from the chat routes, governance and permissions
// documents, and the PKI made and signed by the openssl binary.
#include "i2a/agent/security_init.hpp"

#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>

#include "i2a/core/error.hpp"
#include "i2a/middleware/messages.hpp"
#include "i2a/planner_gateway/gateway.hpp"

extern char** environ;

namespace i2a::agent {

namespace fs = std::filesystem;

namespace {

// The i2a topics other than chat, which every participant may publish and subscribe to.
std::vector<std::string> plain_topics() {
    return {std::string(mw::message_traits<msg::Observation>::topic),
            std::string(mw::message_traits<msg::Action>::topic),
            std::string(mw::message_traits<msg::Instruction>::topic),
            std::string(mw::message_traits<msg::StopEvent>::topic),
            std::string(mw::message_traits<msg::AgentStatus>::topic)};
}

std::string chat_topic() { return std::string(mw::message_traits<msg::ChatMessage>::topic); }

void add_unique(std::vector<std::string>& to, const std::string& value) {
    if (std::find(to.begin(), to.end(), value) == to.end()) to.push_back(value);
}

// Text for an element of the generated documents: names, topics and partitions never need XML
// escapes, so one that would is refused rather than escaped.
const std::string& xml_text(const std::string& s) {
    if (s.find_first_of("<>&\"'") != std::string::npos) {
        throw ConfigError("", 0, "security",
                          "'" + s + "' cannot go into a permissions document (it has one of < > & \" ')");
    }
    return s;
}

std::string domains_xml(std::int32_t lo, std::int32_t hi, const char* indent) {
    return std::string(indent) + "<domains><id_range><min>" + std::to_string(lo) + "</min><max>" + std::to_string(hi) +
           "</max></id_range></domains>\n";
}

std::string topics_xml(const std::vector<std::string>& topics) {
    std::string out = "<topics>";
    for (const std::string& t : topics) out += "<topic>" + xml_text(t) + "</topic>";
    return out + "</topics>";
}

std::string partitions_xml(const std::vector<std::string>& partitions) {
    std::string out = "<partitions>";
    for (const std::string& p : partitions) out += "<partition>" + xml_text(p) + "</partition>";
    return out + "</partitions>";
}

// "2026-12-17T20:00:00" (UTC) for `t`.
std::string iso_time(std::chrono::system_clock::time_point t) {
    const std::time_t tt = std::chrono::system_clock::to_time_t(t);
    std::tm tm{};
    gmtime_r(&tt, &tm);
    char buf[32];
    std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
    return buf;
}

bool subject_safe(const std::string& text) {
    return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-' || c == '.';
    });
}

void check_name(const std::string& name) {
    if (!subject_safe(name)) {
        throw ConfigError("", 0, "security.participants." + name,
                          "'" + name + "' cannot be a certificate subject: use letters, digits, '_', '-' and '.'");
    }
    if (name == "identity_ca" || name == "permissions_ca" || name == "governance") {
        throw ConfigError("", 0, "security.participants." + name,
                          "'" + name + "' is the name of a CA or document file");
    }
}

void write_file(const fs::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
    if (!out) throw Error("cannot write " + path.string() + ": " + std::strerror(errno));
}

// Runs `args` (args[0] looked up on PATH) and throws with its output when it fails.
void run(const std::vector<std::string>& args) {
    std::string command;
    for (const std::string& a : args) command += (command.empty() ? "" : " ") + a;
    int pipe_fds[2];
    if (pipe(pipe_fds) != 0) throw Error("cannot run " + command + ": pipe: " + std::strerror(errno));
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
    posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    pid_t pid = 0;
    const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(pipe_fds[1]);
    if (rc != 0) {
        close(pipe_fds[0]);
        throw Error("cannot run " + command + ": " + std::strerror(rc) + " (is openssl installed?)");
    }
    std::string output;
    char buf[4096];
    for (ssize_t n; (n = read(pipe_fds[0], buf, sizeof buf)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        output.append(buf, static_cast<std::size_t>(n));
    }
    close(pipe_fds[0]);
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        throw Error("'" + command + "' failed (status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                    "): " + output);
    }
}

// The extensions both vendors accept (a CA, and leaf certificates that sign and agree keys). The
// CAs carry digitalSignature too: the permissions CA signs the S/MIME documents itself, and
// OpenSSL's S/MIME verification refuses a signer without it ("unsuitable certificate purpose").
constexpr const char* openssl_config = R"([req]
distinguished_name = dn
[dn]
[ca]
basicConstraints = critical,CA:TRUE
keyUsage = critical,keyCertSign,cRLSign,digitalSignature
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid:always
[leaf]
basicConstraints = CA:FALSE
keyUsage = critical,digitalSignature,keyAgreement
subjectKeyIdentifier = hash
authorityKeyIdentifier = keyid,issuer
)";

struct Pki {
    const SecurityInitOptions& options;
    fs::path dir;
    fs::path config;

    void key(const fs::path& out) const {
        run({options.openssl, "ecparam", "-name", "prime256v1", "-genkey", "-noout", "-out", out.string()});
        ::chmod(out.c_str(), S_IRUSR | S_IWUSR);
    }

    // "/O=i2a/CN=name": openssl's order, which prints as CN=name,O=i2a in RFC 2253.
    std::string subj(const std::string& cn) const { return "/O=" + options.organisation + "/CN=" + cn; }

    void ca(const std::string& name) const {
        key(dir / (name + ".key"));
        run({options.openssl, "req", "-new", "-x509", "-config", config.string(), "-extensions", "ca", "-sha256",
             "-days", std::to_string(options.days), "-key", (dir / (name + ".key")).string(), "-subj", subj(name),
             "-out", (dir / (name + ".pem")).string()});
    }

    void leaf(const std::string& name, int serial) const {
        const fs::path k = dir / (name + ".key"), csr = dir / (name + ".csr"), pem = dir / (name + ".pem");
        key(k);
        run({options.openssl, "req", "-new", "-config", config.string(), "-key", k.string(), "-subj", subj(name),
             "-out", csr.string()});
        run({options.openssl,
             "x509",
             "-req",
             "-in",
             csr.string(),
             "-CA",
             (dir / "identity_ca.pem").string(),
             "-CAkey",
             (dir / "identity_ca.key").string(),
             "-set_serial",
             std::to_string(serial),
             "-sha256",
             "-days",
             std::to_string(options.days),
             "-extfile",
             config.string(),
             "-extensions",
             "leaf",
             "-out",
             pem.string()});
        fs::remove(csr);
    }

    // S/MIME with the text header, signed by the permissions CA (what both vendors accept).
    void sign(const std::string& xml, const std::string& name) const {
        const fs::path in = dir / (name + ".xml");
        write_file(in, xml);
        run({options.openssl, "smime", "-sign", "-text", "-in", in.string(), "-out", (dir / (name + ".p7s")).string(),
             "-signer", (dir / "permissions_ca.pem").string(), "-inkey", (dir / "permissions_ca.key").string()});
    }
};

}  // namespace

std::string subject_name(const std::string& name, const std::string& organisation) {
    return "CN=" + name + ",O=" + organisation;
}

std::vector<SecurityGrant> scenario_grants(const Scenario& s) {
    std::vector<SecurityGrant> out;
    const std::vector<std::string> ids = s.agent_ids();
    SecurityGrant gateway{"gateway", {}, {}, {}};
    for (const ScenarioAgent& a : s.agents) {
        const planner::ChatRoutes routes = planner::chat_routes(a.gateway.chat, ids, a.id);
        SecurityGrant g{a.id, {}, {}, {}};
        if (routes.enabled) {
            for (const auto& [to, partition] : routes.write_partitions) add_unique(g.chat_write_partitions, partition);
            g.chat_read_partitions = routes.read_partitions;
        }
        for (const std::string& p : g.chat_write_partitions) add_unique(gateway.chat_write_partitions, p);
        for (const std::string& p : g.chat_read_partitions) add_unique(gateway.chat_read_partitions, p);
        out.push_back(std::move(g));
    }
    out.push_back(SecurityGrant{"environment", {}, {}, {}});
    out.push_back(std::move(gateway));
    return out;
}

std::string governance_xml(std::int32_t lo, std::int32_t hi) {
    return std::string(
               "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
               "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
               "omg_shared_ca_governance.xsd\">\n"
               "  <domain_access_rules>\n"
               "    <domain_rule>\n") +
           domains_xml(lo, hi, "      ") +
           "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
           "      <enable_join_access_control>true</enable_join_access_control>\n"
           "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
           "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
           "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
           "      <topic_access_rules>\n"
           "        <topic_rule>\n"
           "          <topic_expression>*</topic_expression>\n"
           "          <enable_discovery_protection>true</enable_discovery_protection>\n"
           "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
           "          <enable_read_access_control>true</enable_read_access_control>\n"
           "          <enable_write_access_control>true</enable_write_access_control>\n"
           "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
           "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
           "        </topic_rule>\n"
           "      </topic_access_rules>\n"
           "    </domain_rule>\n"
           "  </domain_access_rules>\n"
           "</dds>\n";
}

std::string permissions_xml(const SecurityGrant& g, const SecurityInitOptions& o) {
    const auto now = std::chrono::system_clock::now();
    std::vector<std::string> granted = plain_topics();
    for (const std::string& t : g.extra_topics) add_unique(granted, t);
    const std::string topics = topics_xml(granted);
    const std::string any_partition = partitions_xml({"*"});
    // The plain topics in the default partition and in any named one (a rule without partitions
    // covers the default partition only).
    std::string publish =
        "        <publish>" + topics + "</publish>\n        <publish>" + topics + any_partition + "</publish>\n";
    std::string subscribe = "        <subscribe>" + topics + "</subscribe>\n        <subscribe>" + topics +
                            any_partition + "</subscribe>\n";
    if (!g.chat_write_partitions.empty()) {
        publish +=
            "        <publish>" + topics_xml({chat_topic()}) + partitions_xml(g.chat_write_partitions) + "</publish>\n";
    }
    if (!g.chat_read_partitions.empty()) {
        subscribe += "        <subscribe>" + topics_xml({chat_topic()}) + partitions_xml(g.chat_read_partitions) +
                     "</subscribe>\n";
    }
    return std::string(
               "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
               "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
               "omg_shared_ca_permissions.xsd\">\n"
               "  <permissions>\n"
               "    <grant name=\"") +
           xml_text(g.name) + "\">\n      <subject_name>" + xml_text(subject_name(g.name, o.organisation)) +
           "</subject_name>\n      <validity><not_before>" + iso_time(now - std::chrono::hours(24)) +
           "</not_before><not_after>" + iso_time(now + std::chrono::hours(24) * o.days) +
           "</not_after></validity>\n      <allow_rule>\n" + domains_xml(o.domain_min, o.domain_max, "        ") +
           publish + subscribe +
           "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
}

mw::SecurityConfig make_security_files(const std::vector<SecurityGrant>& grants, const SecurityInitOptions& o) {
    std::set<std::string> names;
    for (const SecurityGrant& g : grants) {
        check_name(g.name);
        if (!names.insert(g.name).second) {
            throw ConfigError("", 0, "security.participants." + g.name,
                              "two participants are named '" + g.name +
                                  "' (an agent id may not be 'environment' "
                                  "or 'gateway' in a secured scenario)");
        }
    }
    if (!subject_safe(o.organisation)) {
        throw ConfigError("", 0, "--organisation",
                          "'" + o.organisation +
                              "' cannot be part of a certificate subject: "
                              "use letters, digits, '_', '-' and '.'");
    }
    if (o.domain_min < 0 || o.domain_max < o.domain_min || o.domain_max > 232) {
        throw ConfigError("", 0, "--domains", "the domain range must lie in [0, 232]");
    }
    const fs::path dir = fs::absolute(o.dir).lexically_normal();
    fs::create_directories(dir);
    Pki pki{o, dir, dir / "openssl.cnf"};
    write_file(pki.config, openssl_config);
    pki.ca("identity_ca");
    pki.ca("permissions_ca");
    pki.sign(governance_xml(o.domain_min, o.domain_max), "governance");

    mw::SecurityConfig out;
    out.identity_ca = (dir / "identity_ca.pem").string();
    out.permissions_ca = (dir / "permissions_ca.pem").string();
    out.governance = (dir / "governance.p7s").string();
    int serial = 1;
    for (const SecurityGrant& g : grants) {
        pki.leaf(g.name, serial++);
        pki.sign(permissions_xml(g, o), g.name + ".permissions");
        mw::SecurityConfig::Identity id;
        id.certificate = (dir / (g.name + ".pem")).string();
        id.private_key = (dir / (g.name + ".key")).string();
        id.permissions = (dir / (g.name + ".permissions.p7s")).string();
        out.participants.emplace(g.name, std::move(id));
    }
    fs::remove(pki.config);
    return out;
}

std::string security_yaml(const mw::SecurityConfig& c, const std::string& base_dir) {
    const fs::path base = fs::absolute(base_dir).lexically_normal();
    auto rel = [&](const std::string& p) {
        const fs::path r = fs::path(p).lexically_relative(base);
        return (r.empty() || *r.begin() == "..") ? p : r.string();
    };
    std::string y = "security:\n";
    y += "  identity_ca: " + rel(c.identity_ca) + "\n";
    y += "  permissions_ca: " + rel(c.permissions_ca) + "\n";
    y += "  governance: " + rel(c.governance) + "\n";
    y += "  participants:\n";
    for (const auto& [name, id] : c.participants) {
        y += "    " + name + ":\n";
        y += "      certificate: " + rel(id.certificate) + "\n";
        y += "      private_key: " + rel(id.private_key) + "\n";
        y += "      permissions: " + rel(id.permissions) + "\n";
    }
    return y;
}

}  // namespace i2a::agent
