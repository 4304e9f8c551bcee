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
option(DEBURR_BUILD_FUZZERS "Build the libFuzzer targets (clang only)" OFF)

# Results must be bit-identical on every machine: no FMA contraction, no
# fast-math, no CPU-specific code generation in the default build.
# The libraries are position-independent (the Python module links them), and
# GCC would then keep every exported function callable through a symbol
# another library may replace, so it would not inline one into its caller in
# the same file: the rule inference took 72 ns a control step instead of 41.
# Nothing here is ever replaced that way; inlining leaves results unchanged.
add_compile_options(-ffp-contract=off -fno-semantic-interposition)

# Each library, the program and the tests compile as a few "unity" units of
# up to 8 source files each, unless -DCMAKE_UNITY_BUILD=OFF: the headers of
# CLI11, gtest, nlohmann-json and fmt are parsed and their inline code
# compiled once per unit, not once per file (CLI11's took 7 s in each file
# that included it). A fresh Release build with the tests took about 270 s
# on 2 cores and takes 160 s (docs/TESTING.md, "What CI costs").
# Results are unchanged: no flag that could change a floating-point result
# differs, and the tests compare them bit for bit.
if(NOT DEFINED CMAKE_UNITY_BUILD)
  set(CMAKE_UNITY_BUILD ON)
endif()
set(DEBURR_WARNINGS -Wall -Wextra -Wpedantic -Wshadow)

# Sanitized builds (scripts/sanitize.sh): "address" is AddressSanitizer with
# UndefinedBehaviorSanitizer, float-to-integer overflow included; "thread" is
# ThreadSanitizer. Every report ends the program.
set(DEBURR_SANITIZE "" CACHE STRING "Sanitizers: address (ASan + UBSan) or thread (TSan)")
if(DEBURR_SANITIZE STREQUAL "address")
  set(DEBURR_SANITIZER_FLAGS -fsanitize=address,undefined,float-cast-overflow)
elseif(DEBURR_SANITIZE STREQUAL "thread")
  set(DEBURR_SANITIZER_FLAGS -fsanitize=thread)
elseif(NOT DEBURR_SANITIZE STREQUAL "")
  message(FATAL_ERROR "DEBURR_SANITIZE is '${DEBURR_SANITIZE}': use address, thread or nothing")
endif()
if(DEBURR_SANITIZER_FLAGS)
  add_compile_options(${DEBURR_SANITIZER_FLAGS} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(${DEBURR_SANITIZER_FLAGS})
endif()

# The fuzz build (scripts/fuzz.sh): every library is instrumented for libFuzzer
# and built with AddressSanitizer and UBSan, which abort at the first report.
if(DEBURR_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DEBURR_BUILD_FUZZERS needs clang, e.g. -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The layers point one way: cli (and python) -> api -> service -> storage and
# optimizer, each of which -> core alone.
# A library's headers are reachable only through its own include root (a
# folder in the build tree holding one link, to the library's folder), and a
# target sees the roots of itself and of what it links: core cannot include
# optimizer/..., storage cannot include optimizer/... or service/..., and so
# on (tests/scripts/layers_test.py checks it).
function(deburr_include_root target folder)
  set(root "${PROJECT_BINARY_DIR}/include-roots/${folder}")
  file(MAKE_DIRECTORY "${root}")
  file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${folder}" "${root}/${folder}" SYMBOLIC)
  target_include_directories(${target} PUBLIC "${root}")
endfunction()

add_subdirectory(core)
add_subdirectory(optimizer)
add_subdirectory(storage)
add_subdirectory(service)
add_subdirectory(api)
add_subdirectory(cli)

if(DEBURR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)  # after enable_testing(): it registers its tests
if(DEBURR_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(DEBURR_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
