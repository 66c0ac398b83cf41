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

/// What a shell command printed (stdout and stderr together) and its exit code (-1 when it did
/// not exit normally or could not start).
struct CapturedRun {
    int code = -1;
    std::string out;
};

/// Runs `command` through /bin/sh and reads its output to the end. Reading to EOF also proves that
/// no child outlives the command: a leftover process would hold the pipe open.
CapturedRun run_captured(const std::string& command);

}  // namespace i2a::bench
