// DDS Security over real participants, once per vendor (I2A_TEST_VENDOR), with files made by the
// code behind `i2a security init` (and by the command itself) in a temporary folder: authenticated
// participants talk and an unauthenticated one hears nothing; a certificate of another CA is
// refused; the chat permissions of hub mode are enforced at writer creation; a secured scenario
// runs end to end through `i2a run`; a mixed-vendor secured scenario is refused at start.
// Domains 212..215 (Fast DDS) and 216..219 (Cyclone DDS), one per test (DDS ends at 232, so others'
// tests may share them: partitions and rooms carry the process id).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "i2a/agent/registry.hpp"
#include "i2a/agent/scenario.hpp"
#include "i2a/agent/security_init.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/participant.hpp"
#include "i2a_test/cli_process.hpp"
#include "i2a_test/temp_dir.hpp"
#include "test_support.hpp"

namespace i2a::security_test {
namespace {

using namespace std::chrono_literals;
using test_support::TempDir;

/// $I2A_TEST_VENDOR (set by ctest for each vendor).
std::string vendor() {
    const char* v = std::getenv("I2A_TEST_VENDOR");
    return v != nullptr && *v != '\0' ? v : "cyclonedds";
}

#define REQUIRE_VENDOR() I2A_REQUIRE_VENDOR(vendor())

/// The domain of test `index` (0..3) for the vendor under test.
int domain(int index) { return (vendor() == "fastdds" ? 212 : 216) + index; }

/// A partition (or room) name of this process alone.
std::string unique(const std::string& name) { return name + std::to_string(::getpid()); }

mw::TransportConfig secured(const mw::SecurityConfig& pki, int domain_id, const std::string& name) {
    mw::TransportConfig t;
    t.vendor = vendor();
    t.domain_id = domain_id;
    t.participant_name = name;
    t.security = pki.for_participant(name);
    return t;
}

agent::SecurityInitOptions options(const TempDir& dir, const std::string& sub, int domain_id) {
    agent::SecurityInitOptions o;
    o.dir = (dir.path() / sub).string();
    o.domain_min = o.domain_max = domain_id;
    return o;
}

/// Grants for plain participants that publish and read chat in `partition`.
std::vector<agent::SecurityGrant> chat_grants(const std::vector<std::string>& names, const std::string& partition) {
    std::vector<agent::SecurityGrant> out;
    for (const std::string& n : names) out.push_back(agent::SecurityGrant{n, {partition}, {partition}, {}});
    return out;
}

mw::QosProfile chat_qos(const std::string& partition) {
    mw::QosProfile q = mw::default_qos(mw::MessageKind::Chat);
    q.partitions = {partition};
    return q;
}

msg::ChatMessage chat(const std::string& text) {
    msg::ChatMessage m;
    m.room = "security";
    m.sender = "writer";
    m.recipient = "@all";
    m.text = text;
    return m;
}

/// Writes numbered messages until `done()` holds or `timeout` passes.
bool write_until(mw::Writer<msg::ChatMessage>& w, const std::function<bool()>& done, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (std::uint64_t i = 0; std::chrono::steady_clock::now() < deadline; ++i) {
        msg::ChatMessage m = chat("secret " + std::to_string(i));
        m.sequence_number = i;
        (void)w.write(m);
        if (done()) return true;
        std::this_thread::sleep_for(20ms);
    }
    return done();
}

// ---- authentication and encryption ----

using test_support::CliProcess;

/// The `security:` section of `pki` as a scenario file of its own (what the probes load).
std::string security_file(const TempDir& dir, const std::string& name, const mw::SecurityConfig& pki) {
    return dir.write(name, agent::security_yaml(pki, dir.path().string()));
}

/// A security_probe process (see security_probe.cpp); unsecured when `scenario` is empty.
std::unique_ptr<CliProcess> probe(const TempDir& dir, const std::string& stem, int d, const std::string& partition,
                                  const std::string& mode, const std::string& scenario = "",
                                  const std::string& name = "") {
    std::string args = vendor() + " " + std::to_string(d) + " '" + partition + "' " + mode;
    if (!scenario.empty()) args += " '" + scenario + "' " + name;
    return std::make_unique<CliProcess>(I2A_SECURITY_PROBE, args, dir.path(), stem);
}

/// How many "heard <sender>" lines a listening probe printed.
std::size_t heard(const CliProcess& p, const std::string& sender) {
    const std::string out = p.out(), line = "heard " + sender + "\n";
    std::size_t n = 0;
    for (std::size_t at = out.find(line); at != std::string::npos; at = out.find(line, at + 1)) ++n;
    return n;
}

bool eventually(const std::function<bool()>& condition, std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!condition()) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(50ms);
    }
    return true;
}

TEST(Security, AnAuthenticatedReaderReceivesAndAnUnauthenticatedOneSeesNothing) {
    REQUIRE_VENDOR();
    TempDir dir("sec_auth");
    const int d = domain(0);
    const std::string partition = unique("sec/auth");
    const mw::SecurityConfig pki =
        agent::make_security_files(chat_grants({"writer", "reader"}, partition), options(dir, "pki", d));
    const std::string sec = security_file(dir, "security.yaml", pki);

    // The outsider works on this domain, topic and partition: an unsecured writer reaches it.
    auto outsider = probe(dir, "outsider", d, partition, "listen");
    {
        auto talker = probe(dir, "talker", d, partition, "talk");
        ASSERT_TRUE(eventually([&] { return heard(*outsider, "talker") > 0; }, 30s))
            << "the unsecured reader never heard an unsecured writer\n"
            << outsider->describe("outsider") << talker->describe("talker");
        talker->terminate(2s);
    }

    // The positive path: the authenticated reader receives the secured writer's messages.
    auto reader = probe(dir, "reader", d, partition, "listen", sec, "reader");
    mw::Participant writer_p(secured(pki, d, "writer"));
    auto writer = writer_p.create_writer<msg::ChatMessage>(chat_qos(partition));
    ASSERT_TRUE(write_until(
        writer, [&] { return heard(*reader, "writer") >= 40; }, 60s))
        << "the authenticated reader heard " << heard(*reader, "writer") << "\n"
        << reader->describe("reader");
    EXPECT_EQ(heard(*outsider, "writer"), 0u) << "an unauthenticated participant received secured data";
    outsider->terminate(2s);
    reader->terminate(2s);
}

TEST(Security, ACertificateFromAnotherCaIsRefused) {
    REQUIRE_VENDOR();
    TempDir dir("sec_ca");
    const int d = domain(1);
    const std::string partition = unique("sec/ca");
    const mw::SecurityConfig pki =
        agent::make_security_files(chat_grants({"writer", "reader"}, partition), options(dir, "pki", d));
    // Another PKI of the same shape and names: its own CAs sign its "reader".
    const mw::SecurityConfig other =
        agent::make_security_files(chat_grants({"writer", "reader"}, partition), options(dir, "other", d));

    auto reader = probe(dir, "reader", d, partition, "listen", security_file(dir, "pki.yaml", pki), "reader");
    auto foreign = probe(dir, "foreign", d, partition, "listen", security_file(dir, "other.yaml", other), "reader");
    mw::Participant writer_p(secured(pki, d, "writer"));
    auto writer = writer_p.create_writer<msg::ChatMessage>(chat_qos(partition));
    ASSERT_TRUE(write_until(
        writer, [&] { return heard(*reader, "writer") >= 40; }, 60s))
        << "the reader of the same CA heard " << heard(*reader, "writer") << "\n"
        << reader->describe("reader");
    EXPECT_NE(foreign->out().find("listening"), std::string::npos) << foreign->describe("foreign");
    EXPECT_EQ(heard(*foreign, "writer"), 0u) << "a participant of another CA received data";
    reader->terminate(2s);
    foreign->terminate(2s);
}

// ---- access control: the chat partitions of hub mode ----

TEST(Security, ASpokeCannotWriteToHubPartitionsWhileTheHubCan) {
    REQUIRE_VENDOR();
    TempDir dir("sec_hub");
    const int d = domain(2);
    const std::string room = unique("hub");
    dir.write("replay.yaml", "instructions: [go right]\n");
    const std::string scenario =
        dir.write("scenario.yaml",
                  "transport: {vendor: " + vendor() + ", domain: " + std::to_string(d) +
                      "}\n"
                      "environment: {kind: point}\n"
                      "agents:\n"
                      "  - {id: boss, controller: {kind: scripted}, planner: {kind: replay, file: replay.yaml}}\n"
                      "  - {id: s1, controller: {kind: scripted}, planner: {kind: replay, file: replay.yaml}}\n"
                      "  - {id: s2, controller: {kind: scripted}, planner: {kind: replay, file: replay.yaml}}\n"
                      "chat: {mode: centralised, room: " +
                      room + ", hub: boss, replies: true}\n");
    const agent::Scenario s = agent::load_scenario(scenario, agent::EnvironmentRegistry::builtin());
    const mw::SecurityConfig pki = agent::make_security_files(agent::scenario_grants(s), options(dir, "pki", d));
    const std::string sec = security_file(dir, "security.yaml", pki);

    // The hub writes to a spoke and to all; the spoke (its own process) hears it and may answer.
    auto inbox = probe(dir, "inbox", d, room + "/to/s1", "listen", sec, "s1");
    mw::Participant hub(secured(pki, d, "boss"));
    auto to_s1 = hub.create_writer<msg::ChatMessage>(chat_qos(room + "/to/s1"));
    auto to_all = hub.create_writer<msg::ChatMessage>(chat_qos(room + "/all"));
    ASSERT_TRUE(write_until(
        to_s1, [&] { return heard(*inbox, "writer") > 0; }, 60s))
        << "the spoke never heard the hub\n"
        << inbox->describe("inbox");
    inbox->terminate(2s);
    auto reply = probe(dir, "reply", d, room + "/to/boss", "create-writer", sec, "s1");
    ASSERT_EQ(reply->wait(60s), std::optional<int>(0)) << reply->out() << reply->describe("reply");

    for (const std::string& partition : {room + "/to/s2", room + "/all"}) {
        SCOPED_TRACE(partition);
        auto refused = probe(dir, "refused", d, partition, "create-writer", sec, "s1");
        EXPECT_EQ(refused->wait(60s), std::optional<int>(3)) << refused->out() << refused->describe("refused");
        const std::string what = refused->out();
        EXPECT_NE(what.find("refused by DDS Security"), std::string::npos) << what;
        EXPECT_NE(what.find("'s1'"), std::string::npos) << what;
        EXPECT_NE(what.find(partition), std::string::npos) << what;
    }
}

// ---- a secured scenario end to end ----

TEST(Security, ASecuredScenarioRunsEndToEndThroughTheCommandLine) {
    REQUIRE_VENDOR();
    TempDir dir("sec_run");
    const int d = domain(3);
    const std::string body = "transport: {vendor: " + vendor() + ", domain: " + std::to_string(d) +
                             "}\n"
                             "environment: {kind: point, params: {horizon: 60}}\n"
                             "run: {mode: lockstep, deadline: 2s}\n"
                             "agents:\n"
                             "  - {id: a0, controller: {kind: scripted}, planner: {kind: replay, file: replay.yaml}}\n"
                             "  - {id: a1, controller: {kind: scripted}, planner: {kind: replay, file: replay.yaml}}\n"
                             "chat: {mode: decentralised, room: " +
                             unique("run") + "}\n";
    dir.write("replay.yaml", "loop: true\ninstructions: [go right, go left]\n");
    const std::string scenario = dir.write("scenario.yaml", body);

    test_support::CliProcess init(I2A_CLI, "security init '" + scenario + "' '" + (dir.path() / "pki").string() + "'",
                                  dir.path(), "init");
    ASSERT_EQ(init.wait(120s), std::optional<int>(0)) << init.describe("i2a security init");
    const std::string section = init.out();
    for (const char* name : {"a0:", "a1:", "environment:", "gateway:"}) {
        EXPECT_NE(section.find(name), std::string::npos) << section;
    }
    const std::string secured_scenario = dir.write("secured.yaml", body + section);

    test_support::CliProcess run(I2A_CLI, "run '" + secured_scenario + "' --json --timeout 100", dir.path(), "run");
    ASSERT_EQ(run.wait(150s), std::optional<int>(0)) << run.describe("i2a run");
    const nlohmann::json j = nlohmann::json::parse(run.out(), nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << run.out();
    ASSERT_EQ(j.at("agents").size(), 2u) << j.dump(2);
    ASSERT_TRUE(j.contains("env")) << j.dump(2);
    EXPECT_EQ(j.at("env").at("steps").get<std::uint64_t>(), 60u) << "the whole episode ran";
    for (const auto& a : j.at("agents")) {
        EXPECT_GT(a.at("steps").get<std::uint64_t>(), 50u) << a.dump();
        EXPECT_GT(a.at("instructions").get<std::uint64_t>(), 0u) << a.dump();
    }

    // The same scenario with an agent of the other vendor is refused at start, saying why.
    const std::string other = vendor() == "fastdds" ? "cyclonedds" : "fastdds";
    if (!mw::has_vendor(other)) return;
    std::string mixed = body + section;
    mixed = std::regex_replace(mixed, std::regex("\\{id: a1, "), "{id: a1, vendor: " + other + ", ");
    const std::string mixed_scenario = dir.write("mixed.yaml", mixed);
    try {
        (void)agent::load_scenario(mixed_scenario, agent::EnvironmentRegistry::builtin());
        ADD_FAILURE() << "a mixed-vendor secured scenario was accepted";
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("mixed.yaml:"), std::string::npos) << what;
        EXPECT_NE(what.find("vendor"), std::string::npos) << what;
        EXPECT_NE(what.find("handshake"), std::string::npos) << what;
    }
    test_support::CliProcess refused(I2A_CLI, "run '" + secured_scenario + "' --vendor " + other, dir.path(), "mixed");
    const std::optional<int> refused_code = refused.wait(60s);
    EXPECT_TRUE(refused_code.has_value() && *refused_code != 0) << refused.describe("i2a run --vendor");
    EXPECT_NE(refused.log().find("'--vendor'"), std::string::npos) << refused.log();
    EXPECT_NE(refused.log().find("handshake"), std::string::npos) << refused.log();
}

// ---- the security: section ----

TEST(SecuritySection, ErrorsNameTheFileTheLineAndTheKey) {
    TempDir dir("sec_yaml");
    const mw::SecurityConfig pki = agent::make_security_files(chat_grants({"a0"}, "x"), options(dir, "pki", 0));
    const std::string good = agent::security_yaml(pki, dir.path().string());
    // Loads, with absolute paths, and picks one participant.
    const mw::MiddlewareConfig ok = mw::load_middleware_config(dir.write("ok.yaml", good));
    ASSERT_TRUE(ok.security.enabled());
    const mw::ParticipantSecurity a0 = ok.security.for_participant("a0");
    EXPECT_EQ(a0.certificate, (dir.path() / "pki" / "a0.pem").string());
    EXPECT_TRUE(std::filesystem::path(a0.governance).is_absolute());

    auto error = [&](const std::string& name, const std::string& yaml) {
        try {
            (void)mw::load_middleware_config(dir.write(name, yaml));
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    const std::string missing = error("missing.yaml", std::regex_replace(good, std::regex("a0\\.pem"), "nope.pem"));
    EXPECT_NE(missing.find("missing.yaml:7:"), std::string::npos) << missing;
    EXPECT_NE(missing.find("security.participants.a0.certificate"), std::string::npos) << missing;
    EXPECT_NE(missing.find("nope.pem"), std::string::npos) << missing;

    const std::string unknown = error("unknown.yaml", good + "  extra: 1\n");
    EXPECT_NE(unknown.find("security.extra"), std::string::npos) << unknown;
    const std::string absent = error("absent.yaml", std::regex_replace(good, std::regex("  governance: [^\n]*\n"), ""));
    EXPECT_NE(absent.find("governance"), std::string::npos) << absent;

    try {
        (void)ok.security.for_participant("nobody");
        ADD_FAILURE() << "an unknown participant got an identity";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("security.participants.nobody"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(mw::SecurityConfig{}.for_participant("anyone").enabled()) << "security off: no identity needed";
}

}  // namespace
}  // namespace i2a::security_test
