# A project outside the source tree that uses an installed Lattice Cleaving 3:
#   cmake -S test/downstream -B build-downstream -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.16)
project(LatticeCleaving3Downstream LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
find_package(LatticeCleaving3 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE LatticeCleaving3::LatticeCleaving3)
