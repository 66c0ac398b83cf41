# The two chefs instructed by a vision-language model behind an OpenAI-compatible endpoint (vLLM,
# llama.cpp's server, ...): each chef's planner sees its 160 x 144 picture of the kitchen and its
# text state, and answers with one instruction of the kitchen's vocabulary ("pick up an onion",
# "put the onion in the pot", "grab a plate", "serve the soup", ...); the scripted controllers
# carry them out and stop when done. The planners tell each other their plans over decentralised
# chat. Steps last at least 100 ms so that a model answering within a second or so keeps up.
#   vllm serve Qwen/Qwen2.5-VL-7B-Instruct --port 8000
#   i2a doctor planner examples/kitchen/openai.yaml --agent chef_0   # one request, to check the endpoint
#   i2a run examples/kitchen/openai.yaml
name: kitchen, two chefs, language-model planners
transport: {vendor: cyclonedds, domain: 63}
environment:
  kind: kitchen
  params: {layout: cramped_room, image_width: 160, image_height: 144}
run:
  mode: lockstep
  control_period: 100ms          # the shortest step
  deadline: 1s
  episodes: 1
  horizon: 400
  seed: 1
agents:
  - id: chef_0
    controller: {kind: scripted}
    planner: &model
      kind: openai
      task: >-
        Cook and serve onion soup with your partner in a small kitchen. Three onions in the pot cook
        a soup in 20 steps; take it out with a dish and bring it to the serving window. Give one
        instruction at a time, such as: pick up an onion, put the onion in the pot, grab a plate,
        pick up the soup, serve the soup, put it on the counter, go to the pot, wait 3 steps.
      base_url: http://127.0.0.1:8000/v1
      model: Qwen/Qwen2.5-VL-7B-Instruct
      temperature: 0.2
      timeout: 20s
      frames: 1
      instruction_mode: on_stop
      budget: {min_period: 1s}
  - id: chef_1
    controller: {kind: scripted}
    planner: *model
chat: {mode: decentralised, room: kitchen_openai}
