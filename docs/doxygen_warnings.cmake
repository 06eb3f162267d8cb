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
  string(REGEX MATCHALL "warning:" found "${warnings}")
  list(LENGTH found count)
  message(FATAL_ERROR "Doxygen reported ${count} warning(s) (document the names below, see "
                      "docs/Doxyfile.in):\n${warnings}")
endif()
message(STATUS "Doxygen: no warnings")
