#include "chunk_stream.hpp"

#include <deque>

#include "optimizer/task_queue.hpp"

namespace deburr {

namespace {

// A chunk taken in, with its results as they are written.
struct TakenChunk {
  WorkChunk work;
  ResultChunk result;
};

}  // namespace

std::optional<mpi::Message> evaluate_chunks(const Problem& problem, std::span<Workspace> workspaces,
                                            WorkChunk first, mpi::Inbox& inbox,
                                            mpi::PendingSends& results,
                                            const std::atomic<bool>& stop) {
  // In the order the chunks came, which is the order rank 0 expects and the
  // order of the queue's groups; the first thread's alone.
  std::deque<TakenChunk> chunks;
  TaskQueue queue(problem, &stop);
  std::optional<mpi::Message> other;
  auto take = [&](WorkChunk work) {
    ResultChunk result{work.batch, work.first_task, false,
                       std::vector<EvaluationResult>(static_cast<std::size_t>(work.count))};
    TakenChunk& chunk = chunks.emplace_back(TakenChunk{std::move(work), std::move(result)});
    queue.add(chunk.work.chromosomes, chunk.work.first_individual, chunk.work.first_task,
              chunk.result.results);
  };
  auto send_front = [&](bool complete) {
    chunks.front().result.cancelled = !complete;
    results.send(0, mpi::Tag::result, pack(chunks.front().result));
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
    for (int finished = queue.pop_finished(); finished > 0; --finished) send_front(true);
    results.progress();
  };
  take(std::move(first));
  queue.run(kLanes, workspaces, trade);
  // Every lane has ended: the chunks at the front are complete, those after
  // them cut short by a stop (a lane takes tasks in order, and finishes its
  // pass).
  for (int finished = queue.pop_finished(); finished > 0; --finished) send_front(true);
  while (!chunks.empty()) send_front(false);
  return other;
}

}  // namespace deburr
