file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(tessera_bench ${bench_sources})
target_link_libraries(tessera_bench PRIVATE tessera_scene benchmark::benchmark)
