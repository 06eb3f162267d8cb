# The install test (CTest `install`, registered by examples/CMakeLists.txt): run as
#   cmake -DBUILD_DIR=... -DEXAMPLES_DIR=... -DTESTS_DIR=... -DWORK_DIR=... -DLIBDIR=...
#         -DGENERATOR=... -DMAKE_PROGRAM=... -DCXX_COMPILER=... -DBUILD_TYPE=...
#         -DSANITIZER_COMPILE_FLAGS=... -DSANITIZER_LINK_FLAGS=... -DPKG_CONFIG=...
#         -P cmake/TesseraInstallTest.cmake
# 1. cmake --install BUILD_DIR --prefix WORK_DIR/prefix, and checks the layout;
# 2. configures EXAMPLES_DIR as an outside project against that prefix only (find_package(Tessera))
#    with the build's compiler, generator, build type and sanitizer flags, and builds the three
#    examples (only them: not its compare_png, nor its tests);
# 3. builds compare_png by hand with pkg-config's tessera-scene flags;
# 4. runs each example and compares its PNG with examples/reference/<name>.png.
cmake_minimum_required(VERSION 3.25)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status STREQUAL "0")
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "install test: ${what} failed (${status}):\n${command}\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok")
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

set(prefix ${WORK_DIR}/prefix)
set(outside ${WORK_DIR}/build)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})

# 1. Install.
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/tessera/raster/surface.hpp include/tessera/pipeline/pipeline.hpp
             include/tessera/shaders_cpp/shader_common.hpp include/tessera/scene/png_io.hpp
             ${LIBDIR}/libtessera_raster.a ${LIBDIR}/libtessera_pipeline.a ${LIBDIR}/libtessera_scene.a
             ${LIBDIR}/cmake/Tessera/TesseraConfig.cmake ${LIBDIR}/cmake/Tessera/TesseraConfigVersion.cmake
             ${LIBDIR}/cmake/Tessera/TesseraTargets.cmake ${LIBDIR}/pkgconfig/tessera.pc
             ${LIBDIR}/pkgconfig/tessera-scene.pc)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "install test: ${file} is not installed under ${prefix}")
  endif()
endforeach()

# 2. The examples as an outside project; the prefix is the only place to find Tessera in.
set(make_program)
if(MAKE_PROGRAM)
  set(make_program -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
run("configure the examples against the installed package"
    ${CMAKE_COMMAND} -S ${EXAMPLES_DIR} -B ${outside} -G ${GENERATOR} ${make_program}
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix}
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF "-DCMAKE_CXX_FLAGS=${SANITIZER_COMPILE_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${SANITIZER_LINK_FLAGS}")
file(STRINGS ${outside}/CMakeCache.txt tessera_dir REGEX "^Tessera_DIR:")
if(NOT tessera_dir STREQUAL "Tessera_DIR:PATH=${prefix}/${LIBDIR}/cmake/Tessera")
  message(FATAL_ERROR "install test: the outside project found another Tessera: ${tessera_dir}")
endif()
set(examples cube tessellation fur)
list(TRANSFORM examples PREPEND example_ OUTPUT_VARIABLE targets)
run("build the examples against the package" ${CMAKE_COMMAND} --build ${outside} --target ${targets})

# 3. pkg-config: the flags of tessera-scene (which requires tessera, glm and stb) build compare_png.
set(ENV{PKG_CONFIG_PATH} ${prefix}/${LIBDIR}/pkgconfig)
run("pkg-config --cflags" ${PKG_CONFIG} --cflags tessera-scene)
separate_arguments(cflags UNIX_COMMAND "${run_output}")
run("pkg-config --libs" ${PKG_CONFIG} --libs tessera-scene)
separate_arguments(libs UNIX_COMMAND "${run_output}")
foreach(definition GLM_FORCE_LEFT_HANDED GLM_FORCE_DEPTH_ZERO_TO_ONE GLM_FORCE_XYZW_ONLY)
  if(NOT cflags MATCHES "-D${definition}")
    message(FATAL_ERROR "install test: tessera's Cflags lack -D${definition}: ${cflags}")
  endif()
endforeach()
separate_arguments(sanitizer_compile UNIX_COMMAND "${SANITIZER_COMPILE_FLAGS}")
separate_arguments(sanitizer_link UNIX_COMMAND "${SANITIZER_LINK_FLAGS}")
run("build compare_png with pkg-config's flags"
    ${CXX_COMPILER} -std=c++20 ${sanitizer_compile} ${cflags} -I${TESTS_DIR}
    ${EXAMPLES_DIR}/reference/compare_png.cpp -o ${WORK_DIR}/compare_png ${sanitizer_link} ${libs})

# 4. Run the outside build's examples and compare.
foreach(example IN LISTS examples)
  run("run example_${example}" ${outside}/example_${example} ${WORK_DIR}/${example}.png)
  run("compare with examples/reference/${example}.png"
      ${WORK_DIR}/compare_png ${WORK_DIR}/${example}.png ${EXAMPLES_DIR}/reference/${example}.png)
  message(STATUS "${run_output}")
endforeach()
