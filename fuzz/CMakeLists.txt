# fuzz/ — libFuzzer harnesses for every parser of outside input (fuzz/README.md).
#   I2A_FUZZ=ON (clang, `scripts/dev fuzz`): each harness is a libFuzzer program, fuzz_<name>.
#   I2A_BUILD_FUZZ_REPLAY=ON (any compiler): each harness is a plain program that runs the files of
#   its corpus (fuzz/corpus/<name>/) once, registered with ctest as fuzz_replay.<name>, label unit.

# i2a_add_fuzzer(<name> SOURCES ... [LIBRARIES ...] [INCLUDES ...])
function(i2a_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES;INCLUDES" ${ARGN})
  set(target fuzz_${name})
  if(I2A_FUZZ)
    add_executable(${target} ${ARG_SOURCES})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} ${ARG_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/replay_main.cpp)
    add_test(NAME fuzz_replay.${name} COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  target_link_libraries(${target} PRIVATE ${ARG_LIBRARIES})
  i2a_target_warnings(${target})
  set_property(GLOBAL APPEND PROPERTY I2A_FUZZERS ${name})
endfunction()

i2a_add_fuzzer(scenario_yaml SOURCES scenario_yaml.cpp LIBRARIES i2a::agent i2a::kitchen)
i2a_add_fuzzer(middleware_config SOURCES middleware_config.cpp LIBRARIES i2a::middleware)
i2a_add_fuzzer(planner_reply SOURCES planner_reply.cpp LIBRARIES i2a::planner_openai nlohmann_json::nlohmann_json
  INCLUDES ${PROJECT_SOURCE_DIR}/planner_gateway/src)
i2a_add_fuzzer(prompt_template SOURCES prompt_template.cpp LIBRARIES i2a::planner)
i2a_add_fuzzer(safetensors SOURCES safetensors.cpp LIBRARIES i2a::controller
  INCLUDES ${PROJECT_SOURCE_DIR}/controller/src)
i2a_add_fuzzer(replay_store SOURCES replay_store.cpp LIBRARIES i2a::replay)
if(I2A_HAVE_FASTDDS)
  find_package(fastcdr REQUIRED)
  find_package(fastrtps REQUIRED)
  i2a_add_fuzzer(fastdds_wire SOURCES fastdds_wire.cpp LIBRARIES i2a::middleware fastrtps fastcdr
    INCLUDES ${PROJECT_SOURCE_DIR}/middleware/backends/fastdds ${PROJECT_SOURCE_DIR}/middleware/src)
endif()
if(I2A_HAVE_CYCLONEDDS)
  find_package(CycloneDDS REQUIRED)
  i2a_add_fuzzer(cyclonedds_wire SOURCES cyclonedds_wire.cpp LIBRARIES i2a::middleware CycloneDDS::ddsc
    INCLUDES ${PROJECT_SOURCE_DIR}/middleware/backends/cyclonedds)
endif()

get_property(fuzzers GLOBAL PROPERTY I2A_FUZZERS)
add_custom_target(i2a_fuzzers)
foreach(f ${fuzzers})
  add_dependencies(i2a_fuzzers fuzz_${f})
endforeach()

# The program that wrote the binary seeds of corpus/ (fastdds_wire, cyclonedds_wire, safetensors,
# replay_store).
if(I2A_HAVE_FASTDDS)
  add_executable(make_fuzz_seeds make_seeds.cpp)
  target_include_directories(make_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/middleware/backends/fastdds
    ${PROJECT_SOURCE_DIR}/middleware/src ${PROJECT_SOURCE_DIR}/controller/src)
  target_link_libraries(make_fuzz_seeds PRIVATE i2a::middleware i2a::controller i2a::replay fastrtps fastcdr)
  i2a_target_warnings(make_fuzz_seeds)
endif()
