# Builds one source of tests/cmake_consumer/ with nothing but pkg-config and the compiler against
# the install tree (PKG_CONFIG_PATH = its lib/pkgconfig), then runs it.
#   cmake -DPREFIX=... -DCONSUMER_DIR=... -DWORK_DIR=... -DCXX=... -DLIBDIR=lib
#         -DSOURCE=main.cpp "-DMODULES=droidlet;droidlet-testing" -P pkgconfig_consumer.cmake
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
find_program(PKG_CONFIG pkg-config)
if(NOT PKG_CONFIG)
  message(FATAL_ERROR "pkg-config not found: install the Debian package pkg-config (./droidlet installs it)")
endif()
set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
string(REPLACE "," ";" MODULES "${MODULES}")
execute_process(COMMAND ${PKG_CONFIG} --cflags --libs ${MODULES}
                OUTPUT_VARIABLE flags RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs ${MODULES} failed: ${err}")
endif()
message(STATUS "pkg-config: ${flags}")
# pkg-config hands back the prefix it found: it must be this install tree, not the build's prefix.
string(FIND "${flags}" "-L${PREFIX}/" at)
if(at EQUAL -1)
  message(FATAL_ERROR "pkg-config's -L does not point into ${PREFIX}: ${flags}")
endif()
separate_arguments(flag_list UNIX_COMMAND "${flags}")
execute_process(COMMAND ${CXX} ${CONSUMER_DIR}/${SOURCE} -o ${WORK_DIR}/consumer ${flag_list}
                        -Wl,-rpath,${PREFIX}/${LIBDIR}
                RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "compiling the pkg-config consumer failed (${rc}): ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${WORK_DIR}/consumer
                RESULT_VARIABLE rc OUTPUT_VARIABLE out)
message(STATUS "${out}")
if(NOT rc EQUAL 0 OR NOT out MATCHES "consumer ok")
  message(FATAL_ERROR "the pkg-config consumer did not run correctly (${rc}): ${out}")
endif()
