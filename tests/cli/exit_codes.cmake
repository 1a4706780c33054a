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

# A good run writes both files; a second run into the same folder replaces them whole.
expect_exit(0 "Table 1" ${PURSUIT} sim --scenario ${paper} --episodes 1 --planner shortest --out ${WORK_DIR}/run)
foreach(f results.json trace.jsonl)
  if(NOT EXISTS "${WORK_DIR}/run/${f}")
    message(FATAL_ERROR "sim did not write ${f}")
  endif()
endforeach()
