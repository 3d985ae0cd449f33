cmake_minimum_required(VERSION 3.20)
# C is needed: FindHDF5 runs a C test compile.
project(interlock VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
add_compile_options(-Wall -Wextra)

option(INTERLOCK_BUILD_TESTS "Build the Catch2 tests" ON)
option(INTERLOCK_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenMP REQUIRED)

include(CTest)

add_subdirectory(core)
add_subdirectory(gridgen)
add_subdirectory(clumpgen)
add_subdirectory(solver)

if(INTERLOCK_BUILD_TESTS)
  find_package(Catch2 REQUIRED)
  include(Catch)
  add_subdirectory(tests)
endif()
if(INTERLOCK_BUILD_BENCH)
  add_subdirectory(bench)
endif()
