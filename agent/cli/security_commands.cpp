// `i2a security init`: the DDS Security files of a scenario and the `security:` section naming
// them. Flags and printing only: the work is i2a::agent's (security_init.hpp).
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "environments.hpp"
#include "i2a/agent/security_init.hpp"
#include "i2a/core/error.hpp"
#include "i2a/middleware/backend_registry.hpp"
#include "child_process.hpp"
#include "security_bench.hpp"

namespace i2a::cli {

namespace {

struct SecurityInitFlags {
    std::string scenario;
    std::string dir;
    std::string output;
    std::vector<int> domains;
    int days = 3650;
    std::string organisation = "i2a";
};

int security_init(const SecurityInitFlags& f) {
    const agent::Scenario s = agent::load_scenario(f.scenario, environments());
    agent::SecurityInitOptions o;
    o.dir = f.dir;
    o.domain_min = o.domain_max = s.middleware.transport.domain_id;
    if (!f.domains.empty()) {
        o.domain_min = f.domains.front();
        o.domain_max = f.domains.back();
        if (o.domain_max < o.domain_min || o.domain_min > s.middleware.transport.domain_id ||
            o.domain_max < s.middleware.transport.domain_id) {
            throw ConfigError(f.scenario, 0, "--domains",
                              "the range must be LOW HIGH and include the scenario's domain " +
                                  std::to_string(s.middleware.transport.domain_id));
        }
    }
    o.days = f.days;
    o.organisation = f.organisation;
    const mw::SecurityConfig made = agent::make_security_files(agent::scenario_grants(s), o);
    // Paths relative to the scenario's folder, as the loader resolves them.
    const std::string base = std::filesystem::absolute(f.scenario).parent_path().string();
    const std::string yaml = agent::security_yaml(made, base);
    if (f.output.empty()) {
        std::cout << yaml;
    } else {
        std::ofstream out(f.output, std::ios::trunc);
        out << yaml;
        if (!out) throw ConfigError(f.output, 0, "--output", "cannot write the file");
    }
    std::cerr << "i2a security: " << made.participants.size() << " identities in "
              << std::filesystem::absolute(f.dir).string() << " (domains " << o.domain_min << ".." << o.domain_max
              << "); the CA keys there sign further "
              << "documents: keep them away from the participants' hosts\n";
    return 0;
}

struct SecurityBenchFlags {
    std::vector<std::string> vendors;
    int count = 2000;
    int block = 100;
    std::size_t size = 64;
    int domain = 95;
    bool json = false;
};

int security_bench(const SecurityBenchFlags& f, const std::string& self_exe) {
    if (f.domain + 1 > mw::max_domain_id) throw ConfigError("", 0, "--domain", "needs this domain and the next");
    // A PKI of its own, in a fresh folder that goes with the run.
    char tmpl[] = "/tmp/i2a_bench_security_XXXXXX";
    if (::mkdtemp(tmpl) == nullptr) throw Error("bench security: cannot make a temporary folder");
    const std::string dir = tmpl;
    struct Remove {
        std::string dir;
        ~Remove() {
            std::error_code ec;
            std::filesystem::remove_all(dir, ec);
        }
    } remove{dir};
    agent::SecurityInitOptions o;
    o.dir = dir;
    o.domain_min = o.domain_max = f.domain + 1;
    std::vector<agent::SecurityGrant> grants;
    grants.push_back({"bench", {}, {}, bench::security_bench_topics()});
    const mw::SecurityConfig pki = agent::make_security_files(grants, o);
    bench::SecurityBenchOptions b;
    b.self_exe = self_exe;
    const std::string section = agent::security_yaml(pki, dir);
    for (const std::string& v : f.vendors.empty() ? mw::compiled_vendors() : f.vendors) {
        if (!mw::has_vendor(v)) throw ConfigError("", 0, "--vendor", "'" + v + "' is not compiled in");
        const std::string config = dir + "/" + v + ".yaml";
        std::ofstream(config) << "transport: {vendor: " << v << "}\n" << section;
        b.vendors.push_back({v, pki.for_participant("bench"), config, "bench"});
    }
    b.count = f.count;
    b.block = f.block;
    b.payload_bytes = f.size;
    b.domain_id = f.domain;
    const nlohmann::json result = bench::run_security_bench(b, f.json ? nullptr : &std::cerr);
    if (f.json) {
        std::cout << result.dump(2) << "\n";
    } else {
        std::cout << bench::format_security_bench(result);
    }
    return 0;
}

}  // namespace

void add_security_commands(CLI::App& app, CLI::App& bench, Action& action) {
    auto bf = std::make_shared<SecurityBenchFlags>();
    CLI::App* sb = bench.add_subcommand(
        "security", "i2a ping-pong RTT with DDS Security on against off (the reference), in one run, per vendor");
    sb->add_option("--vendor", bf->vendors, "Vendors to measure (default: every compiled-in one)");
    sb->add_option("--count", bf->count, "Timed round trips per path")->check(CLI::Range(1, 1000000));
    sb->add_option("--block", bf->block, "Round trips per block (the paths alternate by block)")
        ->check(CLI::Range(1, 100000));
    sb->add_option("--size", bf->size, "Payload bytes")->check(CLI::Range(0, 16 << 20));
    sb->add_option("--domain", bf->domain, "Domain of the unsecured pair; the secured pair uses the next one")
        ->check(CLI::Range(0, mw::max_domain_id - 1));
    sb->add_flag("--json", bf->json, "Print the result as JSON");
    sb->callback([bf, &action] { action = [bf] { return security_bench(*bf, bench::self_executable()); }; });

    CLI::App* security = app.add_subcommand("security", "DDS Security for a scenario");
    security->require_subcommand(1);
    auto flags = std::make_shared<SecurityInitFlags>();
    CLI::App* init = security->add_subcommand(
        "init",
        "Make the CAs, an identity and a permissions document per agent, the environment and the gateway, "
        "and the governance, with openssl; print the scenario's security: section");
    init->add_option("scenario", flags->scenario, "Scenario YAML")->required()->check(CLI::ExistingFile);
    init->add_option("dir", flags->dir, "Folder for the files (created)")->required();
    init->add_option("--output", flags->output, "Write the security: section to this file instead of stdout");
    init->add_option("--domains", flags->domains,
                     "LOW HIGH: the domain ids the documents cover (default: the scenario's)")
        ->expected(2)
        ->check(CLI::Range(0, mw::max_domain_id));
    init->add_option("--days", flags->days, "Validity of the certificates and permissions")
        ->check(CLI::Range(1, 36500));
    init->add_option("--organisation", flags->organisation, "The O= of every subject");
    init->callback([flags, &action] { action = [flags] { return security_init(*flags); }; });
}

}  // namespace i2a::cli
