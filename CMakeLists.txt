cmake_minimum_required(VERSION 3.25)
project(Tessera VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(TESSERA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TESSERA_TSAN "Build with ThreadSanitizer (not together with TESSERA_SANITIZE)" OFF)
option(TESSERA_TESTS "Build the Catch2 test suite" ON)
option(TESSERA_BENCH "Build the Google Benchmark microbenchmarks" ON)
option(TESSERA_EXAMPLES "Build the example programs (examples/) and their tests" ON)
option(TESSERA_WERROR "Treat compiler warnings as errors (scripts/test.sh, and so CI, turns it on)" OFF)
option(TESSERA_FUZZ "Build the libFuzzer targets (fuzz/) and their CTest smoke runs; clang only" OFF)

add_compile_options(-Wall -Wextra)
# GCC 12's -Wrestrict misfires on std::string's operator+ once inlined at -O2 (GCC bug 105329):
# "accessing 9223372036854775810 or more bytes" inside char_traits::copy. Off for GCC 12 only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12
   AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(TESSERA_WERROR)
  add_compile_options(-Werror)
endif()
# Loops and jump targets on 32-byte boundaries: the lane kernels' speed moved by up to a sixth
# with changes elsewhere in the code (their placement), and this alignment measured back at the
# best placement (docs/benchmarks.md, 2026-12-24 evening).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options(-falign-loops=32 -falign-jumps=32)
endif()
# The sanitizer flags, kept in variables: the install test (examples/) builds an outside project
# against the installed, instrumented libraries with the same flags.
set(TESSERA_SANITIZER_COMPILE_FLAGS "")
set(TESSERA_SANITIZER_LINK_FLAGS "")
if(TESSERA_SANITIZE)
  set(TESSERA_SANITIZER_COMPILE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  set(TESSERA_SANITIZER_LINK_FLAGS -fsanitize=address,undefined)
endif()
if(TESSERA_TSAN)
  if(TESSERA_SANITIZE)
    message(FATAL_ERROR "TESSERA_TSAN and TESSERA_SANITIZE cannot be combined")
  endif()
  set(TESSERA_SANITIZER_COMPILE_FLAGS -fsanitize=thread -fno-omit-frame-pointer)
  set(TESSERA_SANITIZER_LINK_FLAGS -fsanitize=thread)
endif()
if(TESSERA_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TESSERA_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(TESSERA_SANITIZE OR TESSERA_TSAN)
    message(FATAL_ERROR "TESSERA_FUZZ brings its own sanitizers: not with TESSERA_SANITIZE or TESSERA_TSAN")
  endif()
  # Everything instrumented for coverage and checked by ASan and UBSan; clang 14 needs sized
  # deallocation switched on for C++20's library.
  set(TESSERA_SANITIZER_COMPILE_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer -fsized-deallocation)
  set(TESSERA_SANITIZER_LINK_FLAGS -fsanitize=address,undefined)
  # libFuzzer's convention: checks that only stop mutations (PNG CRCs) are skipped.
  add_compile_definitions(FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endif()
add_compile_options(${TESSERA_SANITIZER_COMPILE_FLAGS})
add_link_options(${TESSERA_SANITIZER_LINK_FLAGS})

find_package(glm CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
include(GNUInstallDirs)

# D3D11 conventions for all of GLM: left-handed, clip z in [0, w].
set(TESSERA_GLM_DEFINITIONS GLM_FORCE_LEFT_HANDED GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_XYZW_ONLY)
add_library(tessera_glm INTERFACE)
target_link_libraries(tessera_glm INTERFACE glm::glm)
target_compile_definitions(tessera_glm INTERFACE ${TESSERA_GLM_DEFINITIONS})
# Shaders compile in their users' translation units, so the flags that make one lane and N lanes
# give the same bits travel with the headers: no contraction of a * b + c into an FMA (which
# the AVX2 and AVX-512 kernels could do and one lane might not); -Wno-psabi quiets GCC's note on
# passing 32- and 64-byte vectors; -fno-math-errno lets sqrt of N lanes be one instruction
# (errno is never read; the results are IEEE's either way).
target_compile_options(tessera_glm INTERFACE -ffp-contract=off -fno-math-errno -Wno-psabi)
target_compile_features(tessera_glm INTERFACE cxx_std_20)  # every library's headers are C++20
set_target_properties(tessera_glm PROPERTIES EXPORT_NAME glm)

# One library per folder; dependencies point one way: raster <- pipeline <- shaders_cpp <- scene <- apps.
# A folder of headers only becomes an interface library. Its headers install to
# include/tessera/<folder>/, so that "raster/x.hpp" includes the same way in the tree and
# installed; `export_name` names it in the installed package (Tessera::<export_name>).
function(tessera_folder_library name folder export_name)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  set(include_dirs $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                   $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tessera>)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${include_dirs})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${include_dirs})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name})
  install(DIRECTORY ${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/tessera/${folder}
          FILES_MATCHING PATTERN "*.hpp")
endfunction()

tessera_folder_library(tessera_raster raster raster tessera_glm Threads::Threads)
tessera_folder_library(tessera_pipeline pipeline pipeline tessera_raster)
tessera_folder_library(tessera_shaders shaders_cpp shaders tessera_pipeline)
tessera_folder_library(tessera_scene scene scene tessera_shaders PkgConfig::STB)
# cmake --install: the libraries above as the CMake package Tessera (Tessera::tessera,
# Tessera::scene) and as pkg-config's tessera and tessera-scene.
include(cmake/TesseraInstall.cmake)

# The viewer (`tessera view`): an SDL2 window and a Dear ImGui panel, the only part of Tessera
# that needs them. On by default where both are found; off, every other command still builds and
# `tessera view` says how to get it (apps/view_unavailable.cpp).
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(SDL2 CONFIG QUIET)
find_package(ImGui QUIET)
if(SDL2_FOUND AND ImGui_FOUND)
  set(tessera_viewer_default ON)
else()
  set(tessera_viewer_default OFF)
endif()
option(TESSERA_VIEWER "Build `tessera view` (needs SDL2 and Dear ImGui: libsdl2-dev, libimgui-dev)"
       ${tessera_viewer_default})
if(TESSERA_VIEWER AND NOT (SDL2_FOUND AND ImGui_FOUND))
  message(FATAL_ERROR "TESSERA_VIEWER is ON but SDL2 or Dear ImGui (with its SDL backend source) was not "
                      "found: install libsdl2-dev and libimgui-dev, or configure with -DTESSERA_VIEWER=OFF")
elseif(NOT TESSERA_VIEWER)
  message(STATUS "Tessera: building without the viewer (TESSERA_VIEWER=OFF; it needs libsdl2-dev and libimgui-dev)")
endif()

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
if(TESSERA_VIEWER)
  list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/apps/view_unavailable.cpp)
else()
  list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/apps/view_command.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/apps/imgui_renderer.cpp
                               ${CMAKE_CURRENT_SOURCE_DIR}/apps/history_panel.cpp)
endif()
add_executable(tessera ${app_sources})
target_link_libraries(tessera PRIVATE tessera_scene CLI11::CLI11 nlohmann_json::nlohmann_json)
if(TESSERA_VIEWER)
  # ImGui's core is a library; its SDL platform backend is source, compiled into the command.
  target_sources(tessera PRIVATE ${ImGui_SDL_BACKEND_SOURCE})
  target_include_directories(tessera PRIVATE ${ImGui_SDL_BACKEND_INCLUDE_DIR})
  target_link_libraries(tessera PRIVATE SDL2::SDL2 PkgConfig::IMGUI)
endif()

if(TESSERA_TESTS OR TESSERA_FUZZ)
  enable_testing()
endif()
if(TESSERA_TESTS)
  add_subdirectory(tests)
endif()
if(TESSERA_FUZZ)
  add_subdirectory(fuzz)
endif()
add_subdirectory(docs)
if(TESSERA_EXAMPLES)
  add_subdirectory(examples)
endif()
if(TESSERA_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

