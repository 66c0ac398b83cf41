# The two chefs of two_agents.yaml with hub chat: chef_0 is the hub and the only one that speaks
# (at its first call it assigns both roles: "assign chef_1 server; chef_0 cook"); chef_1 has no chat
# writer at all and waits, one step at a time, until the assignment arrives.
#   i2a run examples/kitchen/hub.yaml --json
name: kitchen, two chefs, hub chat
transport: {vendor: cyclonedds, domain: 62}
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
chat: {mode: centralised, room: kitchen_hub, hub: chef_0}
