# i2a::kitchen — Overcooked-AI's cramped room as an i2a environment: the rules, observations
# (features, text, OpenCV picture), the instruction vocabulary and judge, a scripted planner and
# controller, the in-process episode loop, and the trainer's judge (training.hpp; i2a_replay is
# torch-free). Built whether or not examples are on: the `i2a` command line uses it (`i2a env kitchen`).

add_library(i2a_kitchen
  src/controller.cpp
  src/environment.cpp
  src/episode.cpp
  src/judge.cpp
  src/kind.cpp
  src/layout.cpp
  src/observation.cpp
  src/paths.cpp
  src/planner.cpp
  src/render.cpp
  src/rules.cpp
  src/score.cpp
  src/subtasks.cpp
  src/trace.cpp
  src/training.cpp)
add_library(i2a::kitchen ALIAS i2a_kitchen)
target_include_directories(i2a_kitchen
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# OpenCV is used by src/render.cpp only and stays out of the public headers.
target_include_directories(i2a_kitchen SYSTEM PRIVATE ${I2A_OPENCV_INCLUDE_DIR})
target_link_libraries(i2a_kitchen
  PUBLIC i2a_agent i2a_planner i2a_msg i2a_core i2a_replay
  PRIVATE nlohmann_json::nlohmann_json ${I2A_OPENCV_LIBRARIES})
i2a_target_warnings(i2a_kitchen)

set_target_properties(i2a_kitchen PROPERTIES EXPORT_NAME kitchen)
install(TARGETS i2a_kitchen EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
