# The fixture of the install tests: `cmake --install BUILD_DIR --prefix PREFIX` into a fresh,
# non-default prefix, then checks what a consumer relies on: the config package and one .pc file
# per component, the headers, and that the core library needs none of the heavy libraries.
#   cmake -DBUILD_DIR=... -DPREFIX=... -DLIBDIR=lib -DDATADIR=share -DCOMPONENTS="sim;perception;..." -P install_tree.cmake
cmake_policy(SET CMP0057 NEW)  # if(... IN_LIST ...)
file(REMOVE_RECURSE ${PREFIX})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${PREFIX}
                RESULT_VARIABLE rc OUTPUT_QUIET)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cmake --install ${BUILD_DIR} --prefix ${PREFIX} failed (${rc})")
endif()
set(expected ${LIBDIR}/cmake/droidlet/droidletConfig.cmake ${LIBDIR}/cmake/droidlet/droidletConfigVersion.cmake
             ${LIBDIR}/cmake/droidlet/droidletComponents.cmake ${LIBDIR}/cmake/droidlet/droidletTargets.cmake
             ${LIBDIR}/pkgconfig/droidlet.pc include/droidlet/runtime/agent.hpp include/droidlet/core/version.hpp
             bin/droidlet)
if("dashboard" IN_LIST COMPONENTS)  # the habitat agent's default scene
  list(APPEND expected ${DATADIR}/droidlet/scenes/apartment.obj ${DATADIR}/droidlet/scenes/apartment.mtl)
endif()
foreach(c ${COMPONENTS})
  list(APPEND expected ${LIBDIR}/cmake/droidlet/droidlet_${c}Targets.cmake ${LIBDIR}/pkgconfig/droidlet-${c}.pc)
endforeach()
foreach(f ${expected})
  if(NOT EXISTS ${PREFIX}/${f})
    message(FATAL_ERROR "the install tree lacks ${f}")
  endif()
endforeach()
# The .pc files carry no absolute prefix: the tree can move.
file(GLOB pcs ${PREFIX}/${LIBDIR}/pkgconfig/*.pc)
foreach(pc ${pcs})
  file(STRINGS ${pc} prefix_line REGEX "^prefix=")
  if(NOT prefix_line MATCHES "^prefix=\\$\\{pcfiledir\\}/")
    message(FATAL_ERROR "${pc}: '${prefix_line}' is not relative to \${pcfiledir}")
  endif()
endforeach()
# The core library links none of the components' heavy libraries (shared builds: its DT_NEEDED).
file(GLOB core_lib ${PREFIX}/${LIBDIR}/libdroidlet.so.*.*)
if(core_lib)
  list(GET core_lib 0 core_lib)
  execute_process(COMMAND readelf -d ${core_lib} OUTPUT_VARIABLE dyn RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "readelf -d ${core_lib} failed (${rc})")
  endif()
  string(REGEX MATCHALL "\\(NEEDED\\)[^\n]*\\[[^]\n]+\\]" lines "${dyn}")
  set(needed "")
  foreach(l ${lines})
    string(REGEX REPLACE ".*\\[([^]]+)\\]$" "\\1" n "${l}")
    list(APPEND needed ${n})
  endforeach()
  foreach(n ${needed})
    if(n MATCHES "opencv|assimp|fcl|ccd|boost|droidlet_")
      message(FATAL_ERROR "the core library needs a component's library: ${n}")
    endif()
  endforeach()
  message(STATUS "libdroidlet needs: ${needed}")
endif()
message(STATUS "installed into ${PREFIX}")
