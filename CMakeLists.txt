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

add_compile_options(-Wall -Wextra)
if(TESSERA_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(TESSERA_TSAN)
  if(TESSERA_SANITIZE)
    message(FATAL_ERROR "TESSERA_TSAN and TESSERA_SANITIZE cannot be combined")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(glm CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# D3D11 conventions for all of GLM: left-handed, clip z in [0, w].
add_library(tessera_glm INTERFACE)
target_link_libraries(tessera_glm INTERFACE glm::glm)
target_compile_definitions(tessera_glm INTERFACE GLM_FORCE_LEFT_HANDED GLM_FORCE_DEPTH_ZERO_TO_ONE
                                                  GLM_FORCE_XYZW_ONLY)

# One library per folder; dependencies point one way: raster <- pipeline <- shaders_cpp <- scene <- apps.
# A folder of headers only becomes an interface library.
function(tessera_folder_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

tessera_folder_library(tessera_raster raster tessera_glm Threads::Threads)
tessera_folder_library(tessera_pipeline pipeline tessera_raster)
tessera_folder_library(tessera_shaders shaders_cpp tessera_pipeline)
tessera_folder_library(tessera_scene scene tessera_shaders PkgConfig::STB)

file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
add_executable(tessera ${app_sources})
target_link_libraries(tessera PRIVATE tessera_scene CLI11::CLI11 nlohmann_json::nlohmann_json)

if(TESSERA_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TESSERA_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()

# The viewer (`tessera view`): an SDL2 window and a Dear ImGui panel. Debian ships ImGui's core
# as libimgui.a and its SDL platform backend as source, compiled here into the executable; the
# tests take the ImGui renderer (apps/imgui_renderer.cpp) to test it without a window.
find_package(SDL2 CONFIG REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)
set(TESSERA_IMGUI_BACKENDS /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Where Debian's libimgui-dev keeps the backend sources (imgui_impl_sdl.cpp)")
find_path(TESSERA_IMGUI_BACKEND_INCLUDE imgui_impl_sdl.h PATH_SUFFIXES imgui/backends REQUIRED)
target_sources(tessera PRIVATE ${TESSERA_IMGUI_BACKENDS}/imgui_impl_sdl.cpp)
target_include_directories(tessera PRIVATE ${TESSERA_IMGUI_BACKEND_INCLUDE})
target_link_libraries(tessera PRIVATE SDL2::SDL2 PkgConfig::IMGUI)
if(TARGET tessera_tests)
  target_sources(tessera_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/apps/imgui_renderer.cpp)
  target_link_libraries(tessera_tests PRIVATE PkgConfig::IMGUI)
endif()
