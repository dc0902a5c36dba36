# Numbered tutorials: one concept per file, each run by a CTest case that checks its output.
set(DROIDLET_TUTORIALS
  "t01_hello_agent|hello agent: 3 steps"
  "t02_custom_task|countdown finished after 3 steps"
  "t03_custom_perception|memory-free agent saw 2 red things"
  "t04_agent_from_json|built from JSON: fake mover \\+ 1 perception module.*unknown key rejected at perception\\[0\\]\\.config\\.colr"
  "t05_custom_mover|drove 2 m in [0-9]+ steps: succeeded.*mover contract: 0 failures"
  "t06_undoable_task|planted 3.*pulled up 3 flags.*after undo: 0 planted"
  "t07_dialogue_object|how many flags\\?.*sorry, how many\\?.*agent: ok.*still waiting after 50 steps: yes, planted 3"
  "t08_goto_task|after stop: paused.*move finished at \\(2\\.0, 1\\.0\\), body commands: move_absolute stop move_absolute.*refused move failed: .+"
  "t09_memory|the red cup is back at x = 1\\.5.*cubes to alice's left: 1, the one at x = 3: yes"
  "t10_simulated_worlds|voxel body: succeeded, agent at x = 1.*robot body: base yes, camera yes.*worlds: ok"
  "t11_perception_component|built from JSON: 1 perception module.*rejected: .*perception\\[0\\]\\.config\\.min_aera.*replayed 2 frames: 1 red thing"
  "t12_memory_backend|agent memory: MyMemory at db\\.local.*rejected: memory\\.config\\.ulr.*memory contract: 0 failures"
  "t13_dsl|preprocessed: build a 4 x 4 cube , do n't wait !.*tokens: 3.*resolved: has_name cube")
foreach(entry ${DROIDLET_TUTORIALS})
  string(REPLACE "|" ";" parts "${entry}")
  list(GET parts 0 name)
  list(GET parts 1 expect)
  add_executable(${name} tutorials/${name}.cpp)
  target_link_libraries(${name} PRIVATE droidlet::droidlet droidlet::testing)
  if(name STREQUAL "t10_simulated_worlds")
    target_link_libraries(${name} PRIVATE droidlet::sim droidlet::perception)  # components, not the core
  endif()
  if(name STREQUAL "t11_perception_component")
    target_link_libraries(${name} PRIVATE droidlet::perception)  # Recorder / Replayer
  endif()
  droidlet_set_warnings(${name})
  if(DROIDLET_BUILD_TESTS)
    add_test(NAME "tutorial: ${name}" COMMAND ${name})
    set_tests_properties("tutorial: ${name}" PROPERTIES PASS_REGULAR_EXPRESSION "${expect}")
  endif()
endforeach()

# The voxel-world example agent: a config file and chats on standard input.
add_executable(voxel_agent voxel_agent/main.cpp)
target_link_libraries(voxel_agent PRIVATE droidlet::agents)
target_include_directories(voxel_agent PRIVATE ${PROJECT_SOURCE_DIR}/include)
droidlet_set_warnings(voxel_agent)
if(DROIDLET_BUILD_TESTS)
  add_test(NAME "example: voxel agent destroys, undoes and restores"
           COMMAND ${CMAKE_COMMAND} -DCMD=$<TARGET_FILE:voxel_agent>
                   -DCONFIG=${CMAKE_CURRENT_SOURCE_DIR}/voxel_agent/voxel_agent.json
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/voxel_agent/smoke.cmake)
endif()

# The robot example agents: a world JSON file on the command line, chats from stdin or --chat.
foreach(robot locobot habitat)
  add_executable(${robot}_agent locobot_agent/main.cpp)
  target_link_libraries(${robot}_agent PRIVATE droidlet::agents)
  droidlet_set_warnings(${robot}_agent)
endforeach()
target_compile_definitions(habitat_agent PRIVATE DROIDLET_HABITAT=1)
if(DROIDLET_BUILD_TESTS)
  add_test(NAME "example: locobot_agent answers and moves"
           COMMAND locobot_agent ${CMAKE_CURRENT_SOURCE_DIR}/locobot_agent/config/world.json
                   --chat "what colour is the chair" --chat "go forward 2 meters")
  set_tests_properties("example: locobot_agent answers and moves" PROPERTIES
                       PASS_REGULAR_EXPRESSION "agent: [^\n]*red.*\\[idle\\] at \\(-?0\\.0[0-9], (1\\.99|2\\.0[0-9])\\)")
  add_test(NAME "example: habitat_agent answers and moves"
           COMMAND habitat_agent ${CMAKE_CURRENT_SOURCE_DIR}/habitat_agent/config/world.json
                   --chat "what colour is the vase" --chat "turn left 90 degrees")
  set_tests_properties("example: habitat_agent answers and moves" PROPERTIES
                       PASS_REGULAR_EXPRESSION "agent: [^\n]*white.*\\[idle\\] at \\(2\\.00, 1\\.00\\) yaw 1\\.57")
endif()
