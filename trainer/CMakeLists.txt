# trainer/ — learning the controller from its own rollouts (paper section 3.4).
#   i2a_replay  (torch-free): the replay store, annotation, in-process collection, instruction evaluation and
#               the task score.
#   i2a_trainer (libtorch, optional): the world-model / actor-critic / behaviour-cloning trainer that exports
#               the safetensors the Eigen controller loads.
add_library(i2a_replay
  src/annotate.cpp
  src/collect.cpp
  src/commands.cpp
  src/evaluate.cpp
  src/instruction_set.cpp
  src/record.cpp
  src/replay.cpp
  src/task_score.cpp)
add_library(i2a::replay ALIAS i2a_replay)
target_include_directories(i2a_replay PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(i2a_replay PUBLIC i2a_core i2a_controller i2a_agent i2a_planner i2a_middleware PRIVATE i2a_yaml)
i2a_target_warnings(i2a_replay)
set_target_properties(i2a_replay PROPERTIES EXPORT_NAME replay)
install(TARGETS i2a_replay EXPORT i2aTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

option(I2A_WITH_TORCH "Build the libtorch trainer when libtorch is found" ON)
set(I2A_HAVE_TORCH OFF CACHE INTERNAL "")
if(I2A_WITH_TORCH)
  find_package(Torch QUIET)
  if(Torch_FOUND)
    set(I2A_HAVE_TORCH ON CACHE INTERNAL "")
  else()
    message(STATUS "i2a: libtorch not found (Debian: libtorch-dev): the trainer is not built")
  endif()
endif()

if(I2A_HAVE_TORCH)
  find_path(I2A_TRAINER_OPENCV_INCLUDE opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
  find_library(I2A_TRAINER_OPENCV_CORE opencv_core REQUIRED)
  find_library(I2A_TRAINER_OPENCV_IMGPROC opencv_imgproc REQUIRED)
  find_library(I2A_TRAINER_OPENCV_IMGCODECS opencv_imgcodecs REQUIRED)
  add_library(i2a_trainer
    src/checkpoint.cpp
    src/curves_png.cpp
    src/losses.cpp
    src/torch_model.cpp
    src/train_command.cpp
    src/trainer.cpp
    src/trainer_layers.cpp)
  add_library(i2a::trainer ALIAS i2a_trainer)
  target_include_directories(i2a_trainer PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
  target_link_libraries(i2a_trainer PUBLIC i2a_replay PRIVATE ${TORCH_LIBRARIES}
    $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  # OpenCV only draws the loss curves, in one translation unit.
  set_source_files_properties(src/curves_png.cpp PROPERTIES INCLUDE_DIRECTORIES ${I2A_TRAINER_OPENCV_INCLUDE})
  target_link_libraries(i2a_trainer PRIVATE ${I2A_TRAINER_OPENCV_IMGCODECS} ${I2A_TRAINER_OPENCV_IMGPROC}
    ${I2A_TRAINER_OPENCV_CORE})
  target_compile_definitions(i2a_trainer PUBLIC I2A_HAVE_TORCH=1)
  i2a_target_warnings(i2a_trainer)
endif()
