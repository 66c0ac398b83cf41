# Planners, in three libraries so that each user pays only for what it uses:
#  - i2a::planner          the Planner interface, the PlannerEngine (advance/emit loop, chat rounds),
#                          the scripted, replay and human planners, configuration and prompts.
#                          No DDS, no HTTP, no OpenCV: a user's own planner and its tests link only this.
#  - i2a::planner_openai   the `openai` planner (libcurl, OpenCV JPEG frames) and the endpoint check.
#  - i2a::planner_gateway  the DDS node that runs planners for one or more agents, and the factory
#                          that makes any planner kind from its configuration.
find_package(CURL REQUIRED)

set(planner_public_include
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)

add_library(i2a_planner
  src/basic_planners.cpp
  src/config_yaml.cpp
  src/context_text.cpp
  src/engine.cpp
  src/engine_chat.cpp
  src/fallback_planner.cpp
  src/metrics_json.cpp
  src/planner.cpp
  src/prompts.cpp)
add_library(i2a::planner ALIAS i2a_planner)
target_include_directories(i2a_planner PUBLIC ${planner_public_include} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(i2a_planner PUBLIC i2a_core i2a_msg Threads::Threads PRIVATE i2a_yaml nlohmann_json::nlohmann_json)
# Where the shipped prompts are found at run time (see prompts.hpp for the search order).
target_compile_definitions(i2a_planner PRIVATE
  I2A_PROMPTS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/i2a/prompts"
  I2A_PROMPTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts")
i2a_target_warnings(i2a_planner)
set_target_properties(i2a_planner PROPERTIES EXPORT_NAME planner)

add_library(i2a_planner_openai
  src/embeddings_encoder.cpp
  src/endpoint_check.cpp
  src/http_client.cpp
  src/image_encoding.cpp
  src/openai_planner.cpp
  src/openai_protocol.cpp)
add_library(i2a::planner_openai ALIAS i2a_planner_openai)
target_include_directories(i2a_planner_openai PUBLIC ${planner_public_include} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(i2a_planner_openai SYSTEM PRIVATE ${I2A_OPENCV_INCLUDE_DIR})
target_link_libraries(i2a_planner_openai
  PUBLIC i2a_planner i2a_controller
  PRIVATE CURL::libcurl nlohmann_json::nlohmann_json ${I2A_OPENCV_LIBRARIES})
i2a_target_warnings(i2a_planner_openai)
set_target_properties(i2a_planner_openai PROPERTIES EXPORT_NAME planner_openai)

add_library(i2a_planner_gateway
  src/factory.cpp
  src/gateway.cpp)
add_library(i2a::planner_gateway ALIAS i2a_planner_gateway)
target_include_directories(i2a_planner_gateway PUBLIC ${planner_public_include} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(i2a_planner_gateway PUBLIC i2a_middleware i2a_planner i2a_planner_openai Threads::Threads)
i2a_target_warnings(i2a_planner_gateway)
set_target_properties(i2a_planner_gateway PROPERTIES EXPORT_NAME planner_gateway)

install(TARGETS i2a_planner i2a_planner_openai i2a_planner_gateway EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY prompts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/i2a/prompts FILES_MATCHING PATTERN "*.md")
