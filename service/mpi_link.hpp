// The MPI calls deburr makes, in one place: joining and leaving the world,
// the start-up exchange, and tagged messages of bytes between rank 0 and the
// workers. Each process calls them from its main thread only (on rank 0 the
// first thread of its OpenMP teams): MPI_THREAD_FUNNELED.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace deburr::mpi {

enum class Tag : int {
  job = 1,        // rank 0 -> worker: the job to evaluate for, and threads
  job_ready = 2,  // worker -> rank 0: empty, or why the job cannot be built
  work = 3,       // rank 0 -> worker: a chunk of tasks and their chromosomes
  result = 4,     // worker -> rank 0: the chunk's results
  stop = 5,       // rank 0 -> worker: the exit status; the worker leaves
};

struct Message {
  int source = 0;
  Tag tag = Tag::stop;
  std::vector<char> bytes;
};

// Whether an MPI launcher (mpirun, srun) started this process.
bool launched();

// MPI_Init_thread with MPI_THREAD_FUNNELED, and MPI_Finalize.
void init(int& argc, char**& argv);
void finalize();

int world_rank();
int world_size();

// Ends every rank of the job at once with `status` (MPI_Abort): for a job
// that cannot end in order, e.g. with a rank gone or out of step.
[[noreturn]] void abort(int status);

// Every rank's `mine`, in rank order, at rank 0 (empty elsewhere).
std::vector<char> gather(std::span<const char> mine);

// Sends a small message and returns once its buffer may be reused.
void send(int destination, Tag tag, std::span<const char> bytes);

// Sends that may take a while to be received: each buffer lives until its
// send completes, which progress() checks without waiting. Sends still
// pending at destruction belong to a job being abandoned: their buffers are
// left allocated, since MPI may still read them.
class PendingSends {
 public:
  PendingSends();
  PendingSends(const PendingSends&) = delete;
  PendingSends& operator=(const PendingSends&) = delete;
  ~PendingSends();  // cancels what is still pending

  void send(int destination, Tag tag, std::vector<char> bytes);
  void progress();
  bool empty() const { return pending_.empty(); }

 private:
  struct Pending;
  std::vector<std::unique_ptr<Pending>> pending_;
};

// Messages as they arrive, received without ever waiting: a large message
// (over the transport's eager limit) needs its sender's progress, and a
// worker makes none while it evaluates, so its receive stays pending across
// calls instead of holding up the caller. Messages from one rank come out in
// the order they were sent.
class Inbox {
 public:
  // `source`: receive from this rank only (any rank if nothing).
  explicit Inbox(std::optional<int> source = std::nullopt);
  Inbox(const Inbox&) = delete;
  Inbox& operator=(const Inbox&) = delete;
  ~Inbox();

  // The next complete message, if one has arrived.
  std::optional<Message> poll();

 private:
  struct Receiving;
  std::optional<int> source_;
  std::vector<std::unique_ptr<Receiving>> receiving_;  // in the order matched
};

// Sleeps between polls: 20 µs at first, doubling to 250 µs while nothing
// arrives, so that a waiting rank takes little of the cores the evaluations
// need and still answers within a fraction of one evaluation.
class Backoff {
 public:
  void wait();
  void reset() { pause_ = kFirst; }

 private:
  static constexpr std::chrono::microseconds kFirst{20}, kLongest{250};
  std::chrono::microseconds pause_ = kFirst;
};

}  // namespace deburr::mpi
