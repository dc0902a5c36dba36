# The dashboard's browser tests: one CTest case per test_*.mjs, run by Node against the built
# `droidlet serve` in Debian's headless Chromium. They need node, chromium and the pinned
# playwright-core (`npm ci` here; the launcher's `./droidlet test` runs it when missing).
find_program(DROIDLET_NODE_EXECUTABLE node)
find_program(DROIDLET_CHROMIUM_EXECUTABLE NAMES chromium chromium-browser)
file(GLOB DROIDLET_BROWSER_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/test_*.mjs)
if(DROIDLET_NODE_EXECUTABLE AND DROIDLET_CHROMIUM_EXECUTABLE AND TARGET droidlet_cli)
  foreach(script ${DROIDLET_BROWSER_TESTS})
    get_filename_component(name ${script} NAME_WE)
    set(test_name "dashboard browser: ${name}")
    add_test(NAME "${test_name}" COMMAND ${DROIDLET_NODE_EXECUTABLE} ${script})
    set_tests_properties("${test_name}" PROPERTIES
      TIMEOUT 240
      RESOURCE_LOCK dashboard_browser
      ENVIRONMENT "DROIDLET_BIN=$<TARGET_FILE:droidlet_cli>;DROIDLET_CHROMIUM=${DROIDLET_CHROMIUM_EXECUTABLE};DROIDLET_ARTIFACTS_DIR=${PROJECT_BINARY_DIR}/artifacts/dashboard;DROIDLET_TOKEN=")
  endforeach()
else()
  message(STATUS "dashboard browser tests: off (needs node and chromium)")
endif()
