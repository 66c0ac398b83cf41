# Four agents solve the coop_switches puzzle over DDS: `i2a run examples/coop_switches/four_agents.yaml`
# (add --json for the metrics as JSON on stdout). Each agent runs the puzzle's scripted controller
# and the puzzle's scripted planner (planner kind `environment`), which claim switches over
# decentralised chat. The same file runs split into processes:
#   i2a env four_agents.yaml                          # the environment node
#   i2a agent four_agents.yaml --agent a0 --agent a1  # and, elsewhere, --agent a2 --agent a3
# --vendor and --domain override `transport:`.
name: four switches
transport: {vendor: cyclonedds, domain: 61}
environment:
  kind: coop_switches
  params: {planner_wait_steps: 2, patience: 40}
run:
  mode: lockstep
  episodes: 1
  seed: 1004          # the layout; the puzzle's figures program solves N = 4, seed 1004 in 21 steps
  deadline: 1s
  control_period: 10ms  # the shortest step; at full speed (0s) DDS delivery lags the steps and runs take
                        #   20 to 70+ steps of the 84-step horizon instead of 20 or 21
agents:
  - {id: a0, controller: {kind: scripted}, planner: {kind: environment}}
  - {id: a1, controller: {kind: scripted}, planner: {kind: environment}}
  - {id: a2, controller: {kind: scripted}, planner: {kind: environment}}
  - {id: a3, controller: {kind: scripted}, planner: {kind: environment}}
chat: {mode: decentralised, room: switches}
# A claim written before another agent's gateway has discovered the writer still reaches it.
qos:
  topics:
    chat: {durability: transient_local}
