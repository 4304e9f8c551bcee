cmake_minimum_required(VERSION 3.25)
project(deburr VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DEBURR_BUILD_TESTS "Build the test suite" ON)
option(DEBURR_BUILD_BENCHMARKS "Build the benchmarks" ON)

# Results must be bit-identical on every machine: no FMA contraction, no
# fast-math, no CPU-specific code generation in the default build.
add_compile_options(-ffp-contract=off)
set(DEBURR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(core)
add_subdirectory(optimizer)
add_subdirectory(storage)
add_subdirectory(cli)

if(DEBURR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DEBURR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
