# Fuzz harnesses (tests/fuzz/fuzz_NAME.cpp). With -DDROIDLET_FUZZ=ON (clang; `./droidlet fuzz`
# and `./droidlet test --sanitize address,undefined` configure build-asan so) each is also a
# libFuzzer binary fuzz_NAME. In every build they form one program, droidlet_fuzz_replay, and
# each harness replays its corpus (seeds plus every crash input kept in corpus/NAME/) as a ctest
# case.
set(DROIDLET_FUZZ_NAMES dsl_reader semantic_parser filters_query scenario agent_config annotation_routes
    coco_import json_message model_file)
include(${CMAKE_CURRENT_LIST_DIR}/sanitizer_labels.cmake)
option(DROIDLET_FUZZ "also build the libFuzzer harnesses fuzz_NAME (needs clang)" OFF)
set(fuzz_libs droidlet droidlet_testing ${DROIDLET_COMPONENT_TARGETS} SQLite::SQLite3 ${DROIDLET_PRIVATE_LIBS})
# The libFuzzer binaries come in addition to the replay program: `./droidlet fuzz` and
# `./droidlet test --sanitize address,undefined` share one clang ASan + UBSan build (build-asan),
# so CI compiles the library once for both.
# Harnesses of the core library link only it, so they can run before the components are built.
set(fuzz_core_only dsl_reader filters_query json_message model_file semantic_parser)
if(DROIDLET_FUZZ)
  foreach(name ${DROIDLET_FUZZ_NAMES})
    add_executable(fuzz_${name} ${CMAKE_CURRENT_LIST_DIR}/fuzz_${name}.cpp)
    target_compile_definitions(fuzz_${name} PRIVATE DROIDLET_LIBFUZZER)
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    if(name IN_LIST fuzz_core_only)
      target_link_libraries(fuzz_${name} PRIVATE droidlet SQLite::SQLite3 ${DROIDLET_PRIVATE_LIBS})
    else()
      target_link_libraries(fuzz_${name} PRIVATE ${fuzz_libs})
    endif()
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  endforeach()
endif()
set(fuzz_sources ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp)
foreach(name ${DROIDLET_FUZZ_NAMES})
  list(APPEND fuzz_sources ${CMAKE_CURRENT_LIST_DIR}/fuzz_${name}.cpp)
endforeach()
add_executable(droidlet_fuzz_replay ${fuzz_sources})
target_link_libraries(droidlet_fuzz_replay PRIVATE ${fuzz_libs})
target_include_directories(droidlet_fuzz_replay PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
droidlet_set_warnings(droidlet_fuzz_replay)
foreach(name ${DROIDLET_FUZZ_NAMES})
  add_test(NAME "fuzz: ${name} corpus replays" COMMAND droidlet_fuzz_replay ${name} ${CMAKE_CURRENT_LIST_DIR}/corpus/${name})
  set_tests_properties("fuzz: ${name} corpus replays" PROPERTIES TIMEOUT 300 PASS_REGULAR_EXPRESSION "inputs replayed")
endforeach()

# Crash safety of a file memory under kill -9 (not a fuzzer, but the same kind of hostile test).
add_executable(droidlet_crash_safety ${CMAKE_CURRENT_LIST_DIR}/crash_safety.cpp)
target_link_libraries(droidlet_crash_safety PRIVATE droidlet SQLite::SQLite3 Threads::Threads)
droidlet_set_warnings(droidlet_crash_safety)
add_test(NAME "reliability: a file memory keeps every reported write through 24 kill -9s" COMMAND droidlet_crash_safety 24)
set_tests_properties("reliability: a file memory keeps every reported write through 24 kill -9s" PROPERTIES
  TIMEOUT 300 PASS_REGULAR_EXPRESSION "every reported write survived")

# Batch modes never die on one record: three lines in (the second with invalid UTF-8 inside a
# word), three JSON lines out and exit 0.
if(TARGET droidlet_cli)
  add_test(NAME "reliability: parse --jsonl goes on after a line with invalid UTF-8"
           COMMAND sh -c "printf 'build a red cube\\nmove to the b\\377\\376x now\\ncome here\\n' | \"$<TARGET_FILE:droidlet_cli>\" parse --jsonl 2>/dev/null | grep -c dialogue_type | sed 's/^/records out: /'")
  set_tests_properties("reliability: parse --jsonl goes on after a line with invalid UTF-8" PROPERTIES
    PASS_REGULAR_EXPRESSION "records out: 3")
  # A short soak: RSS and memory nodes level off while chats and tasks keep coming.
  add_test(NAME "reliability: bench soak levels off" COMMAND droidlet_cli bench soak --steps 3000 --check)
  set_tests_properties("reliability: bench soak levels off" PROPERTIES TIMEOUT 600 PASS_REGULAR_EXPRESSION "RSS levels off")
endif()
