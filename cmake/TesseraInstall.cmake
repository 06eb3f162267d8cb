# What `cmake --install` puts in place, for projects that use Tessera as a library:
#
#   include/tessera/{raster,pipeline,shaders_cpp,scene}/*.hpp   (the include directory is
#                                                                include/tessera: "raster/x.hpp")
#   lib/libtessera_{raster,pipeline,scene}.a
#   lib/cmake/Tessera/TesseraConfig.cmake, TesseraConfigVersion.cmake, TesseraTargets*.cmake
#   lib/pkgconfig/tessera.pc, tessera-scene.pc
#
# CMake: find_package(Tessera REQUIRED) gives Tessera::tessera (raster, pipeline and the
# shaders_cpp headers, with glm, Threads and the GLM_FORCE_* definitions) and Tessera::scene
# (assets, meshes, camera, PNG in and out, the snowfield frame; needs stb). The folder libraries
# are exported too, as Tessera::raster, Tessera::pipeline, Tessera::shaders and Tessera::glm.
# Included from the top-level CMakeLists.txt after the folder libraries exist.
include(CMakePackageConfigHelpers)

# Tessera::tessera: everything below the scene. (`tessera` itself is the command's target.)
add_library(tessera_library INTERFACE)
target_link_libraries(tessera_library INTERFACE tessera_shaders)
set_target_properties(tessera_library PROPERTIES EXPORT_NAME tessera)
# The installed names in the build tree too, so that examples/ links the same targets whether it
# is built with the project or against the installed package.
add_library(Tessera::tessera ALIAS tessera_library)
add_library(Tessera::scene ALIAS tessera_scene)

set(tessera_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Tessera)
install(TARGETS tessera_glm tessera_raster tessera_pipeline tessera_shaders tessera_scene tessera_library
        EXPORT TesseraTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT TesseraTargets NAMESPACE Tessera:: DESTINATION ${tessera_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/TesseraConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake
                              INSTALL_DESTINATION ${tessera_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/TesseraConfigVersion.cmake
        DESTINATION ${tessera_cmake_dir})

# pkg-config. The prefix is found from the .pc file's own place (${pcfiledir}), so that
# `cmake --install --prefix DIR` into any prefix gives working files.
file(RELATIVE_PATH tessera_pc_to_prefix /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
string(REGEX REPLACE "/$" "" tessera_pc_to_prefix "${tessera_pc_to_prefix}")
list(TRANSFORM TESSERA_GLM_DEFINITIONS PREPEND -D OUTPUT_VARIABLE tessera_pc_definitions)
list(JOIN tessera_pc_definitions " " tessera_pc_definitions)
foreach(pc tessera tessera-scene)
  configure_file(${CMAKE_CURRENT_LIST_DIR}/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
