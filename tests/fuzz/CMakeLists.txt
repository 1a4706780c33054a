# libFuzzer targets (PURSUIT_FUZZ, cmake/PursuitSanitizers.cmake; docs/reliability.md "Fuzzing"): the scenario
# loader, the `pursuit solve` instance parser, and the decoding, conversion and validation of every wire
# message (Fast DDS type support). Each has a seed corpus in corpus/<target>/ and the inputs that once
# crashed it in regressions/<target>/; its smoke test (label `fuzz`) replays both, then fuzzes for
# PURSUIT_FUZZ_SMOKE_SECONDS. tests/fuzz/long_run.sh runs them for 10^6 executions and more.
set(PURSUIT_FUZZ_SMOKE_SECONDS 5 CACHE STRING "Seconds each fuzz target runs in its ctest smoke test")

function(pursuit_fuzz_target name)
  add_executable(fuzz_${name} ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/${name}")
  file(MAKE_DIRECTORY "${work}/corpus" "${work}/artifacts")
  # Found units go to the build tree's corpus (the first folder); the committed ones are only read.
  set(inputs "${work}/corpus" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
    list(APPEND inputs "${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name}")
  endif()
  add_test(NAME fuzz.${name}
           COMMAND fuzz_${name} -max_total_time=${PURSUIT_FUZZ_SMOKE_SECONDS} -timeout=10 -rss_limit_mb=4096
                   -print_final_stats=1 -artifact_prefix=${work}/artifacts/ ${inputs})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120)
endfunction()

pursuit_fuzz_target(scenario scenario_fuzz.cpp)
target_link_libraries(fuzz_scenario PRIVATE pursuit::world)

# The parser only (cli/src/solve_command.cpp), not the whole of pursuit::app.
pursuit_fuzz_target(solve solve_fuzz.cpp ${PROJECT_SOURCE_DIR}/cli/src/solve_command.cpp)
target_include_directories(fuzz_solve PRIVATE ${PROJECT_SOURCE_DIR}/cli/include)
target_link_libraries(fuzz_solve PRIVATE pursuit::coordinator nlohmann_json::nlohmann_json)

pursuit_fuzz_target(wire wire_fuzz.cpp)
target_include_directories(fuzz_wire PRIVATE ${PROJECT_SOURCE_DIR}/dds/fastdds)
target_link_libraries(fuzz_wire PRIVATE pursuit::dds pursuit_idl)

# Writes one serialized sample per topic type into a folder: how corpus/wire/ was made.
add_executable(fuzz_wire_corpus wire_corpus.cpp)
target_include_directories(fuzz_wire_corpus PRIVATE ${PROJECT_SOURCE_DIR}/dds/fastdds)
target_link_libraries(fuzz_wire_corpus PRIVATE pursuit::dds pursuit_idl)
