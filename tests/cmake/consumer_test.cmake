# Configures, builds and runs tests/cmake_consumer against the install tree of install_tree.cmake,
# asking for one component (COMPONENT: core, or a component's name) with find_package(droidlet).
#   cmake -DPREFIX=... -DCONSUMER_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCOMPONENT=...
#         -DABSENT="..." -P consumer_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR} -G ${GENERATOR}
                        -DCMAKE_PREFIX_PATH=${PREFIX} -DCMAKE_BUILD_TYPE=Release
                        -DDROIDLET_COMPONENT=${COMPONENT} "-DDROIDLET_ABSENT=${ABSENT}"
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring the consumer of '${COMPONENT}' failed (${rc})")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building the consumer of '${COMPONENT}' failed (${rc})")
endif()
# The consumer has the install tree's lib/ in its build RPATH (CMake adds it for imported
# libraries); no LD_LIBRARY_PATH, so a library found only by accident would fail here.
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${WORK_DIR}/consumer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}${err}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "consumer ok")
  message(FATAL_ERROR "the consumer of '${COMPONENT}' did not run correctly (${rc}): ${out}${err}")
endif()
