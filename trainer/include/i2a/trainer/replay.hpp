// i2a::trainer — the replay store: what the controller did, step by step, and what annotation added.
//
// Torch-free (library i2a_replay), so a recorder or an annotator needs no libtorch. The on-disk format is
// documented in trainer/README.md ("Replay file format"); ReplayStore::load and ReplayReader refuse every
// malformed or mismatched file with an i2a::Error naming the file, the byte offset and what was wrong.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace i2a::trainer {

/// The sizes every step of a store has. A store holds one shape; files of another shape are refused.
struct ReplayDims {
    std::uint32_t obs_dim = 0;             ///< feature floats per step
    std::uint32_t image_width = 0;         ///< 0: steps carry no image
    std::uint32_t image_height = 0;
    std::uint32_t image_channels = 0;
    std::uint32_t discrete_actions = 0;    ///< 0: no discrete action
    std::uint32_t continuous_actions = 0;  ///< 0: no continuous action
    std::uint32_t embed_dim = 0;           ///< instruction embedding floats

    std::size_t image_bytes() const noexcept {
        return static_cast<std::size_t>(image_width) * image_height * image_channels;
    }
    /// Throws i2a::ConfigError (key names the field) when a size is out of range.
    void validate() const;
};

bool operator==(const ReplayDims& a, const ReplayDims& b) noexcept;
inline bool operator!=(const ReplayDims& a, const ReplayDims& b) noexcept { return !(a == b); }
/// "obs_dim 14, image 0x0x0, discrete 5, continuous 0, embed_dim 384", for messages.
std::string to_string(const ReplayDims& dims);

/// Sub-task id of a step that completed none.
constexpr std::int32_t kNoSubtask = -1;

/// One agent's step t: the observation o_t, the action a_t taken on it, the reward r_t that came with o_t (the
/// result of a_{t-1}, as in DreamerV3), and what annotation added.
struct Step {
    std::vector<float> features;      ///< obs_dim floats
    std::vector<std::uint8_t> image;  ///< image_bytes() bytes (HWC) or empty when the store has no image
    std::int32_t discrete = -1;       ///< a_t's discrete index (-1 when there is no discrete action)
    std::vector<float> continuous;    ///< a_t's continuous part (continuous_actions floats)
    float reward = 0.0f;
    bool first = false;     ///< o_t starts the episode
    bool last = false;      ///< o_t ends the episode (done_t)
    bool terminal = false;  ///< the episode ended in a terminal state (not at a time limit)
    bool labelled = false;  ///< an annotation gave this step an instruction embedding
    bool complete = false;  ///< the instruction is complete at this step (the end of its segment)
    std::vector<float> embedding;   ///< embed_dim floats when `labelled`, else empty (the null embedding)
    std::string instruction;        ///< the instruction text in force (labelled steps), else empty
    std::int32_t subtask = kNoSubtask;  ///< sub-task id of the label (annotation), or kNoSubtask
    std::string text;  ///< the environment's text for o_t (its text_state: events, a textual state), may be empty
    float p_stop = 0.0f;  ///< the controller's stop probability when the step was recorded
    /// When o_t was observed (the observation's stamp, ns since the Unix epoch); 0 when unknown (in-process
    /// collection, version 1 files). Replay paces itself by it.
    std::int64_t stamp_ns = 0;
};

/// One agent's steps of one episode.
struct Track {
    std::uint32_t agent = 0;
    bool annotated = false;  ///< annotation has been run over this track (labelled or not)
    std::vector<Step> steps;
};

/// One episode: a track per agent.
struct Episode {
    std::uint64_t id = 0;    ///< unique within a store (assigned by ReplayStore::add when 0)
    std::uint64_t seed = 0;  ///< the environment seed it was collected from
    std::vector<Track> tracks;

    std::size_t steps() const noexcept;
};

/// A FIFO of episodes with a capacity (the paper's |D| = 1024): adding beyond it drops the oldest. Not
/// thread-safe.
class ReplayStore {
  public:
    /// Throws i2a::ConfigError when `dims` is invalid or `capacity` is 0.
    ReplayStore(const ReplayDims& dims, std::size_t capacity = 1024);

    /// Checks `episode` against the dims (throws i2a::Error naming the episode, agent, step and field) and
    /// appends it, dropping the oldest episode when full. Gives it an id when it has none.
    void add(Episode episode);

    const ReplayDims& dims() const noexcept { return dims_; }
    std::size_t capacity() const noexcept { return capacity_; }
    std::size_t size() const noexcept { return episodes_.size(); }
    /// Steps over every track.
    std::size_t total_steps() const noexcept;
    /// Labelled steps over every track.
    std::size_t labelled_steps() const noexcept;
    const std::deque<Episode>& episodes() const noexcept { return episodes_; }
    std::deque<Episode>& episodes() noexcept { return episodes_; }
    /// Episodes dropped by the FIFO since construction.
    std::size_t dropped() const noexcept { return dropped_; }

    /// Writes the whole store (through a temporary file renamed into place). Throws i2a::Error naming the file.
    void save(const std::string& path) const;
    /// Reads a store file, keeping its newest `capacity` episodes. Throws i2a::Error "<path>: offset N: ..." on
    /// a wrong magic or version, dimensions other than `expected` (when given), or a truncated or corrupt record.
    static ReplayStore load(const std::string& path, std::size_t capacity = 1024, const ReplayDims* expected = nullptr);

  private:
    ReplayDims dims_;
    std::size_t capacity_;
    std::deque<Episode> episodes_;
    std::uint64_t next_id_ = 1;
    std::size_t dropped_ = 0;
};

/// Appends episodes to a store file as they finish (what a recorder uses): creates the file with its header,
/// or checks an existing file's header and appends after its last whole episode. Not thread-safe.
class ReplayWriter {
  public:
    /// Throws i2a::Error naming the file when it cannot be opened, or its header is not a store of `dims`.
    ReplayWriter(const std::string& path, const ReplayDims& dims);
    ~ReplayWriter();
    ReplayWriter(const ReplayWriter&) = delete;
    ReplayWriter& operator=(const ReplayWriter&) = delete;

    /// Checks and writes one episode and flushes it. Throws i2a::Error naming the file.
    void append(const Episode& episode);
    const std::string& path() const noexcept { return path_; }

  private:
    std::string path_;
    ReplayDims dims_;
    struct File;
    File* file_ = nullptr;
};

/// Checks one episode against `dims`; throws i2a::Error "<origin>: episode E, agent A, step T: <field> ...".
void validate_episode(const Episode& episode, const ReplayDims& dims, const std::string& origin);

}  // namespace i2a::trainer
