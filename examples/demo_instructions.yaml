# The replay planner's script for the demo: one instruction per stop event, in this order.
emit_latency: 100ms         # a stand-in for the time a model takes to answer
instructions:
  - Move right towards the goal
  - Go down until you are level with the goal
  - Stop on the goal
