include(GoogleTest)

# One executable per module; every test carries the label `unit`.
function(pursuit_unit_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE pursuit::app GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PURSUIT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endfunction()

pursuit_unit_test(world_tests
  world/grid_test.cpp
  world/geodesic_search_test.cpp
  world/game_test.cpp
  world/evader_policy_test.cpp
  world/scenario_test.cpp
  world/scenario_description_test.cpp
)
pursuit_unit_test(coordinator_tests
  coordinator/skills_test.cpp
  coordinator/solvers_test.cpp
  coordinator/exact_vs_enumerate_test.cpp
  coordinator/exact_tied_groups_test.cpp
  coordinator/agreement_test.cpp
  coordinator/agreement_schedules_test.cpp
  coordinator/agreement_exhaustive_test.cpp
)

# The exhaustive exploration of the agreement, compiled once for coordinator_tests and the mutants below.
add_library(agreement_explorer OBJECT
  coordinator/agreement_explorer_model.cpp
  coordinator/agreement_explorer_agents.cpp
  coordinator/agreement_explorer_properties.cpp
  coordinator/agreement_explorer_report.cpp
)
target_include_directories(agreement_explorer
  PUBLIC $<TARGET_PROPERTY:pursuit_coordinator,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(agreement_explorer PUBLIC pursuit::world)
target_link_libraries(coordinator_tests PRIVATE agreement_explorer)

# Seeded mutations of the agreement's rules (detail::Mutation, coordinator/src/agreement_detail.hpp), all in
# one executable: the rule sources of pursuit::coordinator (its AGREEMENT_RULE_SOURCES) compiled once more
# with PURSUIT_AGREEMENT_MUTANTS, linked with every other object of pursuit::coordinator (their production
# objects filtered out, so no symbol is defined twice), the exploration and the rule-by-rule unit tests.
# Each mutant is a test that runs it with --mutant=<rule> and passes only when the mutant is caught: by the
# exploration (AgreementMutant.IsCaught) or, where no honest schedule can tell (a check against a dishonest
# peer, the vote an advert carries), by the UNIT_TEST named failing (--caught-by).
add_library(agreement_mutant_suite OBJECT
  coordinator/agreement_exhaustive_test.cpp coordinator/agreement_test.cpp)
target_compile_definitions(agreement_mutant_suite PRIVATE PURSUIT_AGREEMENT_MUTANT_SUITE)
target_link_libraries(agreement_mutant_suite PUBLIC agreement_explorer GTest::gtest)
get_target_property(agreement_rule_sources pursuit_coordinator AGREEMENT_RULE_SOURCES)
set(agreement_rule_objects "")
foreach(source IN LISTS agreement_rule_sources)
  get_filename_component(name ${source} NAME)
  string(REPLACE "." "[.]" name ${name})
  list(APPEND agreement_rule_objects "/${name}[.]o[bj]*$")
endforeach()
list(JOIN agreement_rule_objects "|" agreement_rule_objects)
add_executable(agreement_mutants coordinator/agreement_mutants_main.cpp ${agreement_rule_sources}
               $<FILTER:$<TARGET_OBJECTS:pursuit_coordinator>,EXCLUDE,${agreement_rule_objects}>)
target_include_directories(agreement_mutants PRIVATE ${PROJECT_SOURCE_DIR}/coordinator/src)
target_compile_definitions(agreement_mutants PRIVATE PURSUIT_AGREEMENT_MUTANTS)
target_link_libraries(agreement_mutants PRIVATE agreement_mutant_suite agreement_explorer GTest::gtest)
function(pursuit_agreement_mutant rule)
  cmake_parse_arguments(MUTANT "" "UNIT_TEST" "" ${ARGN})
  set(test coordinator.agreement_mutant_${rule})
  if(MUTANT_UNIT_TEST)
    add_test(NAME ${test} COMMAND agreement_mutants --mutant=${rule} --caught-by=${MUTANT_UNIT_TEST})
  else()
    add_test(NAME ${test} COMMAND agreement_mutants --mutant=${rule})
  endif()
  set_tests_properties(${test} PROPERTIES LABELS unit TIMEOUT 120)
endfunction()
pursuit_agreement_mutant(R1)
pursuit_agreement_mutant(R1_vote UNIT_TEST Agreement.FalselySuspectingADecidedMemberReopensUntilItIsLiveAgain)
# R2_votes (R2 ignores the votes) is safe in every explored schedule (a vote it ignores was never decided
# on, R7 and R8 keep the agreement), so the exploration cannot tell; the rule's unit test can.
pursuit_agreement_mutant(R2_votes
  UNIT_TEST Agreement.ALaterRoundProposesTheHighestVoteWhoseViewLiesInsideItsView)
pursuit_agreement_mutant(R2)
pursuit_agreement_mutant(R3)
pursuit_agreement_mutant(R3_view_digest)
pursuit_agreement_mutant(R4)
pursuit_agreement_mutant(R5)
pursuit_agreement_mutant(R6)
pursuit_agreement_mutant(R6_proposed)
pursuit_agreement_mutant(R7)
pursuit_agreement_mutant(R8)
pursuit_agreement_mutant(R8_view_digest
  UNIT_TEST Agreement.CommitWithTheRightCoalitionButAWrongViewDigestIsRefused)
pursuit_agreement_mutant(R8_never_adopts)
pursuit_agreement_mutant(start)
pursuit_agreement_mutant(unknown_proposer UNIT_TEST Agreement.ProposalFromAnIdThatIsNoPursuerIsRefused)

pursuit_unit_test(agents_tests
  agents/capture_slots_test.cpp
  agents/planner_test.cpp
)
# The in-process wiring of the runtime tests (fixtures/in_process_run.hpp): hub, world, agents, pump.
add_library(pursuit_test_in_process STATIC fixtures/in_process_run.cpp)
target_link_libraries(pursuit_test_in_process PUBLIC pursuit::runtime)
pursuit_unit_test(runtime_tests
  runtime/untrusted_messages_test.cpp
  runtime/refusal_log_test.cpp
  runtime/joining_test.cpp
  runtime/world_start_test.cpp
  runtime/agent_liveness_test.cpp
  runtime/lost_agents_test.cpp
  runtime/world_timing_test.cpp
  runtime/trace_test.cpp
  runtime/lease_table_test.cpp
)
target_link_libraries(runtime_tests PRIVATE pursuit_test_in_process)
# What a sample must be to be read (wellFormed); the memory bus and the DDS backends' Inbox with writers on
# other threads (ThreadSanitizer in build/tsan).
pursuit_unit_test(bus_tests dds/validate_test.cpp dds/bus_threads_test.cpp protocol/map_cells_test.cpp)
pursuit_unit_test(cli_tests
  cli/solve_command_test.cpp
  cli/simulation_test.cpp
  cli/progress_test.cpp
)
# The view: its model of the run, the frames of the page, and its HTTP/WebSocket server on real sockets.
pursuit_unit_test(view_tests view/run_model_test.cpp view/web_server_test.cpp view/cdr_test.cpp
                  view/cdr_vendor_test.cpp view/mcap_test.cpp ${PROJECT_SOURCE_DIR}/dds/${PURSUIT_DDS}/convert.cpp
                  view/web_foxglove_test.cpp view/viz_test.cpp)
# web_foxglove_test, viz_test: the Foxglove protocol's and the derived channels' JSON, read back.
target_link_libraries(view_tests PRIVATE nlohmann_json::nlohmann_json)
# cdr_vendor_test: our CDR against the vendor's generated type support, through the backend's converters.
target_include_directories(view_tests PRIVATE ${PROJECT_SOURCE_DIR}/dds/${PURSUIT_DDS})
target_link_libraries(view_tests PRIVATE pursuit_idl)
if(PURSUIT_DDS STREQUAL "fastdds")
  target_compile_definitions(view_tests PRIVATE PURSUIT_CDR_VENDOR_FASTDDS)
endif()
# The terminal face (view/src/terminal*.cpp) under tmux (view/terminal.sh): terminal_demo draws a synthetic
# run; the panel, the grid, resizes down to a tiny terminal, letters without colours, the keys, exit 0 on q;
# `pursuit replay` on the terminal and its lines on a pipe.
add_executable(terminal_demo view/terminal_demo_main.cpp)
target_link_libraries(terminal_demo PRIVATE pursuit::view)
add_test(NAME view.terminal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/terminal.sh
         --demo $<TARGET_FILE:terminal_demo> --exe $<TARGET_FILE:pursuit> --scenario ${PROJECT_SOURCE_DIR}/scenarios/paper.yaml
         --work ${CMAKE_CURRENT_BINARY_DIR}/view_terminal)
set_tests_properties(view.terminal PROPERTIES LABELS unit TIMEOUT 180)
# The page against synthetic frames (tests/browser, node's test runner; `./run.sh test` runs npm ci there).
add_test(NAME view.page COMMAND node --test WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/browser)
set_tests_properties(view.page PROPERTIES LABELS unit TIMEOUT 180)
# `replay` of a sim run (view/replay.sh): its lines, its /state.json tick by tick against the trace, the
# bad folders, addresses and ports (exit 2).
add_test(NAME view.replay COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/replay.sh --exe $<TARGET_FILE:pursuit>)
set_tests_properties(view.replay PROPERTIES LABELS unit TIMEOUT 180)
# The gettid cache of the Fast DDS build (dds/fastdds/tid_cache.cpp), opt-in in pursuit::dds
# (PURSUIT_FASTDDS_TID_CACHE) but always tested in a Fast DDS tree: compiled into the test itself, whose
# process alone gets its `syscall`. Fast DDS only by nature: the cache answers Fast DDS's gettid calls, and
# Cyclone DDS makes none.
if(PURSUIT_DDS STREQUAL "fastdds")
  add_executable(dds_tests dds/tid_cache_test.cpp ${PROJECT_SOURCE_DIR}/dds/fastdds/tid_cache.cpp)
  target_include_directories(dds_tests PRIVATE ${PROJECT_SOURCE_DIR}/dds/fastdds)
  target_link_libraries(dds_tests PRIVATE GTest::gtest GTest::gtest_main ${CMAKE_DL_LIBS})
  gtest_discover_tests(dds_tests PROPERTIES LABELS unit DISCOVERY_TIMEOUT 60)
endif()

# The executable itself: bad arguments and bad input exit 2 with a message (DESIGN §8).
add_test(NAME cli.exit_codes COMMAND ${CMAKE_COMMAND}
         -DPURSUIT=$<TARGET_FILE:pursuit> -DVENDOR=${PURSUIT_DDS} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/exit_codes
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/exit_codes.cmake)
set_tests_properties(cli.exit_codes PROPERTIES LABELS unit TIMEOUT 120)
# `pursuit report`: PNG files from gnuplot and Table 1 from a small run and from two seeds.
add_test(NAME cli.report COMMAND ${CMAKE_COMMAND}
         -DPURSUIT=$<TARGET_FILE:pursuit> -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/report
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/report.cmake)
set_tests_properties(cli.report PROPERTIES LABELS unit TIMEOUT 300)

# Real DDS processes (label `integration`): the same names in both vendors' build trees. Each test runs in
# its own network namespace with a watchdog (run_dds.sh); exit 77 means the machine cannot host one.
set(PURSUIT_OTHER_EXE "" CACHE FILEPATH "pursuit built against the other DDS vendor, for the mixed-vendor test")
function(pursuit_dds_test name)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/run_dds.sh
           --exe $<TARGET_FILE:pursuit> --name ${name} ${ARGN})
  set_tests_properties(${name} PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endfunction()
pursuit_dds_test(dds.fixed_start --episodes 2)
pursuit_dds_test(dds.random_spawn --episodes 2 --spawn random)
if(PURSUIT_OTHER_EXE)
  pursuit_dds_test(dds.mixed_vendor --episodes 2 --other ${PURSUIT_OTHER_EXE})
else()
  # Not configured for it: the test fails and says why (./run.sh test configures both trees for it).
  add_test(NAME dds.mixed_vendor COMMAND ${CMAKE_COMMAND} -E false)
  set_tests_properties(dds.mixed_vendor PROPERTIES LABELS integration
                       ENVIRONMENT "REASON=PURSUIT_OTHER_EXE is not set: configure with the other vendor's pursuit")
endif()
add_test(NAME dds.launch_stops COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/launch_stops.sh --exe $<TARGET_FILE:pursuit>)
set_tests_properties(dds.launch_stops PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# launch as a supervisor (integration/launch_faults.sh): two pursuers killed -9 mid-run, then the run goes
# on without them (lost) or they are started again and rejoin (restart, --restart on-failure); the world
# killed (world_dies) and an agent that exits 2 (refused) stop the launch; an agent that keeps dying is
# started again at most N times (crash_loop, --restart on-failure:2); launch killed -9 leaves no child
# running (launch_killed).
foreach(case lost restart world_dies refused crash_loop launch_killed)
  add_test(NAME dds.launch_agent_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/launch_faults.sh
           --exe $<TARGET_FILE:pursuit> --case ${case})
  set_tests_properties(dds.launch_agent_${case} PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()
add_test(NAME dds.late_observer COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/late_observer.sh --exe $<TARGET_FILE:pursuit>)
set_tests_properties(dds.late_observer PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(PURSUIT_OTHER_EXE)
  add_test(NAME dds.late_observer_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/late_observer.sh
           --exe $<TARGET_FILE:pursuit> --observer ${PURSUIT_OTHER_EXE})
  set_tests_properties(dds.late_observer_other_vendor PROPERTIES LABELS integration TIMEOUT 120 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# `view --serve` on a launch run (view/serve.sh): /state.json and a headless Chromium page against the
# trace, a late page, 20 WebSocket clients at once, the digests of sim; screenshots in view_serve/. The
# other vendor's run watched by this vendor's view.
add_test(NAME dds.view_serve COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/serve.sh --exe $<TARGET_FILE:pursuit>
         --artifacts ${CMAKE_CURRENT_BINARY_DIR}/view_serve)
set_tests_properties(dds.view_serve PROPERTIES LABELS integration TIMEOUT 330 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(PURSUIT_OTHER_EXE)
  add_test(NAME dds.view_serve_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/serve.sh
           --exe $<TARGET_FILE:pursuit> --other ${PURSUIT_OTHER_EXE} --artifacts ${CMAKE_CURRENT_BINARY_DIR}/view_serve_other_vendor)
  set_tests_properties(dds.view_serve_other_vendor PROPERTIES LABELS integration TIMEOUT 330 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()
# `view --serve` to Foxglove clients (view/foxglove.sh, browser/foxglove_check.js): both subprotocols, the
# schemas, the world states and grids against the trace, wrong speech answered, the latched channels of a late
# client. The other vendor's run watched by this vendor's view.
add_test(NAME dds.view_foxglove COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/foxglove.sh --exe $<TARGET_FILE:pursuit>)
set_tests_properties(dds.view_foxglove PROPERTIES LABELS integration TIMEOUT 330 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(PURSUIT_OTHER_EXE)
  add_test(NAME dds.view_foxglove_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/foxglove.sh
           --exe $<TARGET_FILE:pursuit> --other ${PURSUIT_OTHER_EXE})
  set_tests_properties(dds.view_foxglove_other_vendor PROPERTIES LABELS integration TIMEOUT 330 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# `record` on a launch run (view/record.sh): the file read by Foxglove's MCAP and omgidl libraries
# (browser/mcap_check.js), every tick against the trace, `replay FILE.mcap`, and a recording killed -9
# mid-run read to its last complete record. The other vendor's run recorded by this vendor's recorder.
add_test(NAME dds.record COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/record.sh --exe $<TARGET_FILE:pursuit>)
set_tests_properties(dds.record PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(PURSUIT_OTHER_EXE)
  add_test(NAME dds.record_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/view/record.sh
           --exe $<TARGET_FILE:pursuit> --other ${PURSUIT_OTHER_EXE})
  set_tests_properties(dds.record_other_vendor PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# A hostile participant on the run's domain: every kind of bad message, refused, the digests unchanged.
add_executable(pursuit_inject integration/inject_main.cpp)
target_link_libraries(pursuit_inject PRIVATE pursuit::dds)
# 8 episodes (3-5 s): a stranger of the other vendor, started first, was not discovered before a 2-episode
# run (1 s) ended once in a CI run, and saw no state to attack.
pursuit_dds_test(dds.hostile_messages --episodes 8 --inject $<TARGET_FILE:pursuit_inject> --flood 100000)
if(PURSUIT_OTHER_EXE)  # a stranger of the other vendor: its type support writes what this one's refuses to
  get_filename_component(other_build "${PURSUIT_OTHER_EXE}" DIRECTORY)
  # Paced (at least 8 s): a participant of the other vendor may be discovered only at the world's next
  # announcement, after a 1 s run is over.
  pursuit_dds_test(dds.hostile_messages_other_vendor --episodes 8 --inject ${other_build}/../tests/pursuit_inject
                   --flood 100000 --min-tick-ms 10)
endif()

# The largest map and world state the wire carries (integration/bigmap.sh): a world on a 1024x1024 scenario
# seen by `view --once`, and a world state of 4096 agents (pursuit_bigsample), on this vendor and, with the
# other vendor's build, from each vendor to the other.
add_executable(pursuit_bigsample integration/bigsample_main.cpp)
target_link_libraries(pursuit_bigsample PRIVATE pursuit::dds)
add_test(NAME dds.bigmap COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/bigmap.sh --exe $<TARGET_FILE:pursuit>
         --sample $<TARGET_FILE:pursuit_bigsample>)
set_tests_properties(dds.bigmap PROPERTIES LABELS integration TIMEOUT 200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
if(PURSUIT_OTHER_EXE)
  get_filename_component(other_build "${PURSUIT_OTHER_EXE}" DIRECTORY)
  add_test(NAME dds.bigmap_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/bigmap.sh
           --exe $<TARGET_FILE:pursuit> --sample $<TARGET_FILE:pursuit_bigsample>
           --other ${PURSUIT_OTHER_EXE} --other-sample ${other_build}/../tests/pursuit_bigsample)
  set_tests_properties(dds.bigmap_other_vendor PROPERTIES LABELS integration TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# DDS Security (docs/security.md; integration/secure.sh, certificates made at test time by
# scripts/make-certs.sh): a secure run against `sim` with an uncertified intruder on the domain; and the
# refusals (a writer the permissions do not grant, an expired or foreign-CA certificate, a missing file,
# a secure launch that mixes vendors).
add_executable(pursuit_intruder integration/intruder_main.cpp)
target_link_libraries(pursuit_intruder PRIVATE pursuit::dds)
foreach(case run refusals)
  add_test(NAME dds.secure_${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/secure.sh
           --exe $<TARGET_FILE:pursuit> --intruder $<TARGET_FILE:pursuit_intruder> --other "${PURSUIT_OTHER_EXE}"
           --case ${case})
  set_tests_properties(dds.secure_${case} PROPERTIES LABELS integration TIMEOUT 200 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()

# Faults (DESIGN §5, §7; integration/faults.sh): pursuers killed mid-run, one restarted, the world killed,
# a pursuer that dies between its advert and its proposal.
foreach(case crash_two_pursuers rejoin world_dies crash_in_agreement)
  add_test(NAME dds.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/integration/faults.sh
           --exe $<TARGET_FILE:pursuit> --case ${case})
  set_tests_properties(dds.${case} PROPERTIES LABELS integration TIMEOUT 150 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endforeach()

# Several hosts made of network namespaces (label `multihost`, scripts/netns-cluster.sh): the world on one
# host, the agents on the others, digests against `pursuit sim`. The same names in both vendors' trees;
# exit 77 (skipped, with the reason) where the cluster cannot be made.
function(pursuit_multihost_test case)
  add_test(NAME multihost.${case} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost/run_case.sh
           --exe $<TARGET_FILE:pursuit> --case ${case} ${ARGN})
  set_tests_properties(multihost.${case} PROPERTIES LABELS multihost TIMEOUT 480 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endfunction()
foreach(case multicast unicast discovery_server crowded container auto_ids auto_ids_split late_viewer partition
             loss_one_10 loss_one_30 loss_all_10 loss_all_30)
  pursuit_multihost_test(${case})
endforeach()
if(PURSUIT_DDS STREQUAL "fastdds")  # shared memory between processes that do not share /dev/shm
  pursuit_multihost_test(shm_pitfall)
endif()  # Cyclone DDS: its shared memory stays off unless configured, so the pitfall does not exist
if(PURSUIT_OTHER_EXE)
  pursuit_multihost_test(mixed --other ${PURSUIT_OTHER_EXE})
  add_test(NAME multihost.late_viewer_other_vendor COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost/run_case.sh
           --exe $<TARGET_FILE:pursuit> --case late_viewer --other ${PURSUIT_OTHER_EXE})
  set_tests_properties(multihost.late_viewer_other_vendor PROPERTIES LABELS multihost TIMEOUT 480 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
endif()

# docker/: the compose files are valid for both vendors, the Dockerfile names only files that exist.
add_test(NAME docker.compose_config COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker/check_docker.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(docker.compose_config PROPERTIES LABELS unit TIMEOUT 120 SKIP_RETURN_CODE 77)

# docker/ on a real Docker engine (scripts/docker-engine.sh): the images of both vendors are built once (the
# second tree's builds are the engine's cache), then every compose case runs on them (tests/docker/compose_run.sh).
# One engine: the cases take it in turn (RESOURCE_LOCK; docker.package_install too), in build mode for the
# images and in a network namespace of each case's own for compose.
set(PURSUIT_OTHER_DDS cyclonedds)
if(PURSUIT_DDS STREQUAL "cyclonedds")
  set(PURSUIT_OTHER_DDS fastdds)
endif()
function(pursuit_docker_test name)  # pursuit_docker_test(NAME ARGS... [FIXTURE_SETUP]): docker.NAME
  cmake_parse_arguments(PARSE_ARGV 1 arg "FIXTURE_SETUP" "" "")
  add_test(NAME docker.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker/compose_run.sh
           --exe $<TARGET_FILE:pursuit> ${arg_UNPARSED_ARGUMENTS})
  # RUN_SERIAL: an image build takes both cores, and a compose run is 13 DDS processes with timing of their own.
  set_tests_properties(docker.${name} PROPERTIES LABELS docker TIMEOUT 1800 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                       RESOURCE_LOCK docker_engine)
  if(arg_FIXTURE_SETUP)
    set_tests_properties(docker.${name} PROPERTIES FIXTURES_SETUP docker_images)
  else()
    set_tests_properties(docker.${name} PROPERTIES FIXTURES_REQUIRED docker_images TIMEOUT 300)
  endif()
endfunction()
pursuit_docker_test(image --vendor ${PURSUIT_DDS} --case image FIXTURE_SETUP)
pursuit_docker_test(image_other_vendor --vendor ${PURSUIT_OTHER_DDS} --case image FIXTURE_SETUP)
foreach(case bridge host scale kill mixed)
  pursuit_docker_test(compose_${case} --vendor ${PURSUIT_DDS} --case ${case})
endforeach()

# The installed library (DESIGN §8): this tree installed into a temporary prefix, and examples/solve_coalition
# built against it with find_package(pursuit CONFIG) and run. Label `integration`: it builds a program against
# every installed library, which in a sanitizer tree would also need the sanitizers' runtime.
add_test(NAME install.find_package COMMAND ${CMAKE_COMMAND}
         -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DVENDOR=${PURSUIT_DDS}
         -DCXX=${CMAKE_CXX_COMPILER} -DLIBDIR=${CMAKE_INSTALL_LIBDIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/find_package
         -P ${CMAKE_CURRENT_SOURCE_DIR}/install/find_package.cmake)
set_tests_properties(install.find_package PROPERTIES LABELS integration TIMEOUT 300)

# The Debian packages of this tree (DESIGN §8, docker/package_install.sh): made with cpack, their Depends and
# contents checked, then installed with apt into a clean debian:bookworm container on the engine of
# scripts/docker-engine.sh, where `pursuit --version` and `pursuit sim` on the installed scenario run, and
# examples/solve_coalition builds against the -dev package.
# Exit 77 (skipped) only when the engine cannot start because this is not root.
set(package_plugin "")
if(PURSUIT_DDS STREQUAL "cyclonedds" AND PURSUIT_CYCLONE_SECURITY_AUTH)
  set(package_plugin --plugin ${PURSUIT_CYCLONE_SECURITY_AUTH})  # dlopened: the package must depend on its owner
endif()
add_test(NAME docker.package_install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/docker/package_install.sh
         --build-dir ${PROJECT_BINARY_DIR} --vendor ${PURSUIT_DDS} --engine ${PROJECT_SOURCE_DIR}/scripts/docker-engine.sh
         --example ${PROJECT_SOURCE_DIR}/examples/solve_coalition --work ${CMAKE_CURRENT_BINARY_DIR}/package_install ${package_plugin})
set_tests_properties(docker.package_install PROPERTIES LABELS docker TIMEOUT 1200 SKIP_RETURN_CODE 77
                     RUN_SERIAL TRUE RESOURCE_LOCK docker_engine)

# The figures the README quotes from the paper experiment are those of the generated docs/results.md.
add_test(NAME docs.readme_figures COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/readme_figures.py ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.readme_figures PROPERTIES LABELS unit TIMEOUT 30)

# Inspecting a run with the DDS tools users already have (docs/inspect.md): type discovery from the wire
# with each vendor's API (typeinfo/), the discovery data in a tshark capture (wireshark/).
add_subdirectory(typeinfo)
add_subdirectory(wireshark)
