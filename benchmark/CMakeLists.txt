# One executable per benchmark/*.cpp (only with -DLC3_BUILD_BENCHMARKS=ON).
# bench_*.cpp are Google Benchmark programs (they define their own
# BENCHMARK_MAIN and link benchmark::benchmark); the others, e.g.
# benchmark_cleaving.cpp, are plain programs with their own main().
# The peer suite (issue #6, scripts/benchmark_peers.sh): peers (our mesher,
# CGAL Mesh_3 + ImageIO and TetGen 1.5 in one program; one heavy translation
# unit: ~45 s and 3.3 GB to compile), fem_compare (Eigen) and mesh_report.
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

if(TARGET peers)
  find_package(CGAL REQUIRED COMPONENTS ImageIO)
  find_library(LC3_TETGEN_LIBRARY NAMES tet REQUIRED)
  target_link_libraries(peers PRIVATE CGAL::CGAL CGAL::CGAL_ImageIO ${LC3_TETGEN_LIBRARY})
  # Mesh_3's Parallel_tag (peers --mesher mesh3 --threads N): CGAL_LINKED_WITH_TBB.
  include(CGAL_TBB_support)
  target_link_libraries(peers PRIVATE CGAL::TBB_support)
  # The former programs' names, for the scripts that still call them
  # (scripts/benchmark_accuracy.sh, benchmark/accuracy_vs_size.py): links to
  # peers, which takes its mesher from its name. (A source tree synced
  # without deletions may still hold a former peer_*.cpp: then it is built
  # as before.)
  foreach(alias peer_cleave peer_mesh3 peer_tetgen)
    if(TARGET ${alias})
      target_link_libraries(${alias} PRIVATE CGAL::CGAL CGAL::CGAL_ImageIO ${LC3_TETGEN_LIBRARY})
    else()
      add_custom_target(${alias}
        COMMAND ${CMAKE_COMMAND} -E create_symlink peers ${alias}
        WORKING_DIRECTORY $<TARGET_FILE_DIR:peers> VERBATIM)
      add_dependencies(${alias} peers)
    endif()
  endforeach()
endif()
if(TARGET fem_compare)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  target_link_libraries(fem_compare PRIVATE Eigen3::Eigen)
endif()
