find_package(benchmark REQUIRED)
find_package(fmt REQUIRED)

add_library(deburr_benchmark_support STATIC generation_one.cpp)
target_link_libraries(deburr_benchmark_support PUBLIC deburr_optimizer)

add_executable(deburr_benchmarks
  job_benchmark.cpp
  optimizer_benchmark.cpp
  simulator_benchmark.cpp
  storage_benchmark.cpp
  training_benchmark.cpp
  workpieces_benchmark.cpp
)
target_link_libraries(deburr_benchmarks PRIVATE deburr_benchmark_support deburr_service benchmark::benchmark_main)
target_compile_options(deburr_benchmarks PRIVATE ${DEBURR_WARNINGS})

# One generation on the evaluator of this world: threads alone, or every MPI
# rank under mpirun (scripts/bench.sh runs both).
add_executable(deburr_mpi_benchmark mpi_benchmark.cpp)
target_link_libraries(deburr_mpi_benchmark PRIVATE deburr_benchmark_support deburr_service fmt::fmt)
target_compile_options(deburr_mpi_benchmark PRIVATE ${DEBURR_WARNINGS})
