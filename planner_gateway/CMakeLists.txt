# i2a::planner_gateway — planners (openai-compatible HTTP, scripted, human, replay) behind one
# interface, and the DDS node that runs one for an agent.
find_package(CURL REQUIRED)
find_path(I2A_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
find_library(I2A_OPENCV_CORE opencv_core REQUIRED)
find_library(I2A_OPENCV_IMGPROC opencv_imgproc REQUIRED)
find_library(I2A_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)

add_library(i2a_planner_gateway
  src/basic_planners.cpp
  src/commands.cpp
  src/config_yaml.cpp
  src/context_text.cpp
  src/doctor.cpp
  src/engine.cpp
  src/factory.cpp
  src/gateway.cpp
  src/http_client.cpp
  src/image_encoding.cpp
  src/openai_planner.cpp
  src/openai_protocol.cpp
  src/planner.cpp
  src/prompts.cpp)
add_library(i2a::planner_gateway ALIAS i2a_planner_gateway)
target_include_directories(i2a_planner_gateway
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_include_directories(i2a_planner_gateway SYSTEM PRIVATE ${I2A_OPENCV_INCLUDE_DIR})
target_link_libraries(i2a_planner_gateway
  PUBLIC i2a_middleware Threads::Threads
  PRIVATE i2a_yaml CURL::libcurl nlohmann_json::nlohmann_json
          ${I2A_OPENCV_IMGCODECS} ${I2A_OPENCV_IMGPROC} ${I2A_OPENCV_CORE})
# Where the shipped prompts are found at run time (see prompts.hpp for the search order).
target_compile_definitions(i2a_planner_gateway PRIVATE
  I2A_PROMPTS_INSTALL_DIR="${CMAKE_INSTALL_FULL_DATADIR}/i2a/prompts"
  I2A_PROMPTS_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/prompts")
i2a_target_warnings(i2a_planner_gateway)

set_target_properties(i2a_planner_gateway PROPERTIES EXPORT_NAME planner_gateway)
install(TARGETS i2a_planner_gateway EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY prompts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/i2a/prompts FILES_MATCHING PATTERN "*.md")
