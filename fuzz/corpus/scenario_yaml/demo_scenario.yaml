# The scenario of the demo's mission loop (examples/demo.sh): one agent, `rover_0`, whose planner is
# `i2a planner demo_scenario.yaml --agent rover_0` and whose environment + controller is
# `instructed_agent demo_scenario.yaml --agent rover_0`. demo.sh gives each process its vendor and the
# domain with --vendor and --domain, which override `transport:`.
transport:
  vendor: fastdds
  domain: 42
agents:
  - id: rover_0
    planner: {kind: replay, file: demo_instructions.yaml}   # on_stop: next instruction on each stop event
controller:                 # read by instructed_agent; the planner ignores it
  preset: tiny              # deter 64, hidden 32: the smallest model
  observation: {dim: 4}     # the point world: [x, y, goal_x - x, goal_y - y]
  actions: {discrete: 5}    # stay, +x, -x, +y, -y
  init_seed: 7              # no weights file: seeded, untrained initialisation
  stop_threshold: 0.8       # the untrained head wanders over ~0.3..0.85; at 0.5 it would end every instruction at once
  seed: 1                   # sampling seed
