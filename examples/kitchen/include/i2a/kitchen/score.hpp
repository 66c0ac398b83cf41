// i2a kitchen — what the trainer's task score (i2a/trainer/task_score.hpp) runs on the kitchen.
//
// The environment: the layout from its start (empty pots and counters, t = 0) with the chefs' start cells
// drawn from the seed (KitchenConfig::random_start; the fixed start would make every seed the same episode
// for a greedy controller). The planner: the scripted language planner with fixed roles, chef 0 the cook
// and chef 1 the server, so no chat is needed. The scripted actor: one chef's planner instructing the
// scripted controller, as the in-process episode loop (episode.hpp) runs them; called every step it plays
// exactly that loop's episode with roles {cook, server}.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "i2a/kitchen/controller.hpp"
#include "i2a/kitchen/planner.hpp"
#include "i2a/msg/messages.hpp"
#include "i2a/trainer/task_score.hpp"

namespace i2a::kitchen {

/// The fixed role of chef `chef` in the task score: Cook for chef 0, Server for chef 1.
KitchenRole score_role(std::size_t chef) noexcept;

/// One chef's scripted planner and scripted controller, stepped from the chef's observation alone: the planner
/// is asked for an instruction when the chef has none, after the controller stopped or refused, or when the
/// planner asks to re-plan (the episode loop's rules); then the controller acts. Not thread-safe.
class ScriptedChef {
  public:
    /// The controller's seed is `seed + chef` (the episode loop's). Throws i2a::ConfigError for a bad layout.
    ScriptedChef(const std::string& layout, std::size_t chef, KitchenRole role, std::uint64_t seed);
    ~ScriptedChef();
    ScriptedChef(ScriptedChef&&) noexcept;
    ScriptedChef& operator=(ScriptedChef&&) noexcept;

    /// The action for `observation` (the discrete Move index; p_stop and instruction_id filled).
    msg::Action act(const msg::Observation& observation);

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// The task score's inputs for `layout` (see the file comment). Throws i2a::ConfigError for an unknown layout.
trainer::ScoreInputs score_inputs(const std::string& layout = "cramped_room");

}  // namespace i2a::kitchen
