# `droidlet run FILE --check`: passes on a shared scenario with its expect file, and fails, naming
# the check, on a scenario whose expect file is deliberately wrong.
#   -DCMD=droidlet -DSHARED_DIR=... -DSCENARIO=voxel/NAME.json -DWRONG=path/greet-wrong.json
if(DEFINED ENV{DROIDLET_SHARED_DIR} AND NOT "$ENV{DROIDLET_SHARED_DIR}" STREQUAL "")
  set(SHARED_DIR "$ENV{DROIDLET_SHARED_DIR}")
endif()
set(good "${SHARED_DIR}/scenarios/${SCENARIO}")
if(NOT EXISTS "${good}")
  message(FATAL_ERROR "no shared scenario ${good}: set DROIDLET_SHARED_DIR to the shared project data")
endif()
execute_process(COMMAND ${CMD} run ${good} --check RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "PASS checks\\[0\\]" OR out MATCHES "FAIL")
  message(FATAL_ERROR "run --check on ${SCENARIO} should pass every check (exit ${rc}):\n${out}${err}")
endif()
execute_process(COMMAND ${CMD} run ${WRONG} --check RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 1 OR NOT out MATCHES "PASS checks\\[0\\] finished" OR NOT out MATCHES "FAIL checks\\[1\\] said: no agent chat"
   OR NOT out MATCHES "PASS checks\\[2\\] changed_count" OR NOT out MATCHES "2 of 3 checks passed")
  message(FATAL_ERROR "run --check on a wrong expect file should fail its said check only (exit ${rc}):\n${out}${err}")
endif()
