// Evaluation on every rank of the MPI world, behind the population-evaluator
// interface: rank 0 hands out chunks of tasks on demand (passes differ up to
// 50x in length, so a static split would idle the ranks that finish first),
// keeping three chunks in flight per worker, and evaluates tasks of the same
// queue (optimizer/task_queue.hpp) itself meanwhile, kLanes passes side by
// side per thread. Its first thread trades messages whenever one of its
// lanes takes a task: no thread of rank 0 waits for a wake-up while a worker
// waits for work. Each result is computed by the same deterministic pass
// wherever it runs, so results do not depend on ranks or threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <vector>

#include "core/simulator.hpp"
#include "optimizer/job.hpp"
#include "optimizer/population_evaluator.hpp"
#include "service/cluster.hpp"

namespace deburr {

class MpiEvaluator : public PopulationEvaluator {
 public:
  // Sends `job` to every worker, which builds its problem, and waits until
  // all have; and again before a batch if another evaluator sent its own
  // job meanwhile. threads: every rank's (0: each rank's OpenMP default). Once
  // `cancel` is set rank 0 starts and hands out nothing more and waits only
  // for the chunks in flight (which a worker cuts short when its own stop
  // signal arrives: mpirun signals every rank); the batch's results are then
  // incomplete (see ThreadPoolEvaluator).
  MpiEvaluator(Cluster& cluster, const Job& job, const Problem& problem, int threads,
               const std::atomic<bool>* cancel);

  // Sends `job` to every worker in place of the job it was made with, and
  // waits until all have built its problem, which the problem it was made
  // with (that it takes by reference) now is too.
  void send_job(const Job& job);

  // Throws RankLost when a worker is lost during the batch, or is stopped by
  // a signal that rank 0 does not get within half a second.
  void evaluate(std::span<const Genes> batch, std::span<EvaluationResult> results) override;

  int threads() const { return threads_[0]; }

  // Over every batch so far: the time rank 0's first thread spent trading
  // messages between its own passes (the part of coordination that does not
  // shrink with more ranks), and the chunks handed out.
  double trading_seconds() const { return trading_seconds_; }
  long chunks() const { return chunks_; }

 private:
  class Exchange;
  // Sends the job to every worker and waits until all have built it.
  void send_job();
  // Throws RankLost for a rank of this host that has exited.
  void check_alive(int rank) const;

  Cluster& cluster_;
  const Problem& problem_;
  std::vector<int> threads_;           // per rank, resolved
  std::vector<Workspace> workspaces_;  // one per thread of rank 0, for every batch
  const std::atomic<bool>* cancel_;
  int requested_threads_;  // as given: 0 lets each rank take its OpenMP default
  std::vector<char> job_message_;
  std::uint64_t job_ = 0;  // the cluster's number of the job last sent
  std::uint64_t batch_ = 0;
  double trading_seconds_ = 0;
  long chunks_ = 0;
};

}  // namespace deburr
