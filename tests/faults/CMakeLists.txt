# Fault injection: a misbehaving chat-completions endpoint, and runs of real processes over real
# DDS and real HTTP on loopback while endpoints misbehave, processes die and links go down.
# Domains 210 (Fast DDS) and 211 (Cyclone DDS); the whole runs hold one resource lock, so they run
# one at a time. See README.md for the table of faults.
find_library(I2A_FAULTS_HTTPLIB cpp-httplib REQUIRED)
add_library(i2a_fault_server STATIC fault_server.cpp)
target_include_directories(i2a_fault_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(i2a_fault_server PUBLIC Threads::Threads PRIVATE ${I2A_FAULTS_HTTPLIB} nlohmann_json::nlohmann_json)
i2a_target_warnings(i2a_fault_server)

i2a_add_test(planner_faults_test LABEL reliability
  SOURCES planner_faults_test.cpp
  LIBRARIES i2a::planner_gateway i2a_fault_server i2a_test_common)

# Whole runs, once per compiled-in vendor (I2A_TEST_VENDOR selects it).
i2a_add_vendor_test(run_faults_test LABEL reliability TIMEOUT 240 RESOURCE_LOCK i2a_faults_domain CLI
  SOURCES run_faults_test.cpp
  LIBRARIES i2a_fault_server i2a::agent i2a_bench_transport nlohmann_json::nlohmann_json)
target_include_directories(run_faults_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/agent)
