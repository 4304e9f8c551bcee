// The one place that builds population evaluators: this process's threads,
// or every rank of the MPI world. Front ends choose a backend; the service
// asks the factory, and nothing else constructs an evaluator.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "optimizer/job.hpp"
#include "optimizer/population_evaluator.hpp"
#include "service/cluster.hpp"

namespace deburr {

// Where a made evaluator runs.
struct EvaluatorInfo {
  Backend backend = Backend::threads;  // threads or mpi, never automatic
  int ranks = 1;
  int threads = 1;  // rank 0's (each rank's, unless a rank has fewer cores for threads = 0)

  std::string text() const;  // "2 thread(s)", "3 ranks x 2 thread(s)"
};

class MpiEvaluator;  // service/mpi_evaluator.hpp

struct Evaluator {
  std::unique_ptr<PopulationEvaluator> evaluator;
  EvaluatorInfo info;
  MpiEvaluator* mpi = nullptr;  // `evaluator`, when it runs on the MPI ranks

  // Says that the problem the evaluator was made with (which it evaluates by
  // reference) is now made from `job`, as between the epochs of a
  // resampling run: MPI workers build it again from `job`.
  void problem_changed(const Job& job);
};

class EvaluatorFactory {
 public:
  // Without a cluster, or on a world of one rank, only threads.
  explicit EvaluatorFactory(Cluster* cluster = nullptr) : cluster_(cluster) {}

  // automatic: mpi on a world of more than one rank, else threads. mpi on a
  // world of one rank is threads: there is nobody to hand work to.
  Backend resolve(Backend requested) const;

  // An evaluator of `problem` (made from `job`, which MPI workers rebuild it
  // from) on `threads` per rank (0: one per core). Once `cancel` (if given)
  // is set, the batch in flight stops within the passes in flight.
  Evaluator make(const Job& job, const Problem& problem, Backend backend, int threads,
                 const std::atomic<bool>* cancel = nullptr) const;

 private:
  Cluster* cluster_;
};

}  // namespace deburr
