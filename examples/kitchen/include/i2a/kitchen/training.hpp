// i2a kitchen — what training and evaluating a learned controller on the kitchen needs: the sub-task judge the
// trainer's annotator and evaluation call (i2a::trainer::SubtaskJudge), the training and held-out phrasings,
// and the inputs of the trainer's commands (environment, judge, action names).
//
// The judge decides from recorded steps only (Step::text, the observation's text_state): it reads back each
// step's chef, cell, facing, held item and "your last step" events, rebuilds an EpisodeLog and asks judge().
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "i2a/kitchen/environment.hpp"
#include "i2a/kitchen/rules.hpp"
#include "i2a/kitchen/subtasks.hpp"
#include "i2a/trainer/annotate.hpp"
#include "i2a/trainer/commands.hpp"

namespace i2a::kitchen {

/// The trainer's vocabulary: one entry per SubtaskId (id = its index, name = its stable id). `phrasings` (used
/// for annotation) are the documented vocabulary()'s phrasings that parse to the entry with the default
/// parameters (wait texts naming another number of steps are left out: the judge checks default_wait_steps);
/// `held_out` are five other phrasings per entry that no training label uses (evaluation only). Every text
/// parses to its entry (parse_instruction).
std::vector<trainer::Subtask> training_vocabulary();

/// What the judge reads from one step's text state.
struct StepText {
    int chef = 0;
    Chef me;                    ///< cell, facing and held item after the step
    std::vector<Event> events;  ///< the chef's events of the step that led here (Event::step left 0)
    bool pot_ready = false;     ///< some pot holds a ready soup
    bool pot_room = false;      ///< some pot takes another onion (fewer than the soup needs)
    int counter_items = 0;      ///< items lying on counters
    bool soup_on_counter = false;
};

/// Parses a text state written by text_state(rules, state, chef, events). Returns nullopt, with the reason in
/// `error` when given, for text without the "you" line or the "your last step" line, or with a malformed one.
std::optional<StepText> parse_step_text(std::string_view text, std::string* error = nullptr);

/// The kitchen's trainer::SubtaskJudge for a layout. completed_at_end(steps, n) judges steps[1..n-1] (the
/// actions taken on steps[0..n-2]; what was done before steps[0] does not count) and returns the sub-task whose
/// first completion is at the last step; when several are, the first in this order: serve_soup, pickup_soup,
/// put_onion_in_pot, pickup_from_counter, put_on_counter, pickup_dish, pickup_onion, the goto entries, wait.
/// completes(steps, n, id) asks the same for one sub-task. applicable(first, id) says whether the sub-task's last
/// action could be taken from the state of `first` after walking there: pickup_onion, pickup_dish with empty
/// hands; put_onion_in_pot holding an onion with a pot that takes it; pickup_soup holding a dish with a ready
/// pot, or empty-handed with a soup on a counter; serve_soup holding a soup; put_on_counter holding something
/// with a counter free; pickup_from_counter empty-handed with an item on a counter; a goto entry when not
/// already facing such a tile; wait always. Both throw i2a::Error naming the step whose text
/// cannot be read. Throws i2a::ConfigError (key `layout`) for an unknown layout.
std::unique_ptr<trainer::SubtaskJudge> make_kitchen_judge(const std::string& layout = "cramped_room");

/// The kitchen trainers train and evaluate on: the cramped room with random mid-episode starts
/// (random_items: every sub-task of the vocabulary has its objects somewhere in most starts), the text state
/// on, no image, horizon 400.
KitchenConfig training_config();

/// The discrete action names in index order ("up", "down", "right", "left", "stay", "interact").
std::vector<std::string> action_names();

/// An environment and its judge, owned together, and the trainer's CommandInputs over them.
struct KitchenTraining {
    std::unique_ptr<KitchenEnvironment> environment;
    std::unique_ptr<trainer::SubtaskJudge> judge;
    /// Inputs for train(), annotate_command() and eval_command() (with the task score's, score.hpp); `encoder` may
    /// be null (the hashing default).
    trainer::CommandInputs inputs(controller::LanguageEncoder* encoder = nullptr) const;
};

/// Throws like KitchenEnvironment.
KitchenTraining make_kitchen_training(const KitchenConfig& config = training_config());

}  // namespace i2a::kitchen
