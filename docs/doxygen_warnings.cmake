# The doxygen_warnings test: runs Doxygen with the configured Doxyfile and fails, printing them,
# if it wrote any warning to OUTPUT/warnings.log (WARN_LOGFILE). Run by CTest as
#   cmake -DDOXYGEN=<doxygen> -DDOXYFILE=<build>/docs/Doxyfile -DOUTPUT=<dir> -P doxygen_warnings.cmake
set(log ${OUTPUT}/warnings.log)
file(MAKE_DIRECTORY ${OUTPUT})
file(REMOVE ${log})
execute_process(COMMAND ${DOXYGEN} ${DOXYFILE} RESULT_VARIABLE result)
if(NOT result EQUAL 0)
  message(FATAL_ERROR "doxygen failed (exit status ${result})")
endif()
if(NOT EXISTS ${log})
  message(FATAL_ERROR "doxygen wrote no warning log at ${log}")
endif()
file(READ ${log} warnings)
if(NOT warnings STREQUAL "")
  # The log as Doxygen wrote it (message() would rewrap its lines), then the verdict.
  execute_process(COMMAND ${CMAKE_COMMAND} -E cat ${log})
  string(REGEX MATCHALL "warning:" found "${warnings}")
  list(LENGTH found count)
  message(FATAL_ERROR "Doxygen reported ${count} warning(s), above: document the public names "
                      "they list with /// comments (docs/Doxyfile.in has the settings)")
endif()
message(STATUS "Doxygen: no warnings")
