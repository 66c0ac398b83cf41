# The training command line: the openai embeddings encoder against a loopback HTTP server, recording and
# replaying a scenario's topics over real DDS, and record -> annotate -> train -> eval through the `i2a` binary.
find_library(I2A_TC_CPP_HTTPLIB cpp-httplib REQUIRED)
add_library(i2a_tc_embeddings_server STATIC embeddings_server.cpp)
target_link_libraries(i2a_tc_embeddings_server PUBLIC Threads::Threads i2a_controller
  PRIVATE ${I2A_TC_CPP_HTTPLIB} nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a_tc_embeddings_server)

i2a_add_test(embeddings_encoder_tests LABEL integration
  SOURCES embeddings_encoder_test.cpp
  LIBRARIES i2a::planner_openai i2a_tc_embeddings_server nlohmann_json::nlohmann_json)

i2a_add_test(record_replay_tests LABEL integration
  SOURCES record_replay_test.cpp
  LIBRARIES i2a::replay i2a_test_common)

i2a_add_test(training_cli_tests LABEL integration
  SOURCES cli_pipeline_test.cpp
  LIBRARIES i2a::replay i2a_bench_transport nlohmann_json::nlohmann_json TIMEOUT 600)
target_compile_definitions(training_cli_tests PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(training_cli_tests i2a)
