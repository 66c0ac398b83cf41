#include "sched_stats.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace i2a::bench {

namespace {

// The value of `key : value` lines as /proc/<pid>/sched prints them.
std::uint64_t sched_field(const std::string& text, const std::string& key) {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        const auto colon = line.find(':');
        if (colon == std::string::npos) continue;
        std::string name = line.substr(0, colon);
        while (!name.empty() && name.back() == ' ') name.pop_back();
        if (name == key) return static_cast<std::uint64_t>(std::stod(line.substr(colon + 1)));
    }
    return 0;
}

std::string read_all(const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
}

}  // namespace

ThreadSched this_thread_sched() {
    ThreadSched s;
    try {
        const std::string sched = read_all("/proc/thread-self/sched");
        s.voluntary_switches = sched_field(sched, "nr_voluntary_switches");
        s.involuntary_switches = sched_field(sched, "nr_involuntary_switches");
        s.migrations = sched_field(sched, "se.nr_migrations");
        std::istringstream stat(read_all("/proc/thread-self/schedstat"));
        stat >> s.run_ns >> s.wait_ns;
    } catch (const std::exception&) {
        // A kernel without these files: zeros.
    }
    return s;
}

std::uint64_t process_run_ns(pid_t pid) {
    std::uint64_t total = 0;
    std::error_code ec;
    for (const auto& task : std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
        std::istringstream stat(read_all((task.path() / "schedstat").string()));
        std::uint64_t run = 0;
        if (stat >> run) total += run;
    }
    return total;
}

}  // namespace i2a::bench
