// fleet — the simulator's DDS side, written directly against the Cyclone DDS C API with the types
// idlc generates from the project's idl/ folder. Nothing here knows of i2a's libraries: the topic
// names, type names and QoS below are the whole contract.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fleet {

/// Cyclone refused something; what() names the call and Cyclone's reason.
class DdsError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// One robot's observation, pointing at the simulator's buffers (nothing is copied before the write).
struct ObservationOut {
    const std::string* agent_id = nullptr;
    std::uint64_t episode = 0;
    std::uint64_t step = 0;
    std::vector<float>* features = nullptr;
    std::vector<std::uint8_t>* map = nullptr;  ///< GRAY8, width x height
    std::uint32_t width = 0;
    std::uint32_t height = 0;
    float reward = 0.0f;
    bool done = false;
    const std::string* text = nullptr;
};

/// The fields of an i2a::Action the simulator uses.
struct ActionIn {
    std::string agent_id;
    std::uint64_t episode = 0;
    std::uint64_t step = 0;
    bool has_discrete = false;
    std::int32_t discrete = 0;
};

struct LinkOptions {
    std::int32_t domain = 0;
    std::string partition;  ///< "" = the default partition
    bool watch = false;     ///< also read i2a/instruction and i2a/stop_event
};

/// Participant, topics, the observation writer and the action reader (and, with `watch`, readers of
/// instructions and stop events), all with i2a's default QoS: reliable, volatile, keep-last 1 for
/// observation and action; reliable, transient-local, keep-last 1 for instructions; reliable,
/// keep-all for stop events. Not thread-safe; one thread drives it.
class CycloneLink {
  public:
    /// Throws DdsError when Cyclone refuses the participant or an endpoint.
    explicit CycloneLink(const LinkOptions& options);
    ~CycloneLink();
    CycloneLink(const CycloneLink&) = delete;
    CycloneLink& operator=(const CycloneLink&) = delete;

    struct Matches {
        int observation_readers = 0;
        int action_writers = 0;
    };
    /// Blocks until at least `count` observation readers and `count` action writers match, or the
    /// timeout passes; returns the counts reached.
    Matches wait_for_controllers(int count, std::chrono::milliseconds timeout);

    /// Writes one observation. Throws DdsError when Cyclone refuses the write.
    void publish(const ObservationOut& observation);

    /// Takes every action received so far, calling `on_action` for each; returns how many.
    std::size_t take_actions(const std::function<void(const ActionIn&)>& on_action);
    /// Takes every instruction and stop event received so far (with `watch`), calling `on_line`
    /// with a one-line description of each; returns {instructions, stop events}.
    std::pair<std::size_t, std::size_t> take_watched(const std::function<void(const std::string&)>& on_line);

    /// Blocks until any reader has data or the timeout passes.
    void wait(std::chrono::nanoseconds timeout);

  private:
    std::int32_t participant_ = 0;
    std::int32_t observation_writer_ = 0;
    std::int32_t action_reader_ = 0;
    std::int32_t instruction_reader_ = 0;
    std::int32_t stop_reader_ = 0;
    std::int32_t waitset_ = 0;
};

}  // namespace fleet
