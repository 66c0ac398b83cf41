// i2a::trainer — post-hoc instruction annotation of the replay store (paper section 3.4, appendix D).
//
// Segments of random length are sampled without overlap over the store's unannotated tracks until a share of
// their steps is covered; an Annotator turns each segment into an instruction (or declines), the language
// encoder embeds it, every step of the segment gets that embedding and the last one complete = 1. Steps outside
// every segment keep the null embedding. Torch-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/controller/language_encoder.hpp"
#include "i2a/trainer/replay.hpp"

namespace i2a::trainer {

/// Steps [begin, end] (inclusive) of one track.
struct SegmentView {
    const Episode& episode;
    const Track& track;
    std::size_t begin = 0;
    std::size_t end = 0;

    const Step* data() const noexcept { return track.steps.data() + begin; }
    std::size_t size() const noexcept { return end - begin + 1; }
};

/// What an annotator says a segment did.
struct Label {
    std::string instruction;
    std::int32_t subtask = kNoSubtask;
};

/// Turns a segment into an instruction. Not thread-safe; annotate() calls it from one thread.
class Annotator {
  public:
    virtual ~Annotator() = default;
    /// A short name for logs ("template", "env").
    virtual std::string_view name() const noexcept = 0;
    /// The instruction the segment carries out, or nullopt to leave it unlabelled. `rng` is annotate()'s stream
    /// (for picking a paraphrase). May throw i2a::Error for a broken input.
    virtual std::optional<Label> label(const SegmentView& segment, std::mt19937_64& rng) = 0;
    /// Steps of `track` at which a segment should end (Placement::events), e.g. where a sub-task was completed.
    /// The default has none.
    virtual std::vector<std::size_t> segment_ends(const Episode& episode, const Track& track);
};

/// The packed action sequence as text ("move up 3 times, then left twice"), from the action names. Needs no
/// environment knowledge; it is what a summariser sees beside the frames (paper section 3.4).
class TemplateAnnotator final : public Annotator {
  public:
    /// `action_names[i]` names discrete action i ("up", "interact"); continuous actions are described by the sign
    /// of their mean. Throws i2a::ConfigError when `action_names` is empty for a discrete store.
    explicit TemplateAnnotator(std::vector<std::string> action_names);
    std::string_view name() const noexcept override { return "template"; }
    std::optional<Label> label(const SegmentView& segment, std::mt19937_64& rng) override;

  private:
    std::vector<std::string> names_;
};

/// One sub-task of an environment's vocabulary, with the phrasings an instruction for it may take.
struct Subtask {
    std::int32_t id = kNoSubtask;
    std::string name;                    ///< e.g. "reach_red"
    std::vector<std::string> phrasings;  ///< used for annotation (training), e.g. "go to the red cell"
    std::vector<std::string> held_out;   ///< never used in training; evaluation instructions
};

/// What an environment offers the annotator and the evaluation: its vocabulary of sub-tasks and a judge of
/// which one a run of steps completed. The kitchen implements it from its event log (the steps' `text`).
/// Implementations must be deterministic and thread-compatible (const calls from one thread at a time).
class SubtaskJudge {
  public:
    virtual ~SubtaskJudge() = default;
    /// Every sub-task, with id >= 0, each with at least one phrasing.
    virtual std::vector<Subtask> vocabulary() const = 0;
    /// The sub-task completed at the last of `count` consecutive steps of one agent (`steps[count - 1]`), judged
    /// from the steps' recorded data; kNoSubtask when none was. `count` >= 1.
    virtual std::int32_t completed_at_end(const Step* steps, std::size_t count) const = 0;
    /// Whether sub-task `subtask` is completed at the last of the `count` steps (what the evaluation asks for the
    /// instructed sub-task). Several sub-tasks may complete at one step, of which completed_at_end names one; the
    /// default asks completed_at_end, so an environment where that happens overrides this.
    virtual bool completes(const Step* steps, std::size_t count, std::int32_t subtask) const {
        return completed_at_end(steps, count) == subtask;
    }
    /// Whether instructing `subtask` makes sense in the state of step `first` (the evaluation draws another start
    /// when it does not, as a planner would not ask for it there). The default: always.
    virtual bool applicable(const Step& first, std::int32_t subtask) const {
        (void)first;
        (void)subtask;
        return true;
    }
};

/// Labels a segment with the sub-task the environment judges complete at its end, phrased by one of its
/// training phrasings (chosen at random); declines a segment that completed nothing.
class EnvAnnotator final : public Annotator {
  public:
    /// `judge` must outlive the annotator. Throws i2a::ConfigError when the vocabulary is empty or a sub-task
    /// has no phrasing.
    explicit EnvAnnotator(const SubtaskJudge& judge, std::size_t max_length = 20);
    std::string_view name() const noexcept override { return "env"; }
    std::optional<Label> label(const SegmentView& segment, std::mt19937_64& rng) override;
    /// Every step at which the judge sees a sub-task completed (looking back at most `max_length` steps).
    std::vector<std::size_t> segment_ends(const Episode& episode, const Track& track) override;

  private:
    const SubtaskJudge& judge_;
    std::vector<Subtask> vocab_;
    std::size_t max_length_;
};

/// Where segments are placed.
enum class Placement {
    uniform,  ///< the paper's: length L ~ U[min, max], start ~ U over the track, rejected when overlapping
    events,   ///< hindsight: each segment ends at one of the annotator's segment_ends, length L ~ U[min, max]
};

/// Parses "uniform" or "events"; throws i2a::ConfigError (key "placement") otherwise.
Placement parse_placement(std::string_view text);

struct AnnotateOptions {
    double share = 0.5;            ///< target share of the unannotated tracks' steps to cover with segments
    std::size_t min_length = 1;    ///< segment length bounds (paper: 1 to 20)
    std::size_t max_length = 20;
    Placement placement = Placement::uniform;
    std::uint64_t seed = 1;
    std::size_t max_attempts = 0;  ///< samples before giving up (0: 20 x the steps to cover)
};

struct AnnotateStats {
    std::size_t tracks = 0;             ///< tracks annotated in this call
    std::size_t steps = 0;              ///< their steps
    std::size_t segments = 0;           ///< segments labelled
    std::size_t declined = 0;           ///< segments the annotator left unlabelled
    std::size_t labelled_steps = 0;     ///< steps given an embedding
    std::size_t encoder_failures = 0;   ///< segments left unlabelled because the encoder failed
};

/// Annotates every track of `store` not yet annotated (Track::annotated), then marks them annotated. Labels
/// already present are kept. Throws i2a::ConfigError for bad options, or when the encoder's dim differs from
/// the store's embed_dim.
AnnotateStats annotate(ReplayStore& store, Annotator& annotator, controller::LanguageEncoder& encoder,
                       const AnnotateOptions& options);

}  // namespace i2a::trainer
