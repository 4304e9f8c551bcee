// deburr_mpi_benchmark: one real generation (the children of generation 1 of
// the paper's ES) evaluated again and again on the evaluator the service's
// factory makes for this world: this process's threads alone, or under
// mpirun every rank with its threads. Rank 0 prints the fastest repetition
// as one JSON object, with (under MPI) its time spent trading messages and
// the chunks handed out per generation; scripts/bench.sh compares the
// layouts.
//
//   deburr_mpi_benchmark --population P --threads T [--repetitions R]
#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <iostream>
#include <string>

#include "generation_one.hpp"
#include "optimizer/job.hpp"
#include "service/cluster.hpp"
#include "service/evaluator_factory.hpp"
#include "service/mpi_evaluator.hpp"

namespace {

int option(int argc, char** argv, const std::string& name, int fallback) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == name) return std::atoi(argv[i + 1]);
  }
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  deburr::Cluster cluster(argc, argv);
  if (cluster.is_worker()) return cluster.serve();
  const int population = option(argc, argv, "--population", 100);
  const int threads = option(argc, argv, "--threads", 1);
  // About two seconds of evaluations per layout at every population.
  const int repetitions = option(argc, argv, "--repetitions", std::max(5, 2000 / population));
  cluster.check_ranks();

  const deburr::Job job;
  const deburr::Problem problem = deburr::make_problem(job);
  const std::vector<deburr::Genes> batch = deburr::generation_one(problem, population);
  const deburr::EvaluatorFactory factory(&cluster);
  deburr::Evaluator made = factory.make(job, problem, deburr::Backend::automatic, threads);
  std::vector<deburr::EvaluationResult> results(batch.size());
  made.evaluator->evaluate(batch, results);  // warm-up
  double fastest = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    made.evaluator->evaluate(batch, results);
    fastest = std::min(
        fastest, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  // Rank 0's trading per generation, and the chunks, for the scaling model.
  double trading = 0, chunks = 0;
  if (const auto* mpi = dynamic_cast<const deburr::MpiEvaluator*>(made.evaluator.get())) {
    trading = mpi->trading_seconds() / (repetitions + 1);
    chunks = static_cast<double>(mpi->chunks()) / (repetitions + 1);
  }
  std::cout << fmt::format(
      "{{\"ranks\": {}, \"threads\": {}, \"population\": {}, \"evaluations\": {}, "
      "\"repetitions\": {}, \"seconds\": {:.9f}, \"trading_seconds\": {:.9f}, "
      "\"chunks\": {:.1f}}}\n",
      made.info.ranks, made.info.threads, population, batch.size(), repetitions, fastest, trading,
      chunks);
  return cluster.finish(0);
}
