// Integration: fleet_sim is an ordinary Cyclone DDS application — no i2a header in what it compiles
// (its sources, and every header its objects actually read, from the build's dependency records),
// no i2a library on its link line, no i2a symbol in the executable — and its command line names
// what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace {

namespace fs = std::filesystem;

i2a::bench::CapturedRun run(const std::string& command) { return i2a::bench::run_captured(command); }

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) out.push_back(l);
    return out;
}

bool under(const fs::path& p, const fs::path& dir) {
    const std::string a = fs::weakly_canonical(p).string(), b = fs::weakly_canonical(dir).string() + "/";
    return a.rfind(b, 0) == 0;
}

const std::regex i2a_include(R"(^\s*#\s*include\s*[<"]i2a/)");

TEST(FleetSimIsolation, ItsSourcesIncludeNoI2aHeader) {
    std::size_t files = 0, includes = 0;
    for (const fs::path& dir : {fs::path(FLEET_SIM_SOURCE_DIR), fs::path(FLEET_TYPES_DIR)}) {
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string ext = e.path().extension().string();
            if (ext != ".cpp" && ext != ".hpp" && ext != ".c" && ext != ".h") continue;
            ++files;
            std::ifstream in(e.path());
            for (std::string l; std::getline(in, l);) {
                if (l.find("#include") == std::string::npos) continue;
                ++includes;
                EXPECT_FALSE(std::regex_search(l, i2a_include)) << e.path() << ": " << l;
            }
        }
    }
    EXPECT_EQ(files, 18u) << "the simulator's 10 files and the 8 generated ones";
    EXPECT_GE(includes, 30u);
    // The check itself finds an i2a include where there is one.
    EXPECT_TRUE(std::regex_search("#include \"i2a/agent/scripted_controller.hpp\"", i2a_include));
}

// What the compiler read for each of the simulator's objects, as Ninja recorded it.
TEST(FleetSimIsolation, EveryHeaderItsObjectsReadIsItsOwnGeneratedOrTheSystems) {
    ASSERT_EQ(std::string(CMAKE_GENERATOR), "Ninja") << "the dependency check reads Ninja's records";
    const auto r = run("'" + std::string(NINJA) + "' -C '" + BUILD_DIR + "' -t deps");
    ASSERT_EQ(r.code, 0) << r.out;
    const fs::path project = PROJECT_DIR, build = BUILD_DIR;
    const std::set<std::string> targets = {"fleet_sim.dir", "fleet_world.dir", "fleet_types.dir"};
    std::size_t objects = 0, headers = 0, i2a_headers_elsewhere = 0;
    bool in_target = false;
    std::string object;
    for (const std::string& l : lines(r.out)) {
        if (l.empty()) continue;
        if (l[0] != ' ') {  // "<object>: #deps N, deps mtime ... (VALID)"
            object = l.substr(0, l.find(':'));
            in_target = false;
            for (const auto& t : targets) in_target = in_target || object.find("/" + t + "/") != std::string::npos;
            objects += in_target ? 1 : 0;
            continue;
        }
        const fs::path dep = fs::path(build) / fs::path(l.substr(l.find_first_not_of(' ')));
        if (!in_target) {
            i2a_headers_elsewhere += dep.string().find("/include/i2a/") != std::string::npos ? 1 : 0;
            continue;
        }
        ++headers;
        const bool allowed = !under(dep, project) || under(dep, FLEET_SIM_SOURCE_DIR) || under(dep, FLEET_TYPES_DIR);
        EXPECT_TRUE(allowed) << object << " reads " << dep;
        EXPECT_EQ(dep.string().find("/include/i2a/"), std::string::npos) << object << " reads " << dep;
    }
    EXPECT_EQ(objects, 4u + 1u + 4u) << "fleet_sim's 4 sources, fleet_world's 1, fleet_types' 4:\n";
    EXPECT_GT(headers, 100u);
    EXPECT_GT(i2a_headers_elsewhere, 0u) << "the same records show i2a headers read by other targets";
}

TEST(FleetSimIsolation, ItLinksNoI2aLibraryAndHasNoI2aSymbol) {
    ASSERT_EQ(std::string(CMAKE_GENERATOR), "Ninja");
    const auto commands = run("'" + std::string(NINJA) + "' -C '" + BUILD_DIR + "' -t commands fleet_sim");
    ASSERT_EQ(commands.code, 0) << commands.out;
    const auto all = lines(commands.out);
    ASSERT_FALSE(all.empty());
    const std::string link = all.back();  // the last command links the executable
    ASSERT_NE(link.find("-o examples/existing_dds_app/fleet_sim"), std::string::npos) << link;
    std::istringstream words(link);
    std::vector<std::string> libraries;
    for (std::string w; words >> w;)
        if (w.rfind("-l", 0) == 0 || w.find(".a") == w.size() - 2 || w.find(".so") != std::string::npos)
            libraries.push_back(fs::path(w).filename().string());
    ASSERT_FALSE(libraries.empty()) << link;
    bool ddsc = false;
    for (const std::string& lib : libraries) {
        EXPECT_EQ(lib.find("i2a"), std::string::npos) << "links " << lib << ":\n" << link;
        ddsc = ddsc || lib.find("ddsc") != std::string::npos;
    }
    EXPECT_TRUE(ddsc) << link;

    const auto ldd = run("ldd '" + std::string(FLEET_SIM) + "'");
    ASSERT_EQ(ldd.code, 0) << ldd.out;
    EXPECT_NE(ldd.out.find("libddsc"), std::string::npos) << ldd.out;
    EXPECT_EQ(ldd.out.find("i2a"), std::string::npos) << ldd.out;

    // No symbol of i2a's C++ namespaces, defined or wanted. The type names the generated C code
    // carries (i2a_Observation_desc) are the wire contract's, not i2a code.
    const auto nm = run("nm -C '" + std::string(FLEET_SIM) + "' | grep -c 'i2a::'");
    EXPECT_EQ(nm.out, "0\n") << nm.out;
    const auto nm_types = run("nm '" + std::string(FLEET_SIM) + "' | grep -c 'i2a_Observation_desc'");
    EXPECT_NE(nm_types.out, "0\n") << "the generated types are in it";
    const auto nm_self = run("nm -C '" + i2a::bench::self_executable() + "' | grep -c 'i2a::'");
    EXPECT_NE(nm_self.out, "0\n") << "the same check finds i2a symbols in this test, which links i2a";
}

TEST(FleetSimIsolation, ABadCommandLineIsNamed) {
    const std::string sim = "'" + std::string(FLEET_SIM) + "'";
    const std::pair<std::string, std::string> cases[] = {
        {"", "fleet_sim: error: '--agents': required (the robot ids, e.g. --agents r0,r1)"},
        {"--agents r0 --episodes x", "'--episodes': expected a whole number 1..4294967295, got 'x'"},
        {"--agents r0 --episodes 0", "'--episodes': 0 is out of range 1..4294967295"},
        {"--agents r0 --domain 233", "'--domain': 233 is out of range 0..232"},
        {"--agents r0 --deadline-ms", "'--deadline-ms': needs a value"},
        {"--agents r0 --json=yes", "'--json': takes no value"},
        {"--agents r0 --speed 2", "'--speed': unknown flag (see --help)"},
        {"--agents r0,r0", "'--agents': robot id 'r0' given twice"},
        {"--agents r0,,r1", "'--agents': an empty robot id in 'r0,,r1'"},
        {"--agents a,b,c,d,e,f,g,h,i", "'--agents': 9 robots, but the floor has 8 docks"},
    };
    for (const auto& [args, message] : cases) {
        const auto r = run(sim + " " + args);
        EXPECT_EQ(r.code, 2) << args << ": " << r.out;
        EXPECT_NE(r.out.find(message), std::string::npos) << args << ": " << r.out;
    }
    const auto help = run(sim + " --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("--deadline-ms N"), std::string::npos) << help.out;
}

TEST(FleetSimIsolation, NoControllerIsAClearErrorNotAHang) {
    const auto r = run("'" + std::string(FLEET_SIM) + "' --agents r0 --domain 227 --partition nobody_" +
                       std::to_string(::getpid()) + " --wait-s 1");
    EXPECT_EQ(r.code, 3) << r.out;
    EXPECT_NE(r.out.find("fleet_sim: error: no controller within 1 s: 0 of 1 observation readers and 0 of 1 action "
                         "writers matched"),
              std::string::npos)
        << r.out;
}

}  // namespace
