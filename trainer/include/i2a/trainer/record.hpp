// i2a::trainer — recording a running scenario's topics into a replay store, and playing a store back onto them.
//
// `record_topics` subscribes to i2a/observation, i2a/action, i2a/instruction, i2a/stop_event and i2a/status of
// any process on the domain (either vendor), puts each agent's steps of an episode together and adds the finished
// episode to a FIFO store that it rewrites after every episode. `play_topics` publishes a store's steps back onto
// the observation, action, instruction and stop-event topics at the recorded pace or a multiple of it. Torch-free
// (library i2a_replay); no DDS vendor header.
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "i2a/controller/language_encoder.hpp"
#include "i2a/middleware/config.hpp"
#include "i2a/trainer/replay.hpp"

namespace i2a::trainer {

struct RecordOptions {
    mw::TransportConfig transport;
    mw::QosSet qos = mw::QosSet::defaults();  ///< the scenario's; the recorder keeps every sample (keep-all) itself
    std::vector<std::string> agents;          ///< agent ids; track `agent` i is agents[i]
    ReplayDims dims;                          ///< what every step must have (the environment's sizes)
    std::int32_t noop = 0;                    ///< the discrete action of a step no action was seen for
    std::uint64_t horizon = 0;                ///< the environment's horizon: an episode ending before it is terminal
    std::uint64_t seed = 0;                   ///< episode e of the run was reset with seed + e (recorded per episode)
    std::string path;                         ///< the store file (rewritten after each episode)
    std::size_t capacity = 1024;              ///< FIFO capacity in episodes (paper: 1024)
    bool append = false;                      ///< keep the episodes of an existing store file (same dims)
    std::size_t max_episodes = 0;             ///< stop after this many episodes (0: until the run ends)
    std::chrono::nanoseconds timeout{0};      ///< stop after this long (0: no limit)
    /// Embeds instructions that come without an embedding (must have dims.embed_dim floats); null: the hashing
    /// encoder of dims.embed_dim, the runtime's default.
    controller::LanguageEncoder* encoder = nullptr;
    std::function<void(const std::string&)> log;  ///< progress lines (may be empty)
};

struct RecordStats {
    std::size_t episodes = 0;             ///< episodes written
    std::size_t steps = 0;                ///< agent-steps written
    std::size_t labelled_steps = 0;       ///< steps with an instruction in force
    std::size_t completed = 0;            ///< steps marked complete (a stop event of the instruction in force)
    std::size_t missing_actions = 0;      ///< steps whose action never came (recorded as the no-op, as applied)
    std::size_t incomplete_episodes = 0;  ///< episodes with an observation missing, not written
    std::size_t bad_instructions = 0;     ///< instructions whose embedding did not fit or whose text did not encode
    std::size_t dropped = 0;              ///< episodes the FIFO let go
    std::size_t store_episodes = 0;       ///< episodes in the file at the end
    std::string ended_by;                 ///< "run ended", "episodes", "timeout" or "stopped"
};

/// Records until the environment of `agents`' run ends it (its Stopped status), `max_episodes`, `timeout`, or
/// `*stop` becomes true; an episode still open then is not written. Throws i2a::ConfigError for bad options or an
/// existing file of other dims, i2a::TransportError when DDS refuses, i2a::Error when the file cannot be written.
RecordStats record_topics(const RecordOptions& options, const std::atomic<bool>* stop = nullptr);

struct PlayOptions {
    mw::TransportConfig transport;
    mw::QosSet qos = mw::QosSet::defaults();
    std::vector<std::string> agents;  ///< ids to publish track `agent` i as; empty: "agent_<i>"
    std::string path;                 ///< the store file
    double rate = 1.0;                ///< multiple of the recorded pace (2: twice as fast); 0: as fast as possible
    /// Pace of steps without a stamp (version 1 files, in-process collection); 0: refuse such a file unless rate 0.
    std::chrono::nanoseconds period{0};
    /// Wait this long for a reader of i2a/observation before publishing (0: do not wait). A recorder
    /// (record_topics) is waited for until it says its readers matched these writers (observes_run_of): a
    /// writer-side match alone can precede the reader's, and the reader would miss the first steps.
    std::chrono::nanoseconds wait_for_reader{std::chrono::seconds(5)};
    bool loop = false;  ///< start again at the end until stopped
    std::function<void(const std::string&)> log;
};

struct PlayStats {
    std::size_t episodes = 0;
    std::size_t steps = 0;  ///< environment steps (each publishes one observation and action per track)
    std::size_t observations = 0;
    std::size_t actions = 0;
    std::size_t instructions = 0;
    std::size_t stop_events = 0;
    std::size_t write_failures = 0;
    double seconds = 0.0;
};

/// Publishes the store at `options.path`: per step, each track's observation (agent id, episode, step, features,
/// raw image, reward, done, text) and action (with p_stop and the instruction in force), an instruction when a
/// track's label changes and a stop event at each complete step. Throws i2a::Error naming the file for a bad
/// store, i2a::ConfigError for bad options, i2a::TransportError when DDS refuses.
PlayStats play_topics(const PlayOptions& options, const std::atomic<bool>* stop = nullptr);

}  // namespace i2a::trainer
