// fleet — the simulator's command line.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace fleet {

struct Options {
    std::vector<std::string> agents;  ///< robot ids, in dock order
    std::int32_t domain = 0;
    std::string partition;  ///< "" = the default partition
    std::uint64_t episodes = 3;
    std::uint64_t horizon = 60;
    std::uint64_t seed = 1;
    std::chrono::milliseconds deadline{1000};  ///< per step, for every robot's action
    std::chrono::milliseconds wait{30000};     ///< for the controllers to appear
    int controllers = 1;                       ///< matched observation readers and action writers to wait for
    int give_up = 10;                          ///< end the run after this many steps in a row without any action
    bool watch = false;                        ///< also subscribe to i2a/instruction and i2a/stop_event and print them
    bool json = false;                         ///< the summary as one JSON line
    bool help = false;
};

/// A bad command line; what() names the flag, e.g. "'--episodes': expected a whole number, got 'x'".
class UsageError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// Parses argv. Throws UsageError.
Options parse_options(int argc, const char* const* argv);

/// The --help text.
const char* usage() noexcept;

}  // namespace fleet
