# One Google Benchmark executable per benchmark/*.cpp (only with
# -DLC3_BUILD_BENCHMARKS=ON).
find_package(benchmark REQUIRED)
file(GLOB LC3_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${LC3_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  lc3_add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    LC3_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    LC3_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/data")
endforeach()
