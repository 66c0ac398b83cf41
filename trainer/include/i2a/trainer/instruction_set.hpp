// i2a::trainer — an evaluation's own instructions: a YAML list of {text, task}, `task` naming a sub-task of the
// environment's vocabulary, so that phrasings no training label used can be tested (`i2a eval --instructions`).
//
//   - {text: "fetch me an onion", task: pickup_onion}
//   - text: "take the soup to the counter"
//     task: serve_soup
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "i2a/trainer/annotate.hpp"

namespace i2a::trainer {

struct InstructionItem {
    std::string text;
    std::string task;  ///< a Subtask::name of the vocabulary
    int line = 0;      ///< where it is in its file
};

/// Reads the list at `path` and checks every task against `vocabulary`. Throws i2a::ConfigError naming the
/// file, the line and the key (`[3].task`) for a file that is missing or not YAML, an entry that is not a map,
/// an unknown or missing key, empty text, or a task the vocabulary does not have (the error lists them).
std::vector<InstructionItem> load_instruction_set(const std::string& path, const std::vector<Subtask>& vocabulary);

/// A judge that judges as `base` does but whose vocabulary offers `items` as every sub-task's held-out
/// phrasings (sub-tasks without an item get none): evaluate_instructions then draws its trials from them, in
/// turn. `base` must outlive it.
std::unique_ptr<SubtaskJudge> judge_with_instructions(const SubtaskJudge& base,
                                                      const std::vector<InstructionItem>& items);

}  // namespace i2a::trainer
