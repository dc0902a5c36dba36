# The installed program finds its libraries through its RUNPATH ($ORIGIN/../lib), not through
# LD_LIBRARY_PATH: checks the RUNPATH, then runs `<prefix>/bin/droidlet help` with none set.
#   cmake -DPREFIX=... -DBIN_TO_LIB=../lib -P installed_cli.cmake
set(exe ${PREFIX}/bin/droidlet)
execute_process(COMMAND readelf -d ${exe} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "readelf -d ${exe} failed (${rc})")
endif()
string(FIND "${dyn}" "[$ORIGIN/${BIN_TO_LIB}]" at)
if(at EQUAL -1 OR NOT dyn MATCHES "RUNPATH")
  message(FATAL_ERROR "${exe} has no RUNPATH \$ORIGIN/${BIN_TO_LIB}:\n${dyn}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${exe} help
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${exe} help failed (${rc}): ${err}")
endif()
