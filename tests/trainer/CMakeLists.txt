# Trainer tests: the replay store, annotation and collection (torch-free, unit), the encoder identity in the
# weights (unit), and with libtorch the Eigen/libtorch parity (unit) and a short end-to-end training run
# (integration).
i2a_add_test(trainer_replay_tests LABEL unit
  SOURCES replay_test.cpp annotate_test.cpp encoder_identity_test.cpp
  LIBRARIES i2a::replay)

if(I2A_HAVE_TORCH)
  find_package(Torch REQUIRED QUIET)  # imported targets are scoped to the directory that found them
  i2a_add_test(trainer_parity_tests LABEL unit
    SOURCES parity_test.cpp sampling_test.cpp
    LIBRARIES i2a::trainer ${TORCH_LIBRARIES})
  target_include_directories(trainer_parity_tests PRIVATE ${PROJECT_SOURCE_DIR}/trainer/src)

  i2a_add_test(trainer_smoke_tests LABEL integration
    SOURCES smoke_test.cpp
    LIBRARIES i2a::trainer TIMEOUT 300)

  i2a_add_test(trainer_kitchen_smoke_tests LABEL integration
    SOURCES kitchen_smoke_test.cpp
    LIBRARIES i2a::trainer i2a::kitchen TIMEOUT 300)

  # Not a test: a program that trains on the grid and prints the figures trainer/README.md quotes.
  add_executable(i2a_grid_train grid_train_main.cpp)
  target_link_libraries(i2a_grid_train PRIVATE i2a::trainer)
  i2a_target_warnings(i2a_grid_train)
  # Not a test either: trains and evaluates the kitchen controller (examples/kitchen/README.md has the command).
  add_executable(i2a_kitchen_train kitchen_train_main.cpp)
  target_link_libraries(i2a_kitchen_train PRIVATE i2a::trainer i2a::kitchen)
  i2a_target_warnings(i2a_kitchen_train)
endif()
