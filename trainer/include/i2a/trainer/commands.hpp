// i2a::trainer — what the `i2a` command line calls: `annotate` and `eval` (library i2a::replay, torch-free) and
// `train` (train_command.hpp, library i2a::trainer). Plain option structs; each call prints progress to the
// given stream, catches every error and returns it as a status, so the CLI only parses flags.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "i2a/agent/environment.hpp"
#include "i2a/controller/language_encoder.hpp"
#include "i2a/trainer/annotate.hpp"
#include "i2a/trainer/evaluate.hpp"
#include "i2a/trainer/task_score.hpp"

namespace i2a::trainer {

/// The outcome of a command: `status` 0 on success, else 1 with `error` saying what failed.
struct CommandStatus {
    int status = 0;
    std::string error;
    bool ok() const noexcept { return status == 0; }
};

/// What the environment side supplies to the commands (all optional; the command says which it needs).
struct CommandInputs {
    agent::Environment* environment = nullptr;      ///< for collection and evaluation
    const SubtaskJudge* judge = nullptr;            ///< for the env annotator and evaluation
    controller::LanguageEncoder* encoder = nullptr; ///< default: the hashing encoder of the model's embed_dim
    std::vector<std::string> action_names;          ///< for the template annotator (default: the environment's)
    ScoreInputs score;                              ///< for the task score of evaluation (empty: none)
};

struct AnnotateCommandOptions {
    std::string replay;           ///< store file to annotate (read, annotated, written back)
    std::string output;           ///< where to write (empty: replace `replay`)
    std::string annotator = "template";  ///< "template" or "env" (needs CommandInputs::judge)
    std::size_t capacity = 1024;
    AnnotateOptions annotate;
};

/// Annotates the unannotated tracks of a replay file. Prints one summary line.
CommandStatus annotate_command(const AnnotateCommandOptions& options, const CommandInputs& inputs, std::ostream& log);

struct EvalCommandOptions {
    std::string weights;          ///< exported controller weights
    /// Model sizes (the environment gives the observation and action sizes); "auto": the sizes recorded in the
    /// weights file (controller::model_sizes_in), so that any preset's weights run without naming it.
    std::string preset = "auto";
    int embed_dim = 384;
    int cnn_depth = 16;
    EvalOptions eval;
    /// The task score (task_score.hpp); episodes 0 skips it. Its greedy, temperature, stop_threshold and
    /// image_channels are taken from `eval`.
    ScoreOptions score;
};

/// The result of an evaluation command.
struct EvalCommandResult : CommandStatus {
    EvalResult result;
    std::optional<TaskScore> score;  ///< when asked for and the environment offers the score's inputs
};

/// Environment-judged instruction following of `weights` (needs environment and judge). Prints the accuracy,
/// the per-sub-task figures and a random-policy reference measured the same way; then, unless
/// options.score.episodes is 0, the task score of the three configurations when `inputs.score` is available
/// (otherwise it logs that the environment offers none, which is not an error).
EvalCommandResult eval_command(const EvalCommandOptions& options, const CommandInputs& inputs, std::ostream& log);

/// The language encoder a command uses: `inputs.encoder`, or a hashing encoder of `dim` owned by `fallback`.
controller::LanguageEncoder& encoder_for(const CommandInputs& inputs, std::size_t dim,
                                         std::unique_ptr<controller::LanguageEncoder>& fallback);

/// The annotator named `name` ("template" or "env"). Throws i2a::ConfigError (key "annotator") for another name
/// or when "env" has no judge.
std::unique_ptr<Annotator> make_annotator(const std::string& name, const CommandInputs& inputs,
                                          const std::vector<std::string>& default_action_names,
                                          std::size_t max_length);

}  // namespace i2a::trainer
