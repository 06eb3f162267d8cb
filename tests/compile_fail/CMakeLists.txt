# Compile-time diagnostics: every *.cpp here is one CTest test, compile_fail.<name>, that
# compiles the file alone (-fsyntax-only, a second or two) with tessera_pipeline's include
# directories and definitions. A file with a line `// expect-error: TEXT` must fail to compile
# and its first error must contain TEXT (the static_assert message in words); a file with
# `// expect: compiles` must compile without errors (the control that catches a broken harness).

file(GLOB compile_fail_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)

# The compiler flags as the build has them, written at generate time.
set(flags_file ${CMAKE_CURRENT_BINARY_DIR}/compile_flags-$<CONFIG>.cmake)
file(GENERATE OUTPUT ${flags_file} CONTENT
"set(TESSERA_INCLUDES \"$<TARGET_PROPERTY:tessera_pipeline,INTERFACE_INCLUDE_DIRECTORIES>\")
set(TESSERA_DEFINES \"$<TARGET_PROPERTY:tessera_pipeline,INTERFACE_COMPILE_DEFINITIONS>\")
")

foreach(source ${compile_fail_sources})
  get_filename_component(name ${source} NAME_WE)
  add_test(NAME compile_fail.${name}
           COMMAND ${CMAKE_COMMAND} -DCOMPILER=${CMAKE_CXX_COMPILER} -DFLAGS_FILE=${flags_file}
                   -DSOURCE=${source} -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_compile.cmake)
  set_tests_properties(compile_fail.${name} PROPERTIES LABELS compile_fail TIMEOUT 120)
endforeach()
