// i2a — the planner's prompt files: loading, placeholder checking and rendering.
//
// Prompts are plain text files with named placeholders written `{{name}}`. The project ships
// system.md (single agent), multi_agent.md (appended in multi-agent mode), advance.md and emit.md
// (the user turn of each call) and summarizer.md (training-time segment annotation). Any of them
// can be replaced from YAML (`planner.prompts`).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "i2a/planner_gateway/config.hpp"

namespace i2a::planner {

/// The placeholders each prompt may use; a file using any other name is refused at load time.
/// system / multi_agent / advance / emit: agent_id, task, step, memory, plan, draft, p_stop,
/// feedback, instruction, inbox, outbox, peers, text_state, frames, max_instruction_chars.
/// summarizer: task, frames, actions, steps.
std::vector<std::string> prompt_placeholders(const std::string& prompt_name);

/// The loaded prompt texts.
struct PromptSet {
    std::string system;
    std::string multi_agent;
    std::string advance;
    std::string emit;
    std::string summarizer;
};

/// The folder holding the shipped prompts, searched in this order: the environment variable
/// I2A_PROMPTS_DIR; `<executable folder>/../share/i2a/prompts` (an installed tree); the install
/// prefix's share/i2a/prompts; the source tree (a build tree). Throws i2a::ConfigError listing
/// the places tried when none holds system.md.
std::string shipped_prompts_dir();

/// Loads the prompts: each override in `paths` when set, else the shipped file. Throws
/// i2a::ConfigError naming the file when one cannot be read or uses an unknown placeholder
/// (`key_prefix` names the YAML key in the error, e.g. "agents[0].planner.prompts").
PromptSet load_prompts(const PromptPaths& paths, const std::string& key_prefix = "planner.prompts");

/// Replaces every `{{name}}` with values.at(name) (missing names render empty). Pure.
std::string render_prompt(const std::string& text, const std::map<std::string, std::string>& values);

}  // namespace i2a::planner
