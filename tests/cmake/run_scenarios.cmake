# Runs the shared scenario checker on a directory of scenarios; fails naming DROIDLET_SHARED_DIR
# when the checker is not there (missing data is a failure, never a pass or a skip).
#   -DPYTHON=... -DSHARED_DIR=... -DSCEN_DIR=... [-DDROIDLET=path] [-DSELF_TEST=ON] [-DJOBS=2]
if(DEFINED ENV{DROIDLET_SHARED_DIR} AND NOT "$ENV{DROIDLET_SHARED_DIR}" STREQUAL "")
  set(SHARED_DIR "$ENV{DROIDLET_SHARED_DIR}")
endif()
set(checker "${SHARED_DIR}/scenarios/check_scenarios.py")
if(NOT EXISTS "${checker}")
  message(FATAL_ERROR "no scenario checker at ${checker}: set DROIDLET_SHARED_DIR to the shared project data "
                      "(./droidlet test sets it, default ../shared beside the checkout)")
endif()
string(REPLACE "@SHARED@" "${SHARED_DIR}" SCEN_DIR "${SCEN_DIR}")
if(NOT IS_DIRECTORY "${SCEN_DIR}")
  message(FATAL_ERROR "no scenario directory ${SCEN_DIR} (DROIDLET_SHARED_DIR=${SHARED_DIR})")
endif()
if(NOT JOBS)
  set(JOBS 2)
endif()
if(SELF_TEST)
  set(args --self-test)
else()
  set(args --droidlet "${DROIDLET}" --jobs ${JOBS} --timeout 300 --build-timeout 300)
endif()
execute_process(COMMAND "${PYTHON}" "${checker}" "${SCEN_DIR}" ${args}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
# Failing lines and the summary are what matter; PASS lines would only bury them.
string(REGEX REPLACE "(^|\n)PASS [^\n]*" "" shown "${out}")
message("${shown}")
if(err)
  message("${err}")
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "scenario checker failed on ${SCEN_DIR} (exit ${rc})")
endif()
