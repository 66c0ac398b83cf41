# coop_switches: an N-agent cooperative puzzle (rules, observations, vocabulary, scripted controller
# and planner, and an in-process lock-step run). A library without DDS: the agent runtime and its
# tests use it, so it is built with or without I2A_BUILD_EXAMPLES.
add_library(i2a_coop_switches
  src/chat_router.cpp
  src/controller.cpp
  src/coordination.cpp
  src/environment.cpp
  src/layout.cpp
  src/lockstep.cpp
  src/navigation.cpp
  src/planner.cpp
  src/view.cpp
  src/vocabulary.cpp)
add_library(i2a::coop_switches ALIAS i2a_coop_switches)
target_include_directories(i2a_coop_switches
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(i2a_coop_switches PUBLIC i2a_agent i2a_planner i2a_msg i2a_core Threads::Threads)
i2a_target_warnings(i2a_coop_switches)
set_target_properties(i2a_coop_switches PROPERTIES EXPORT_NAME coop_switches)
install(TARGETS i2a_coop_switches EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

if(I2A_BUILD_EXAMPLES)
  # Prints steps to open, steps to solve and chat messages for N = 2..32 in each chat mode.
  add_executable(coop_switches_figures figures.cpp)
  target_link_libraries(coop_switches_figures PRIVATE i2a::coop_switches)
  i2a_target_warnings(coop_switches_figures)
endif()
