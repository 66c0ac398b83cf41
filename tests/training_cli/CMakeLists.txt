# The training command line: the openai embeddings encoder against a loopback HTTP server.
find_library(I2A_TC_CPP_HTTPLIB cpp-httplib REQUIRED)
add_library(i2a_tc_embeddings_server STATIC embeddings_server.cpp)
target_link_libraries(i2a_tc_embeddings_server PUBLIC Threads::Threads i2a_controller
  PRIVATE ${I2A_TC_CPP_HTTPLIB} nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a_tc_embeddings_server)

i2a_add_test(embeddings_encoder_tests LABEL integration
  SOURCES embeddings_encoder_test.cpp
  LIBRARIES i2a::planner_openai i2a_tc_embeddings_server nlohmann_json::nlohmann_json)

