#include "chunk_stream.hpp"

#include <omp.h>

#include <deque>
#include <exception>
#include <functional>
#include <mutex>

#include "core/simulator.hpp"

namespace deburr {

namespace {

// A chunk taken in, with its results as they are written.
struct TakenChunk {
  WorkChunk work;
  ResultChunk result;
  long handed = 0;  // tasks given to a lane, from the front
  long done = 0;    // tasks whose result is written
};

}  // namespace

std::optional<mpi::Message> evaluate_chunks(const Problem& problem, int threads, WorkChunk first,
                                            mpi::Inbox& inbox, mpi::PendingSends& results,
                                            const std::atomic<bool>& stop) {
  std::deque<TakenChunk> chunks;  // in the order they came, which is the order rank 0 expects
  std::optional<mpi::Message> other;
  auto take = [&](WorkChunk work) {
    ResultChunk result{work.batch, work.first_task, false,
                       std::vector<EvaluationResult>(static_cast<std::size_t>(work.count))};
    chunks.push_back({std::move(work), std::move(result)});
  };
  auto send_front = [&] {
    TakenChunk& chunk = chunks.front();
    chunk.result.cancelled = chunk.done < chunk.work.count;
    results.send(0, mpi::Tag::result, pack(chunk.result));
    chunks.pop_front();
  };
  // On the first thread only: take in what arrived, send back what is done.
  auto trade = [&] {
    while (!other) {
      std::optional<mpi::Message> message = inbox.poll();
      if (!message) break;
      if (message->tag == mpi::Tag::work) {
        take(unpack_work(message->bytes));
      } else {
        other = std::move(message);  // for the caller; nothing follows it in this stream
      }
    }
    while (!chunks.empty() && chunks.front().done == chunks.front().work.count) send_front();
    results.progress();
  };
  take(std::move(first));
  std::mutex mutex;  // guards everything above, and `error`
  std::exception_ptr error;
  // A lane's finished task, whose result is written, counts towards its
  // chunk: that is how a chunk is known to be complete. (std::less orders
  // pointers into different chunks' results, which < does not.)
  auto count_finished = [&](const EvaluationResult* result) {
    for (TakenChunk& chunk : chunks) {
      const EvaluationResult* begin = chunk.result.results.data();
      if (!std::less<>()(result, begin) && std::less<>()(result, begin + chunk.work.count)) {
        ++chunk.done;
        return;
      }
    }
  };
  auto hand_out = [&](PassTask& pass) {
    for (TakenChunk& chunk : chunks) {
      if (chunk.handed == chunk.work.count) continue;
      const long task = chunk.work.first_task + chunk.handed;
      pass = problem.pass_task(chunk.work.chromosomes, chunk.work.first_individual, task,
                               &chunk.result.results[chunk.handed]);
      ++chunk.handed;
      return true;
    }
    return false;  // the lane ends: rank 0 keeps enough in flight that this is rare mid-batch
  };
  auto next = [&](PassTask& pass) {
    const std::lock_guard lock(mutex);
    if (pass.result) count_finished(pass.result);
    if (omp_get_thread_num() == 0 && !error) {
      try {
        trade();
      } catch (...) {
        error = std::current_exception();
      }
    }
    return !error && !stop.load(std::memory_order_relaxed) && hand_out(pass);
  };
#pragma omp parallel num_threads(threads)
  {
    try {
      Workspace workspace;
      evaluate_lanes(problem.model, kLanes, workspace, next);
    } catch (...) {  // an exception must not leave the parallel region
      const std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
  // Every lane has ended: each chunk left is complete, or cut short by a stop.
  while (!chunks.empty()) send_front();
  return other;
}

}  // namespace deburr
