# cmake -DCOMMAND=<program> [-DARG=<argument>] -DEXPECT=<regex> -P expect_error.cmake: passes
# when the program (with the argument, if given) exits with status 1 (not 0, not a signal) and
# its stderr matches EXPECT.
execute_process(COMMAND ${COMMAND} ${ARG} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status STREQUAL "1")
  message(FATAL_ERROR "${COMMAND}: exit status '${status}', expected 1\nstdout: ${out}\nstderr: ${err}")
endif()
if(NOT err MATCHES "${EXPECT}")
  message(FATAL_ERROR "${COMMAND}: stderr does not match '${EXPECT}':\n${err}")
endif()
message(STATUS "exit status 1, stderr: ${err}")
