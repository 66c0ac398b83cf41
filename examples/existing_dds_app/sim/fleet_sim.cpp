// fleet_sim — a warehouse fleet simulator that is an ordinary Cyclone DDS application.
//
// It knows nothing of i2a: it publishes i2a/observation and reads i2a/action with the C types
// idlc generates from idl/observation.idl and idl/action.idl, and runs in lock-step with whoever
// answers. See README.md beside it.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#include "cyclone_link.hpp"
#include "fleet_world.hpp"
#include "lockstep.hpp"
#include "options.hpp"

namespace {

volatile std::sig_atomic_t stop_signal = 0;

void say(const std::string& line) { std::printf("fleet_sim: %s\n", line.c_str()); }

std::string joined(const std::vector<std::string>& ids) {
    std::string out;
    for (const std::string& id : ids) out += (out.empty() ? "" : ", ") + id;
    return out;
}

}  // namespace

int main(int argc, char** argv) {
    std::setvbuf(stdout, nullptr, _IOLBF, 0);  // lines reach a pipe or file as they happen
    try {
        const fleet::Options o = fleet::parse_options(argc, argv);
        if (o.help) {
            std::fputs(fleet::usage(), stdout);
            return 0;
        }
        fleet::FleetWorld world({o.agents, o.horizon, o.seed});
        fleet::CycloneLink link({o.domain, o.partition, o.watch});

        say(std::to_string(o.agents.size()) + " robots (" + joined(o.agents) + ") on Cyclone DDS domain " +
            std::to_string(o.domain) + (o.partition.empty() ? "" : ", partition '" + o.partition + "'") +
            "; waiting for " + std::to_string(o.controllers) + " controller(s)");
        const auto m = link.wait_for_controllers(o.controllers, o.wait);
        if (m.observation_readers < o.controllers || m.action_writers < o.controllers) {
            std::fprintf(stderr,
                         "fleet_sim: error: no controller within %lld s: %d of %d observation readers and %d of %d "
                         "action writers matched\n",
                         static_cast<long long>(o.wait.count() / 1000), m.observation_readers, o.controllers,
                         m.action_writers, o.controllers);
            return 3;
        }
        say("started: " + std::to_string(m.observation_readers) + " observation reader(s), " +
            std::to_string(m.action_writers) + " action writer(s)");
        // From here on a signal ends the run after the current step, with its summary; before, it
        // simply ends the process.
        std::signal(SIGINT, [](int) { stop_signal = 1; });
        std::signal(SIGTERM, [](int) { stop_signal = 1; });
        const fleet::Summary s = fleet::run_lockstep(o, world, link, say, [] { return stop_signal != 0; });
        std::printf("%s\n", fleet::format_summary(s, o.agents.size(), o.json).c_str());
        return s.gave_up ? 3 : 0;
    } catch (const fleet::UsageError& e) {
        std::fprintf(stderr, "fleet_sim: error: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fleet_sim: error: %s\n", e.what());
        return 1;
    }
}
