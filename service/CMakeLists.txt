# deburr_service: the run lifecycle every front end shares (training new and
# resumed runs, refinement, scoring and explaining rules, scoring batches),
# the evaluator factory, and the MPI world with its evaluator.
find_package(MPI REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)

add_library(deburr_service
  batch_queue.cpp
  batch_scoring.cpp
  batch_worker.cpp
  chunk_messages.cpp
  chunk_stream.cpp
  cluster.cpp
  evaluator_factory.cpp
  lease_keeper.cpp
  mpi_evaluator.cpp
  mpi_link.cpp
  process_identity.cpp
  rank_identity.cpp
  refinement_service.cpp
  rule_analysis.cpp
  run_lookup.cpp
  stop_signals.cpp
  held_out_scoring.cpp
  stored_generations.cpp
  training_service.cpp
)
deburr_include_root(deburr_service service)
target_link_libraries(deburr_service
  PUBLIC deburr_storage deburr_optimizer
  PRIVATE MPI::MPI_CXX fmt::fmt spdlog::spdlog ${CMAKE_DL_LIBS})
target_compile_definitions(deburr_service PRIVATE DEBURR_VERSION="${PROJECT_VERSION}")
target_compile_options(deburr_service PRIVATE ${DEBURR_WARNINGS})
