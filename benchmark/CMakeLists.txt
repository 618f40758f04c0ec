# One executable per benchmark/*.cpp (only with -DLC3_BUILD_BENCHMARKS=ON).
# bench_*.cpp are Google Benchmark programs (they define their own
# BENCHMARK_MAIN and link benchmark::benchmark); the others, e.g.
# benchmark_cleaving.cpp, are plain programs with their own main().
# The peer suite (issue #6, scripts/benchmark_peers.sh): peer_mesh3 (CGAL
# Mesh_3 + ImageIO; one heavy translation unit: ~45 s and 3.3 GB to
# compile), peer_tetgen (TetGen 1.5, -ltet), fem_compare (Eigen),
# peer_cleave and mesh_report.
find_package(benchmark REQUIRED)
file(GLOB LC3_BENCHMARK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(source ${LC3_BENCHMARK_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  lc3_add_executable(${name} ${source})
  if(name MATCHES "^bench_")
    target_link_libraries(${name} PRIVATE benchmark::benchmark)
  endif()
  target_compile_definitions(${name} PRIVATE
    LC3_SHARED_DATA_DIR="${CMAKE_SOURCE_DIR}/../shared/data"
    LC3_TEST_DATA_DIR="${CMAKE_SOURCE_DIR}/test/data")
endforeach()

if(TARGET peer_mesh3)
  find_package(CGAL REQUIRED COMPONENTS ImageIO)
  target_link_libraries(peer_mesh3 PRIVATE CGAL::CGAL CGAL::CGAL_ImageIO)
endif()
if(TARGET peer_tetgen)
  find_library(LC3_TETGEN_LIBRARY NAMES tet REQUIRED)
  target_link_libraries(peer_tetgen PRIVATE ${LC3_TETGEN_LIBRARY})
endif()
if(TARGET fem_compare)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  target_link_libraries(fem_compare PRIVATE Eigen3::Eigen)
endif()
