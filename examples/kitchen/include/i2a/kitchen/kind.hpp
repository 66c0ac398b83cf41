// i2a kitchen — the kitchen as an environment kind of the agent runtime, for scenario files:
//
//   environment: {kind: kitchen, params: {layout: cramped_room, horizon: 400, image_width: 160,
//                 image_height: 144, random_start: false, text_state: true}}
//   agents:                                  # exactly two: chef 0 and chef 1, in this order
//     - {id: chef_0, controller: {kind: scripted}, planner: {kind: environment, params: {role: cook}}}
//
// The kind makes the environment (KitchenEnvironment), a scripted controller per chef
// (KitchenController, seeded with the run's seed + the chef's index) and the environment planner
// (KitchenPlanner, with the scenario's chat mode and hub; `role` auto | cook | server).
#pragma once

#include "i2a/agent/registry.hpp"

namespace i2a::kitchen {

/// The kind named `kitchen`. Its factories throw i2a::ConfigError naming the scenario's key for bad
/// params (an unknown key, a value out of range, not two agents, an unknown role).
agent::EnvironmentKind environment_kind();

}  // namespace i2a::kitchen
