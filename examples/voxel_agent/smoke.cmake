# Feeds three chats to the voxel agent and checks its replies: destroy the looked-at cube,
# undo it (the agent asks), confirm; the cube is back, so no cell differs from the start.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/voxel_agent_chats.txt "destroy that\nundo\nyes\n")
execute_process(COMMAND ${CMD} ${CONFIG} INPUT_FILE ${CMAKE_CURRENT_BINARY_DIR}/voxel_agent_chats.txt
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "voxel_agent exited ${rc}: ${err}")
endif()
if(NOT out MATCHES "undo the last destroy" OR NOT out MATCHES "0 cells changed")
  message(FATAL_ERROR "unexpected output:\n${out}")
endif()
