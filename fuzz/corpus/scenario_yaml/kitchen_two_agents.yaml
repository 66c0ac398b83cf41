# Two chefs in Overcooked-AI's cramped room, each an agent over DDS: the kitchen's scripted planner
# (roles split over decentralised chat) and its scripted controller (shortest paths, stop on
# completion). Lock-step, one 400-step episode with a fixed seed. Planning is online (the controller
# never waits for its planner); each step lasts at least 5 ms so that the next instruction, asked for
# on a stop event or when the planner re-plans, is normally in force by the following step.
#   i2a run examples/kitchen/two_agents.yaml --json
name: kitchen, two chefs, decentralised chat
transport: {vendor: cyclonedds, domain: 61}
environment:
  kind: kitchen
  params: {layout: cramped_room}
run:
  mode: lockstep
  control_period: 5ms            # the shortest step
  deadline: 1s                   # an agent that has not answered by then gets the no-op
  episodes: 1
  horizon: 400
  seed: 1                        # the environment's; chef i's controller gets seed + i
agents:
  - id: chef_0
    controller: {kind: scripted}
    planner: {kind: environment, instruction_mode: {kind: proactive, min_gap: 0}}
  - id: chef_1
    controller: {kind: scripted}
    planner: {kind: environment, instruction_mode: {kind: proactive, min_gap: 0}}
chat: {mode: decentralised, room: kitchen}
