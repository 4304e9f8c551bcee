#include "cluster.hpp"

#include <poll.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <utility>

#include "core/input_error.hpp"
#include "optimizer/job.hpp"
#include "service/chunk_messages.hpp"
#include "service/chunk_stream.hpp"
#include "service/mpi_link.hpp"
#include "service/stop_signals.hpp"

namespace deburr {

namespace {

// What a worker evaluates for: the problem of the job rank 0 sent last, and
// its threads' workspaces, one per thread, for every chunk of the job.
struct WorkerJob {
  Problem problem;
  std::vector<Workspace> workspaces;
};

std::unique_ptr<WorkerJob> build_job(const JobMessage& message) {
  const int threads = resolved_threads(message.threads);
  return std::make_unique<WorkerJob>(
      WorkerJob{make_problem(job_from_json(nlohmann::json::parse(message.job_json))),
                std::vector<Workspace>(static_cast<std::size_t>(threads))});
}

}  // namespace

Cluster::Cluster(int& argc, char**& argv) {
  if (!mpi::launched()) {
    ranks_.resize(1);  // this process alone: nobody to compare with
    return;
  }
  const RankIdentity self = this_rank(argc, argv);
  mpi::init(argc, argv);
  mpi_ = true;
  inbox_ = std::make_unique<mpi::Inbox>();
  rank_ = mpi::world_rank();
  const std::vector<char> all =
      mpi::gather(std::span(reinterpret_cast<const char*>(&self), sizeof self));
  if (rank_ == 0) {
    ranks_.resize(all.size() / sizeof(RankIdentity));
    std::memcpy(static_cast<void*>(ranks_.data()), all.data(), all.size());
    for (int r = 1; r < size() && !refusal_; ++r) refusal_ = rank_mismatch(ranks_[0], ranks_[r], r);
  } else {
    ranks_.resize(static_cast<std::size_t>(mpi::world_size()));
  }
}

bool Cluster::rank_alive(int rank) {
  if (process_fds_.empty()) process_fds_.assign(ranks_.size(), -1);
  int& fd = process_fds_[rank];
  if (fd == -1) {
    const ProcessIdentity owner = rank_owner(ranks_[rank]);
    if (!process_alive(owner)) return false;  // gone already, or its PID reused
    if (owner.host != rank_owner(ranks_[0]).host) {
      fd = -2;
    } else {
      // A pidfd names this very process, never a later one with its PID.
      fd = static_cast<int>(syscall(SYS_pidfd_open, static_cast<pid_t>(owner.pid), 0));
      if (fd < 0 || process_start_time(owner.pid) != owner.start) {
        if (fd >= 0) close(fd);
        fd = -1;
        return process_alive(owner);
      }
    }
  }
  if (fd == -2) return true;
  pollfd exited{fd, POLLIN, 0};
  return poll(&exited, 1, 0) == 0;  // readable once the process has exited
}

Cluster::~Cluster() {
  for (int fd : process_fds_) {
    if (fd >= 0) close(fd);
  }
  if (!mpi_ || finished_) return;
  inbox_.reset();
  if (lost_) mpi::abort(1);
  mpi::finalize();
}

void Cluster::check_ranks() const {
  if (refusal_) throw InputError(*refusal_);
}

int Cluster::serve() {
  StopSignals signals;  // mpirun passes SIGINT on as SIGTERM: cut the chunks at hand short
  try {
    std::unique_ptr<WorkerJob> job;
    mpi::Inbox inbox(0);
    mpi::PendingSends results;
    mpi::Backoff backoff;
    std::optional<mpi::Message> held;  // one a stream of chunks took in and left
    for (;;) {
      results.progress();
      std::optional<mpi::Message> message = held ? std::exchange(held, std::nullopt) : inbox.poll();
      if (!message) {
        backoff.wait();
        continue;
      }
      backoff.reset();
      if (message->tag == mpi::Tag::stop) {
        int status = 0;
        std::memcpy(&status, message->bytes.data(), std::min(sizeof status, message->bytes.size()));
        // Rank 0 stops in order only with every result taken in.
        while (!results.empty()) results.progress();
        finished_ = true;
        mpi::finalize();
        return status;
      }
      if (message->tag == mpi::Tag::job) {
        std::string error;
        try {
          job = build_job(unpack_job(message->bytes));
        } catch (const std::exception& e) {
          job.reset();
          error = e.what();
        }
        mpi::send(0, mpi::Tag::job_ready, error);
      } else if (message->tag == mpi::Tag::work && job) {
        // Every chunk that arrives while lanes are busy joins this one; a
        // message that is not a chunk ends it and is handled next.
        held = evaluate_chunks(job->problem, job->workspaces, unpack_work(message->bytes), inbox,
                               results, StopSignals::stop_requested());
      } else {
        throw std::runtime_error("a message out of step from rank 0");
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "deburr: rank %d: error: %s\n", rank_, e.what());
    mpi::abort(1);
  }
}

int Cluster::finish(int status) {
  if (!mpi_ || finished_) return status;
  finished_ = true;
  std::cout.flush();
  std::fflush(nullptr);
  if (lost_) mpi::abort(status);
  try {
    for (int r = 1; r < size(); ++r) {
      mpi::send(r, mpi::Tag::stop,
                std::span(reinterpret_cast<const char*>(&status), sizeof status));
    }
  } catch (const std::exception&) {
    mpi::abort(status);
  }
  inbox_.reset();
  mpi::finalize();
  return status;
}

}  // namespace deburr
