# Labels that `./droidlet test --sanitize ...` leaves out (ctest -LE), each for a reason:
#   install  the consumer projects are built by the system compiler without sanitizer flags and
#            cannot link a sanitized libdroidlet; they test packaging, not our code's memory use.
#   browser  headless Chromium drives the dashboard for minutes; the same HTTP routes and
#            WebSocket messages run under the sanitizers in the dashboard unit tests and the
#            json_message / annotation_routes fuzzers.
#   game     the Minetest server (not built by us) plays whole scenarios; the agent's side of the
#            game protocol runs under the sanitizers in the transport and minetest unit tests.
# Also multiplies every TIMEOUT by DROIDLET_TEST_TIMEOUT_SCALE (tests/CMakeLists.txt): a scaled
# limit, not a skip, for the instrumented builds. (The Catch2 cases are discovered at build time;
# the only ones with a TIMEOUT, the transport's, scale theirs where they are declared.)
# Run after every test of tests/ is defined (the game and browser cases come later in the file).
function(droidlet_label_sanitizer_exclusions)
  get_property(names DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS names)
    get_test_property("${t}" TIMEOUT limit)
    if(limit AND NOT DROIDLET_TEST_TIMEOUT_SCALE EQUAL 1)
      math(EXPR limit "${limit} * ${DROIDLET_TEST_TIMEOUT_SCALE}")
      set_tests_properties("${t}" PROPERTIES TIMEOUT ${limit})
    endif()
    if(t MATCHES "^install: ")
      set_tests_properties("${t}" PROPERTIES LABELS install)
    elseif(t MATCHES "^dashboard browser: ")
      set_tests_properties("${t}" PROPERTIES LABELS browser)
    elseif(t MATCHES "^minetest: ")
      set_tests_properties("${t}" PROPERTIES LABELS game)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER CALL droidlet_label_sanitizer_exclusions)
