find_package(benchmark REQUIRED)

add_executable(deburr_benchmarks
  optimizer_benchmark.cpp
  simulator_benchmark.cpp
  storage_benchmark.cpp
  training_benchmark.cpp
)
target_link_libraries(deburr_benchmarks PRIVATE deburr_core deburr_storage benchmark::benchmark_main)
target_compile_options(deburr_benchmarks PRIVATE ${DEBURR_WARNINGS})
