#include "options.hpp"

#include <limits>
#include <set>
#include <string_view>

#include "fleet_layout.hpp"

namespace fleet {

namespace {

std::uint64_t whole(const std::string& flag, const std::string& value, std::uint64_t min, std::uint64_t max) {
    const std::string range = std::to_string(min) + ".." + std::to_string(max);
    if (value.empty() || value.size() > 19 || value.find_first_not_of("0123456789") != std::string::npos)
        throw UsageError("'" + flag + "': expected a whole number " + range + ", got '" + value + "'");
    const std::uint64_t v = std::stoull(value);
    if (v < min || v > max) throw UsageError("'" + flag + "': " + value + " is out of range " + range);
    return v;
}

void add_agents(Options& o, const std::string& list) {
    std::size_t begin = 0;
    while (true) {
        const std::size_t comma = list.find(',', begin);
        const std::string id = list.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
        if (id.empty()) throw UsageError("'--agents': an empty robot id in '" + list + "'");
        o.agents.push_back(id);
        if (comma == std::string::npos) break;
        begin = comma + 1;
    }
}

}  // namespace

const char* usage() noexcept {
    return "usage: fleet_sim --agents ID[,ID...] [options]\n"
           "A warehouse fleet simulator on Cyclone DDS: robots drive to their charging docks, in lock-step\n"
           "with whoever answers their observations (i2a/observation) with actions (i2a/action).\n"
           "  --agents ID,...      robot ids, 1 to 8, in dock order (repeatable)\n"
           "  --domain N           DDS domain id, 0..232 (default 0)\n"
           "  --partition NAME     DDS partition of every topic (default: the default partition)\n"
           "  --episodes N         episodes to run (default 3)\n"
           "  --horizon N          moves per episode before it ends unsolved (default 60)\n"
           "  --seed N             start positions and charge levels (default 1)\n"
           "  --deadline-ms N      wait per step for every robot's action, then apply a no-op (default 1000)\n"
           "  --controllers K      start once K observation readers and K action writers match (default 1)\n"
           "  --wait-s N           give up when they have not matched after N seconds (default 30)\n"
           "  --give-up N          end the run after N steps in a row without any action (default 10)\n"
           "  --watch              print the instructions and stop events the agents publish\n"
           "  --json               print the summary as one JSON line\n"
           "Exit status: 0 done, 2 bad command line, 3 no controller (none matched, or all went silent),\n"
           "1 a DDS error.\n";
}

Options parse_options(int argc, const char* const* argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        std::string flag = argv[i];
        std::string value;
        bool has_value = false;
        if (const std::size_t eq = flag.find('='); flag.rfind("--", 0) == 0 && eq != std::string::npos) {
            value = flag.substr(eq + 1);
            flag.resize(eq);
            has_value = true;
        }
        auto next = [&]() -> std::string {
            if (has_value) return value;
            if (i + 1 >= argc) throw UsageError("'" + flag + "': needs a value");
            return argv[++i];
        };
        auto switch_flag = [&]() {
            if (has_value) throw UsageError("'" + flag + "': takes no value");
        };
        constexpr std::uint64_t big = std::numeric_limits<std::uint32_t>::max();
        if (flag == "--agents") {
            add_agents(o, next());
        } else if (flag == "--domain") {
            o.domain = static_cast<std::int32_t>(whole(flag, next(), 0, 232));
        } else if (flag == "--partition") {
            o.partition = next();
        } else if (flag == "--episodes") {
            o.episodes = whole(flag, next(), 1, big);
        } else if (flag == "--horizon") {
            o.horizon = whole(flag, next(), 1, big);
        } else if (flag == "--seed") {
            o.seed = whole(flag, next(), 0, std::numeric_limits<std::uint64_t>::max() / 2);
        } else if (flag == "--deadline-ms") {
            o.deadline = std::chrono::milliseconds(whole(flag, next(), 1, 3600000));
        } else if (flag == "--controllers") {
            o.controllers = static_cast<int>(whole(flag, next(), 1, 64));
        } else if (flag == "--wait-s") {
            o.wait = std::chrono::seconds(whole(flag, next(), 1, 3600));
        } else if (flag == "--give-up") {
            o.give_up = static_cast<int>(whole(flag, next(), 1, 1000000));
        } else if (flag == "--watch") {
            switch_flag();
            o.watch = true;
        } else if (flag == "--json") {
            switch_flag();
            o.json = true;
        } else if (flag == "--help" || flag == "-h") {
            o.help = true;
            return o;
        } else {
            throw UsageError("'" + flag + "': unknown flag (see --help)");
        }
    }
    if (o.agents.empty()) throw UsageError("'--agents': required (the robot ids, e.g. --agents r0,r1)");
    if (o.agents.size() > static_cast<std::size_t>(max_robots))
        throw UsageError("'--agents': " + std::to_string(o.agents.size()) + " robots, but the floor has " +
                         std::to_string(max_robots) + " docks");
    std::set<std::string> seen;
    for (const std::string& id : o.agents)
        if (!seen.insert(id).second) throw UsageError("'--agents': robot id '" + id + "' given twice");
    return o;
}

}  // namespace fleet
