# libFuzzer targets for the image readers (option LC3_BUILD_FUZZERS, Clang
# only): fuzz_read_nrrd, fuzz_read_nifti, fuzz_read_inr, fuzz_read_metaimage,
# fuzz_read_vtk, all built by the target lc3_fuzzers. Seeds: make_seeds.py.
# Run: build/bin/fuzz_read_nrrd -max_total_time=20 SEED_DIR
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "LC3_BUILD_FUZZERS needs Clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
add_custom_target(lc3_fuzzers)
set(formats nrrd nifti inr metaimage vtk)
set(index 1)
foreach(format ${formats})
  set(name fuzz_read_${format})
  add_executable(${name} fuzz_read_image.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/include)
  target_link_libraries(${name} PRIVATE ZLIB::ZLIB)
  target_compile_definitions(${name} PRIVATE LC3_FUZZ_FORMAT=${index})
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(lc3_fuzzers ${name})
  math(EXPR index "${index} + 1")
endforeach()
