# cmake -DCOMPILER=c++ -DFLAGS_FILE=compile_flags.cmake -DSOURCE=case.cpp -P expect_compile.cmake
#
# Compiles SOURCE with -fsyntax-only and checks the outcome its `// expect-error: TEXT` or
# `// expect: compiles` line asks for (see CMakeLists.txt here). TEXT is matched literally
# against the first line of the output that contains "error:".
include(${FLAGS_FILE})

file(STRINGS ${SOURCE} expect_error REGEX "^// expect-error: ")
file(STRINGS ${SOURCE} expect_compiles REGEX "^// expect: compiles$")
list(LENGTH expect_error n_error)
list(LENGTH expect_compiles n_compiles)
math(EXPR n "${n_error} + ${n_compiles}")
if(NOT n EQUAL 1)
  message(FATAL_ERROR "${SOURCE} needs exactly one `// expect-error: TEXT` or `// expect: compiles` line")
endif()

set(args -std=c++20 -fsyntax-only -Wall -Wextra -fdiagnostics-color=never -fno-diagnostics-show-caret)
foreach(dir IN LISTS TESSERA_INCLUDES)
  list(APPEND args -I${dir})
endforeach()
foreach(def IN LISTS TESSERA_DEFINES)
  list(APPEND args -D${def})
endforeach()
get_filename_component(source_dir ${SOURCE} DIRECTORY)
list(APPEND args -I${source_dir})

set(ENV{LC_ALL} C)
execute_process(COMMAND ${COMPILER} ${args} ${SOURCE} RESULT_VARIABLE result OUTPUT_VARIABLE output
                ERROR_VARIABLE output)

string(REGEX MATCHALL "[^\n]*error:[^\n]*" errors "${output}")
list(LENGTH errors error_count)

if(n_compiles EQUAL 1)
  if(NOT result EQUAL 0 OR NOT error_count EQUAL 0)
    message(FATAL_ERROR "expected ${SOURCE} to compile, but it did not (exit ${result}):\n${output}")
  endif()
  message(STATUS "compiles, as expected")
  return()
endif()

string(REGEX REPLACE "^// expect-error: " "" expected "${expect_error}")
if(result EQUAL 0)
  message(FATAL_ERROR "expected ${SOURCE} to fail with \"${expected}\", but it compiled:\n${output}")
endif()
if(error_count EQUAL 0)
  message(FATAL_ERROR "the compiler failed (exit ${result}) without an error line:\n${output}")
endif()
list(GET errors 0 first)
string(FIND "${first}" "${expected}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "expected the first error to say \"${expected}\"; it says\n  ${first}\n"
                      "full output:\n${output}")
endif()
message(STATUS "fails as expected (${error_count} error line(s)):\n  ${first}")
