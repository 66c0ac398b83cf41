# The actuation guard and prompt-injection containment: the pure logic (unit), then hostile
# planners, peers and DDS writers over real DDS of each vendor and real HTTP on loopback
# (reliability). DDS domains 229..232, each test in partitions of its own.
i2a_add_test(guard_logic_tests LABEL unit
  SOURCES guard_logic_test.cpp
  LIBRARIES i2a::agent)
target_include_directories(guard_logic_tests PRIVATE ${PROJECT_SOURCE_DIR}/planner_gateway/src)

i2a_add_vendor_test(guard_hostile_tests LABEL reliability TIMEOUT 180
  SOURCES hostile_test.cpp
  LIBRARIES i2a::agent i2a_pg_chat_server nlohmann_json::nlohmann_json)
