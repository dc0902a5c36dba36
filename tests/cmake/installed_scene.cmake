# The installed habitat agent finds its default apartment in the install tree, relative to where
# the tree is: `<prefix>/bin/droidlet serve --agent habitat` (no DROIDLET_SCENE_DIR) must say it
# uses <prefix>/<datadir>/droidlet/scenes, and again after the whole tree is moved elsewhere.
#   cmake -DPREFIX=... -DDATADIR=share -DWORK_DIR=... -P installed_scene.cmake
function(expect_scene_in prefix)
  file(REAL_PATH ${prefix}/${DATADIR}/droidlet/scenes want)
  foreach(f apartment.obj apartment.mtl)
    if(NOT EXISTS ${want}/${f})
      message(FATAL_ERROR "the install tree lacks ${DATADIR}/droidlet/scenes/${f}")
    endif()
  endforeach()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DROIDLET_SCENE_DIR --unset=LD_LIBRARY_PATH
                          ${prefix}/bin/droidlet serve --agent habitat --port 0 --steps 1
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${prefix}/bin/droidlet serve --agent habitat failed (${rc}):\n${out}\n${err}")
  endif()
  string(FIND "${out}" "habitat: the apartment scene from ${want}\n" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${prefix}/bin/droidlet did not take the apartment from ${want}:\n${out}\n${err}")
  endif()
  message(STATUS "${prefix}: ${out}")
endfunction()

expect_scene_in(${PREFIX})
# A moved tree: nothing in it names the prefix it was installed into.
set(moved ${WORK_DIR}/moved_prefix)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
execute_process(COMMAND cp -a ${PREFIX} ${moved} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "cp -a ${PREFIX} ${moved} failed (${rc})")
endif()
expect_scene_in(${moved})
file(REMOVE_RECURSE ${WORK_DIR})
