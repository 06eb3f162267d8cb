find_package(Catch2 REQUIRED)
include(Catch)

# Every tests/*.cpp is one Catch2 translation unit of a single test binary.
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT TESSERA_VIEWER)
  list(REMOVE_ITEM test_sources ${CMAKE_CURRENT_SOURCE_DIR}/test_viewer.cpp)
endif()
add_executable(tessera_tests ${test_sources})
if(TESSERA_VIEWER)
  # The ImGui renderer is tested without a window, so without SDL.
  target_sources(tessera_tests PRIVATE ${PROJECT_SOURCE_DIR}/apps/imgui_renderer.cpp)
  target_link_libraries(tessera_tests PRIVATE PkgConfig::IMGUI)
endif()
target_link_libraries(tessera_tests PRIVATE tessera_scene Catch2::Catch2 nlohmann_json::nlohmann_json)
target_compile_definitions(tessera_tests PRIVATE
  TESSERA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" TESSERA_BINARY="$<TARGET_FILE:tessera>")
add_dependencies(tessera_tests tessera)
# --warn NoTests: a CTest entry whose name matches no test case (a ';' in a name splits it in
# CMake) fails instead of passing with nothing run.
catch_discover_tests(tessera_tests EXTRA_ARGS --warn NoTests)
add_subdirectory(compile_fail)
add_subdirectory(peer)

# A build that cannot find SDL2 or ImGui configures, builds and works (cmake/TesseraNoViewerTest.cmake).
add_test(NAME no_viewer
         COMMAND ${CMAKE_COMMAND}
                 -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/no-viewer-test
                 -DGENERATOR=${CMAKE_GENERATOR}
                 -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DWERROR=${TESSERA_WERROR}
                 -P ${PROJECT_SOURCE_DIR}/cmake/TesseraNoViewerTest.cmake)
set_tests_properties(no_viewer PROPERTIES LABELS no_viewer TIMEOUT 900)
