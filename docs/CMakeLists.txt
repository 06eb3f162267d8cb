# The API reference: Doxygen over the public headers (docs/Doxyfile.in), as HTML in
# TESSERA_DOCS_OUTPUT/html by `cmake --build <build> --target docs`, and the CTest test
# doxygen_warnings, which fails on any Doxygen warning (an undocumented public name, a broken
# doc command). Both only where Doxygen is installed (scripts/setup.sh installs it).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "Doxygen not found: no docs target, no doxygen_warnings test")
  return()
endif()

set(TESSERA_DOCS_OUTPUT ${CMAKE_CURRENT_BINARY_DIR} CACHE PATH
    "Where Doxygen writes the API reference (html/) and its warning log (warnings.log)")
configure_file(Doxyfile.in ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile @ONLY)

file(GLOB tessera_public_headers CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/raster/*.hpp ${PROJECT_SOURCE_DIR}/pipeline/*.hpp
     ${PROJECT_SOURCE_DIR}/shaders_cpp/*.hpp ${PROJECT_SOURCE_DIR}/scene/*.hpp)
add_custom_command(
  OUTPUT ${TESSERA_DOCS_OUTPUT}/html/index.html
  COMMAND ${CMAKE_COMMAND} -E make_directory ${TESSERA_DOCS_OUTPUT}
  COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
  DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile ${tessera_public_headers}
  COMMENT "Doxygen: API reference in ${TESSERA_DOCS_OUTPUT}/html"
  VERBATIM)
add_custom_target(docs DEPENDS ${TESSERA_DOCS_OUTPUT}/html/index.html)

add_test(NAME doxygen_warnings
         COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE} -DDOXYFILE=${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
                 -DOUTPUT=${TESSERA_DOCS_OUTPUT} -P ${CMAKE_CURRENT_SOURCE_DIR}/doxygen_warnings.cmake)
