# The agent runtime: the mailbox and scenarios (unit), and agents, environments and planners over
# real DDS, once per vendor (integration).
i2a_add_test(agent_unit_tests LABEL unit SOURCES scenario_test.cpp LIBRARIES i2a::agent)

i2a_add_vendor_test(agent_runtime_tests LABEL integration TIMEOUT 180
  SOURCES runtime_test.cpp
  LIBRARIES i2a::agent)

# The `i2a` command line as separate processes (run, env, agent, planner), once per vendor.
i2a_add_vendor_test(agent_process_tests LABEL integration TIMEOUT 240 CLI
  SOURCES process_test.cpp
  LIBRARIES i2a::agent i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(agent_process_tests PRIVATE
  I2A_COOP_FOUR_AGENTS="${PROJECT_SOURCE_DIR}/examples/coop_switches/four_agents.yaml")

# The environment and the agents in two network namespaces joined by a veth pair, once per vendor.
i2a_add_vendor_test(agent_netns_tests LABEL integration TIMEOUT 240 CLI
  SOURCES netns_test.cpp
  LIBRARIES i2a::agent i2a_bench_transport nlohmann_json::nlohmann_json)
