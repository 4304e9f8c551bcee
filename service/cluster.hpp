// The MPI world this process belongs to. Under mpirun or srun every rank runs
// the same command: rank 0 runs it (parsing, the database, the optimizer,
// all output) and the other ranks serve its evaluations until it ends the
// job. Without an MPI launcher the world is this process alone, and MPI is
// never initialised.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/input_error.hpp"
#include "service/rank_identity.hpp"

namespace deburr {

namespace mpi {
class Inbox;
}

// A worker rank died, was stopped by a signal, or stopped answering: the
// evaluation in flight cannot complete. One line, naming the rank.
class RankLost : public InputError {
 public:
  using InputError::InputError;
};

class Cluster {
 public:
  // Joins the world and exchanges the ranks' identities (a collective call:
  // every rank constructs its Cluster first thing).
  Cluster(int& argc, char**& argv);
  ~Cluster();
  Cluster(const Cluster&) = delete;
  Cluster& operator=(const Cluster&) = delete;

  int rank() const { return rank_; }
  int size() const { return static_cast<int>(ranks_.size()); }
  bool is_worker() const { return rank_ > 0; }

  // Rank 0: throws InputError, one line, when a rank cannot join because it
  // runs another binary, another libm or another command.
  void check_ranks() const;

  // Ranks > 0: evaluates rank 0's chunks until it ends the job; returns the
  // exit status rank 0 ended it with. An error here (a message out of
  // step) is one line on this rank's standard error, and aborts the job.
  int serve();

  // Rank 0: ends the job with exit status `status` and leaves MPI; returns
  // `status`. After a rank was lost the job is aborted instead (every rank
  // ends at once), since leaving MPI would wait for the lost rank.
  int finish(int status);

  // Rank 0 under MPI: the identities of every rank, in rank order (without
  // MPI, one empty identity).
  const std::vector<RankIdentity>& ranks() const { return ranks_; }

  // Rank 0: whether rank `rank` may still be running: false once a rank of
  // this host has exited; true for a rank on another host, which cannot be
  // looked at from here. Cheap (a process file descriptor polled), so it
  // can be asked often.
  bool rank_alive(int rank);

  // Rank 0: a rank is gone, out of step, or still holding work: finish()
  // must not wait for it.
  void mark_lost() { lost_ = true; }

  // Rank 0: the messages from the workers, kept across evaluators (a large
  // one may still be arriving), and a number for each batch of work, unique
  // in the job.
  mpi::Inbox& inbox() { return *inbox_; }
  std::uint64_t next_batch() { return ++batches_; }

  // Rank 0: the workers build the problem of the job sent them last. An
  // evaluator takes a number for each job it sends (unique in the world's
  // life), which is then the one they hold, so that evaluators of several
  // problems (training, validation) can take turns.
  std::uint64_t new_held_job() { return held_job_ = ++jobs_; }
  std::uint64_t held_job() const { return held_job_; }

 private:
  bool mpi_ = false;
  std::unique_ptr<mpi::Inbox> inbox_;
  std::uint64_t batches_ = 0;
  std::uint64_t jobs_ = 0, held_job_ = 0;
  std::vector<int> process_fds_;  // per rank: a pidfd, -1 for none yet, -2 for another host
  int rank_ = 0;
  std::vector<RankIdentity> ranks_;
  std::optional<std::string> refusal_;
  bool lost_ = false;
  bool finished_ = false;
};

}  // namespace deburr
