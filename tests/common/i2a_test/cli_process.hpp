// The `i2a` command line as its own process, as a user runs it: its stdout and stderr go to files
// the test reads when it is done (or when it fails). Needs child_process.hpp (i2a_bench_transport).
#pragma once

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "child_process.hpp"

namespace i2a::test_support {

/// The whole text of a file ("" when it cannot be read).
inline std::string read_text(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

class CliProcess {
  public:
    /// Starts `<cli> <args>` through /bin/sh (so `args` is shell words); stderr goes to `<stem>.log`
    /// and stdout to `<stem>.out` in `folder`.
    CliProcess(const std::string& cli, const std::string& args, const std::filesystem::path& folder,
               const std::string& stem)
        : log_(folder / (stem + ".log")),
          out_(folder / (stem + ".out")),
          child_({"/bin/sh", "-c",
                  "exec " + cli + " " + args + " > '" + out_.string() + "' 2> '" + log_.string() + "'"}) {}

    /// The exit code once it ended within `timeout` (128 + signal when killed by one).
    std::optional<int> wait(std::chrono::milliseconds timeout) { return child_.wait(timeout); }
    /// SIGTERM, then SIGKILL after `grace`; the exit code.
    int terminate(std::chrono::milliseconds grace) { return child_.terminate(grace); }
    pid_t pid() const noexcept { return child_.pid(); }

    /// What it wrote on stderr (progress, events) and on stdout (results) so far.
    std::string log() const { return read_text(log_); }
    std::string out() const { return read_text(out_); }
    /// Its stderr, labelled, for a failure message.
    std::string describe(const std::string& name) const { return "--- " + name + " stderr:\n" + log() + "\n"; }

  private:
    std::filesystem::path log_;
    std::filesystem::path out_;
    bench::ChildProcess child_;
};

}  // namespace i2a::test_support
