# deburr_optimizer: search strategies, population evaluators, jobs, the
# training loop and the workpiece generator.
find_package(OpenMP REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(fmt REQUIRED)

find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT_CXX REQUIRED IMPORTED_TARGET nlopt_cxx)

add_library(deburr_optimizer
  case_list.cpp
  case_spec.cpp
  cma_es.cpp
  constraints.cpp
  evolution_strategy.cpp
  job.cpp
  job_sweep.cpp
  nlopt_refiner.cpp
  population_evaluator.cpp
  random.cpp
  rule_influence.cpp
  task_queue.cpp
  toml_text.cpp
  training.cpp
  workpiece_generator.cpp
  workpiece_set.cpp
)
target_link_libraries(deburr_optimizer
  PUBLIC deburr_core nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus fmt::fmt PkgConfig::NLOPT_CXX)
deburr_include_root(deburr_optimizer optimizer)
target_compile_options(deburr_optimizer PRIVATE ${DEBURR_WARNINGS})
# Eigen's products stay on the calling thread: the OpenMP pool is the
# evaluator's, and results must not depend on threads.
target_compile_definitions(deburr_optimizer PRIVATE EIGEN_DONT_PARALLELIZE)
