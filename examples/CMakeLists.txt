# Examples: small programs that use the public API only.
add_executable(reflex_controller reflex_controller.cpp)
target_link_libraries(reflex_controller PRIVATE i2a::middleware)
i2a_target_warnings(reflex_controller)

# One agent process: a point-world environment, the controller and DDS; the second half of demo.sh.
add_executable(instructed_agent instructed_agent.cpp)
target_link_libraries(instructed_agent PRIVATE i2a::middleware i2a::controller i2a::msg)
i2a_target_warnings(instructed_agent)

# The cooperative-switches puzzle (added from the top level instead when examples are off: the agent
# runtime uses its library).
add_subdirectory(coop_switches)
