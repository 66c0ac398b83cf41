// i2a — a child process that is always reaped: spawn, wait with a timeout, kill on destruction.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace i2a::bench {

class ChildProcess {
public:
    /// Starts argv[0] (a path) with the given arguments; stdout/stderr are inherited unless
    /// `quiet`, which sends both to /dev/null. Throws i2a::Error when the spawn fails.
    explicit ChildProcess(const std::vector<std::string>& argv, bool quiet = false);
    ChildProcess(const ChildProcess&) = delete;
    ChildProcess& operator=(const ChildProcess&) = delete;
    /// Kills (SIGKILL) and reaps the child if it still runs.
    ~ChildProcess();

    /// Waits up to `timeout` for the child to exit; returns its exit code (128 + signal when
    /// killed by one), or nullopt when it is still running.
    std::optional<int> wait(std::chrono::milliseconds timeout);
    /// Sends SIGTERM, waits up to `grace`, then SIGKILL; returns the exit code.
    int terminate(std::chrono::milliseconds grace);

    pid_t pid() const noexcept { return pid_; }

private:
    pid_t pid_ = -1;
    std::optional<int> exit_code_;
};

/// The path of the running executable (/proc/self/exe resolved).
std::string self_executable();

}  // namespace i2a::bench
