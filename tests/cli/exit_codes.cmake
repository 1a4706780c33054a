# Runs the `pursuit` executable on bad arguments and bad input: each must exit 2 with a message on stderr
# that names what was wrong, and nothing must be written where a run failed.
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")

function(expect_exit code needle)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  INPUT_FILE "${WORK_DIR}/stdin.txt" TIMEOUT 60)
  if(NOT rc EQUAL ${code})
    message(FATAL_ERROR "expected exit ${code}, got '${rc}' from: ${ARGN}\nstdout: ${out}\nstderr: ${err}")
  endif()
  if(NOT "${out}${err}" MATCHES "${needle}")
    message(FATAL_ERROR "output of ${ARGN} lacks '${needle}':\nstdout: ${out}\nstderr: ${err}")
  endif()
endfunction()

file(WRITE "${WORK_DIR}/stdin.txt" "{broken")
file(WRITE "${WORK_DIR}/bad.yaml" "grid: {width: 5, height: 5}\npursuers: [{id: 1, x: 9, y: 0}]\nevaders: [{id: 2, x: 0, y: 0}]\n")
set(paper "${SOURCE_DIR}/scenarios/paper.yaml")

expect_exit(0 "sim" ${PURSUIT} --help)
expect_exit(0 "--scenario" ${PURSUIT} sim --help)
expect_exit(0 "pursuit [0-9]" ${PURSUIT} --version)
expect_exit(2 "pursuit:" ${PURSUIT})
expect_exit(2 "pursuit:" ${PURSUIT} fly)
expect_exit(2 "--scenario" ${PURSUIT} sim)
expect_exit(2 "--episodes" ${PURSUIT} sim --scenario ${paper} --episodes 0)
expect_exit(2 "--episodes" ${PURSUIT} sim --scenario ${paper} --episodes many)
expect_exit(2 "--coalition" ${PURSUIT} sim --scenario ${paper} --coalition best)
expect_exit(2 "--spawn" ${PURSUIT} sim --scenario ${paper} --spawn anywhere)
expect_exit(2 "cannot open scenario file" ${PURSUIT} sim --scenario ${WORK_DIR}/missing.yaml --out ${WORK_DIR}/never)
expect_exit(2 "pursuers\\[0\\].x" ${PURSUIT} sim --scenario ${WORK_DIR}/bad.yaml --out ${WORK_DIR}/never)
if(EXISTS "${WORK_DIR}/never")
  message(FATAL_ERROR "a failed run created its --out folder")
endif()
expect_exit(2 "not JSON" ${PURSUIT} solve)
expect_exit(2 "cannot open input file" ${PURSUIT} solve --input ${WORK_DIR}/missing.json)
expect_exit(2 "--solver" ${PURSUIT} solve --solver magic)
expect_exit(2 "--max-coalitions" ${PURSUIT} solve --solver enumerate --input ${SOURCE_DIR}/tests/fixtures/worked_example.json --max-coalitions 100)
expect_exit(0 "0.5176105449" ${PURSUIT} solve --input ${SOURCE_DIR}/tests/fixtures/worked_example.json)

# Liveness options are checked before any DDS participant is created.
expect_exit(2 "--lease-ms 100 must be longer than --heartbeat-ms 100" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --heartbeat-ms 100 --lease-ms 100)
expect_exit(2 "--lease-ms 50 must be longer" ${PURSUIT} launch --scenario ${paper} --lease-ms 50)
expect_exit(2 "--heartbeat-ms" ${PURSUIT} launch --scenario ${paper} --heartbeat-ms 0)
expect_exit(2 "--lease-ms" ${PURSUIT} world --scenario ${paper} --lease-ms 5)
# --startup-ms and --world-timeout-ms (exit 3 without a world, DESIGN §7: run over DDS in
# tests/integration/faults.sh, case world_dies) are checked before DDS starts, and --help tells the exit status.
expect_exit(2 "--world-timeout-ms" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --world-timeout-ms soon)
expect_exit(2 "--world-timeout-ms" ${PURSUIT} launch --scenario ${paper} --world-timeout-ms -5)
expect_exit(2 "--startup-ms" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --startup-ms later)
expect_exit(2 "--startup-ms" ${PURSUIT} launch --scenario ${paper} --startup-ms 50)
expect_exit(0 "3 no world map within --startup-ms, or no world state for --world-timeout-ms" ${PURSUIT} agent --help)
expect_exit(2 "--min-tick-ms" ${PURSUIT} world --scenario ${paper} --min-tick-ms 70000)
expect_exit(2 "--min-tick-ms" ${PURSUIT} launch --scenario ${paper} --min-tick-ms 70000)
# launch --restart (run over DDS in tests/integration/launch_faults.sh): a bad policy is one line, exit 2.
expect_exit(2 "--restart 'always': expected no, on-failure or on-failure:N" ${PURSUIT} launch --scenario ${paper} --restart always --out ${WORK_DIR}/never)
foreach(bad "on-failure:0" "on-failure:" "on-failure:-1" "on-failure:two" "on-failure:1000001")
  expect_exit(2 "--restart '${bad}': N, the restarts per agent, must be a whole number from 1 to 1000000" ${PURSUIT} launch --scenario ${paper} --restart ${bad} --out ${WORK_DIR}/never)
endforeach()
expect_exit(0 "on-failure\\[:N\\]" ${PURSUIT} launch --help)
expect_exit(0 "Exit status: 0 the run completed" ${PURSUIT} launch --help)

# Network options are checked before DDS starts (README, "Run across machines"); the other vendor's
# profile and what the built vendor cannot do are refused with the reason.
expect_exit(2 "--peers: cannot resolve host 'no-such-host.invalid'" ${PURSUIT} world --scenario ${paper} --peers 10.0.0.1,no-such-host.invalid --out ${WORK_DIR}/never)
expect_exit(2 "--interface no-such-if0: no interface of that name" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --interface no-such-if0)
expect_exit(2 "--interface 203.0.113.77: no interface" ${PURSUIT} view --interface 203.0.113.77)
expect_exit(2 "--dds-profile ${WORK_DIR}/missing.xml: no such file" ${PURSUIT} launch --scenario ${paper} --dds-profile ${WORK_DIR}/missing.xml)
file(WRITE "${WORK_DIR}/not-dds.xml" "<?xml version=\"1.0\"?>\n<!-- a comment -->\n<html/>\n")
expect_exit(2 "not a DDS XML profile \\(root element <html>\\)" ${PURSUIT} view --dds-profile ${WORK_DIR}/not-dds.xml)
# The views' own options (README, "Watch a run"): a bad --serve before DDS starts, a replay of a folder that
# holds no run, a speed out of range.
expect_exit(2 "--serve 'abc': the port must be a number from 0 to 65535" ${PURSUIT} view --serve abc --lines)
expect_exit(2 "an IPv6 address goes in brackets" ${PURSUIT} view --serve ::1:8080 --lines)
expect_exit(2 "has no trace.jsonl and no results.json" ${PURSUIT} replay --run ${WORK_DIR} --lines)
expect_exit(2 "--speed" ${PURSUIT} replay --run ${WORK_DIR} --speed 0)
expect_exit(2 "--run is required" ${PURSUIT} replay)
expect_exit(0 "follow the next run on the domain" ${PURSUIT} view --help)
expect_exit(0 "space pause/play, n step" ${PURSUIT} replay --help)
expect_exit(2 "--id 'seven': expected an agent id of the scenario or 'auto'" ${PURSUIT} agent --role pursuer --id seven --scenario ${paper})
expect_exit(2 "--id 100: .*agent 100 is an evader|agent 100 is an evader" ${PURSUIT} agent --role pursuer --id 100 --scenario ${paper})
if(VENDOR STREQUAL "cyclonedds")
  expect_exit(2 "Cyclone DDS has no discovery server" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --discovery-server 127.0.0.1:11811)
  expect_exit(2 "a Fast DDS profile \\(<profiles>\\), but this pursuit is built on cyclonedds" ${PURSUIT} view --dds-profile ${SOURCE_DIR}/config/fastdds/localhost.xml)
else()
  expect_exit(2 "port '70000' is not in 1..65535" ${PURSUIT} view --discovery-server 127.0.0.1:70000)
  expect_exit(2 "expected HOST:PORT" ${PURSUIT} view --discovery-server 127.0.0.1)
  expect_exit(2 "--discovery-server and --peers exclude each other" ${PURSUIT} view --discovery-server 127.0.0.1:11811 --peers 127.0.0.1)
  expect_exit(2 "a Cyclone DDS configuration \\(<CycloneDDS>\\), but this pursuit is built on fastdds" ${PURSUIT} view --dds-profile ${SOURCE_DIR}/config/cyclonedds/localhost.xml)
endif()
if(EXISTS "${WORK_DIR}/never")
  message(FATAL_ERROR "a refused world created its --out folder")
endif()

# A good run writes both files; a second run into the same folder replaces them whole.
expect_exit(0 "Table 1" ${PURSUIT} sim --scenario ${paper} --episodes 1 --planner shortest --out ${WORK_DIR}/run)
foreach(f results.json trace.jsonl)
  if(NOT EXISTS "${WORK_DIR}/run/${f}")
    message(FATAL_ERROR "sim did not write ${f}")
  endif()
endforeach()

# The paper's pairing (Table 1): YAMAM with the scenario's planner, AGR with `shortest`, in one table beside
# the paper's values; --agr-planner and --planner override it.
expect_exit(0 "yamam \\+ qlearning .*agr \\+ shortest .*paper: AGR \\(MDP\\) .*paper: YAMAM \\(Q-learning\\) .*capture-time ratio yamam/agr: [0-9.]+ \\(the paper's: 0.661\\)"
            ${PURSUIT} sim --scenario ${paper} --episodes 1 --coalition yamam,agr)
expect_exit(0 "yamam \\+ qlearning .*agr \\+ qlearning" ${PURSUIT} sim --scenario ${paper} --episodes 1 --coalition yamam,agr --agr-planner qlearning)
expect_exit(0 "yamam \\+ greedy .*agr \\+ greedy" ${PURSUIT} sim --scenario ${paper} --episodes 1 --coalition yamam,agr --planner greedy)
expect_exit(0 "agr \\+ shortest" ${PURSUIT} sim --scenario ${paper} --episodes 1 --coalition agr)
expect_exit(2 "--agr-planner" ${PURSUIT} sim --scenario ${paper} --agr-planner fast)
expect_exit(2 "--planner" ${PURSUIT} world --scenario ${paper} --planner fast)
expect_exit(2 "--planner" ${PURSUIT} agent --role pursuer --id 0 --scenario ${paper} --planner fast)

# Progress on stderr: off a terminal (here, a pipe) plain lines and the last one; --quiet, nothing; on a
# terminal (script(1) gives it one) a line redrawn in place.
execute_process(COMMAND ${PURSUIT} sim --scenario ${paper} --episodes 3 RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err MATCHES "sim yamam \\+ qlearning: 3/3 episodes, [0-9]+ ticks in [0-9.]+ s\n" OR err MATCHES "\r")
  message(FATAL_ERROR "progress off a terminal: exit ${rc}, stderr: ${err}")
endif()
execute_process(COMMAND ${PURSUIT} sim --scenario ${paper} --episodes 3 --quiet RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
  message(FATAL_ERROR "--quiet: exit ${rc}, stderr: ${err}")
endif()
find_program(SCRIPT script)
if(NOT SCRIPT)
  message(FATAL_ERROR "script(1) (util-linux) is needed for the terminal case")
endif()
execute_process(COMMAND ${SCRIPT} -qec "${PURSUIT} sim --scenario ${paper} --episodes 300 --planner shortest" /dev/null
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 100)
if(NOT rc EQUAL 0 OR NOT out MATCHES "\rsim yamam \\+ shortest: episode [0-9]+/300, tick [0-9]+, [0-9]+ done, [0-9]+ ticks/s, [0-9]+:[0-9][0-9] left")
  message(FATAL_ERROR "progress on a terminal: exit ${rc}, output: ${out}")
endif()
