# Planner gateway tests. The loopback chat-completions fixture is shared by the HTTP tests.
# Debian builds cpp-httplib as a shared library (no CMake package), so find it by hand.
find_library(I2A_CPP_HTTPLIB cpp-httplib REQUIRED)
add_library(i2a_pg_chat_server STATIC chat_server.cpp)
target_link_libraries(i2a_pg_chat_server PUBLIC Threads::Threads PRIVATE ${I2A_CPP_HTTPLIB} nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a_pg_chat_server)

i2a_add_test(test_planner_openai LABEL integration
  SOURCES test_openai_planner.cpp
  LIBRARIES i2a::planner_openai i2a_pg_chat_server nlohmann_json::nlohmann_json)

# The planner core's tests link i2a::planner alone: no DDS, no curl, no OpenCV.
i2a_add_test(test_planner_engine LABEL unit
  SOURCES test_engine.cpp
  LIBRARIES i2a::planner)

i2a_add_test(test_planner_config LABEL unit
  SOURCES test_config.cpp
  LIBRARIES i2a::planner)

i2a_add_test(test_planner_basic LABEL unit
  SOURCES test_basic_planners.cpp
  LIBRARIES i2a::planner)
target_include_directories(test_planner_basic PRIVATE ${PROJECT_SOURCE_DIR}/planner_gateway/src)

i2a_add_test(test_planner_chat_routes LABEL unit
  SOURCES test_chat_routes.cpp
  LIBRARIES i2a::planner_gateway)

i2a_add_test(test_planner_doctor LABEL integration
  SOURCES test_doctor.cpp
  LIBRARIES i2a::planner_openai i2a_pg_chat_server i2a_bench_transport nlohmann_json::nlohmann_json)
target_compile_definitions(test_planner_doctor PRIVATE I2A_CLI="$<TARGET_FILE:i2a>")
add_dependencies(test_planner_doctor i2a)

# A user's own planner, built against the planner headers and linked with i2a::planner only; the
# test runs it and checks that the executable needs no DDS, HTTP or OpenCV library.
add_executable(user_planner_example user_planner.cpp)
target_link_libraries(user_planner_example PRIVATE i2a::planner)
i2a_target_warnings(user_planner_example)
add_test(NAME planner_core_links_without_dds
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:user_planner_example> -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_dds.cmake)
set_tests_properties(planner_core_links_without_dds PROPERTIES LABELS unit)

# The gateway over real DDS, once per compiled-in vendor (I2A_TEST_VENDOR selects it).
i2a_add_vendor_test(test_planner_gateway_dds LABEL integration CLI
  SOURCES test_gateway_dds.cpp
  LIBRARIES i2a::planner_gateway i2a_bench_transport)

# A command-line front end for end-to-end checks (doctor, planner, per-call overhead); not a test.
add_executable(planner_gateway_probe probe.cpp)
target_link_libraries(planner_gateway_probe PRIVATE i2a::planner_gateway i2a_pg_chat_server CLI11::CLI11)
i2a_target_warnings(planner_gateway_probe)

# White-box: the private JPEG encoder, through the library's private header.
i2a_add_test(test_planner_images LABEL unit
  SOURCES test_images.cpp
  LIBRARIES i2a::planner_openai)
target_include_directories(test_planner_images PRIVATE ${PROJECT_SOURCE_DIR}/planner_gateway/src)

# The fallback chain's switching logic over fakes, and its YAML.
i2a_add_test(test_planner_fallback LABEL unit
  SOURCES test_fallback.cpp
  LIBRARIES i2a::planner)
