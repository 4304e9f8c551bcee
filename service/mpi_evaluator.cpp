#include "mpi_evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <stdexcept>

#include <string_view>

#include "optimizer/task_queue.hpp"
#include "service/chunk_messages.hpp"
#include "service/mpi_link.hpp"

namespace deburr {

namespace {

using SteadyClock = std::chrono::steady_clock;

// How often rank 0 looks whether the workers of its host still exist.
constexpr auto kLivenessPeriod = std::chrono::milliseconds(20);
// How long a worker on another host, which cannot be looked at, may take to
// answer once a stop is requested: a stopped worker answers within one pass.
// And how long rank 0 waits for its own stop signal after a worker reports
// one (mpirun signals every rank at once).
constexpr auto kStopGrace = std::chrono::milliseconds(500);

std::string rank_name(const Cluster& cluster, int rank) {
  const ProcessIdentity owner = rank_owner(cluster.ranks()[rank]);
  return fmt::format("rank {} (process {} on {})", rank, owner.pid, owner.host);
}

}  // namespace

MpiEvaluator::MpiEvaluator(Cluster& cluster, const Job& job, const Problem& problem, int threads,
                           const std::atomic<bool>* cancel)
    : cluster_(cluster), problem_(problem), cancel_(cancel), requested_threads_(threads) {
  for (const RankIdentity& rank : cluster.ranks())
    threads_.push_back(threads > 0 ? threads : rank.cores);
  workspaces_.resize(static_cast<std::size_t>(threads_[0]));
  send_job(job);
}

void MpiEvaluator::send_job(const Job& job) {
  job_message_ = pack(JobMessage{requested_threads_, job_to_json(job).dump()});
  send_job();
}

void MpiEvaluator::send_job() {
  job_ = cluster_.new_held_job();
  mpi::PendingSends sends;  // a large job needs the worker's progress: never wait on one
  for (int r = 1; r < cluster_.size(); ++r) sends.send(r, mpi::Tag::job, job_message_);
  int ready = 1;
  mpi::Backoff backoff;
  auto checked = SteadyClock::now();
  while (ready < cluster_.size()) {
    sends.progress();
    std::optional<mpi::Message> reply = cluster_.inbox().poll();
    if (!reply) {
      if (SteadyClock::now() - checked > kLivenessPeriod) {
        for (int r = 1; r < cluster_.size(); ++r) check_alive(r);
        checked = SteadyClock::now();
      }
      backoff.wait();
      continue;
    }
    if (reply->tag != mpi::Tag::job_ready) {
      cluster_.mark_lost();
      throw RankLost(fmt::format("{} answered out of step", rank_name(cluster_, reply->source)));
    }
    if (!reply->bytes.empty()) {
      cluster_.mark_lost();
      throw RankLost(fmt::format("{} cannot build the job: {}", rank_name(cluster_, reply->source),
                                 std::string(reply->bytes.begin(), reply->bytes.end())));
    }
    ++ready;
  }
}

void MpiEvaluator::check_alive(int rank) const {
  if (cluster_.rank_alive(rank)) return;
  cluster_.mark_lost();
  throw RankLost(fmt::format("{} died while the ranks were evaluating", rank_name(cluster_, rank)));
}

// One batch's traffic with the workers, driven by rank 0's first thread:
// step() hands out chunks taken from the front of the batch's queue, which
// rank 0's lanes take tasks from too, and takes in what came back, without
// waiting.
class MpiEvaluator::Exchange {
 public:
  Exchange(MpiEvaluator& evaluator, std::span<const Genes> batch,
           std::span<EvaluationResult> results, TaskQueue& queue)
      : e_(evaluator),
        batch_(batch),
        results_(results),
        queue_(queue),
        in_flight_(evaluator.cluster_.size()) {
    for (int t : e_.threads_) all_threads_ += t;
  }

  // Returns whether anything was sent or received.
  bool step() {
    bool active = false;
    const bool stopping = e_.cancel_ && e_.cancel_->load();
    if (stopping && !stop_seen_) stop_seen_ = SteadyClock::now();
    // Three chunks in flight: a worker's lanes run on into the next chunk
    // waiting (service/chunk_stream.hpp), and with two the next was often
    // not there yet, rank 0 looking only when one of its own lanes ends.
    for (int r = 1; r < e_.cluster_.size() && !stopping; ++r) {
      while (in_flight_[r].size() < 3 && hand_out(r)) active = true;
    }
    while (std::optional<mpi::Message> message = e_.cluster_.inbox().poll()) {
      take_in(*message);
      active = true;
    }
    // A worker stopped by a signal: a stop for all if rank 0 gets one too.
    if (worker_stopped_ && !stopping && SteadyClock::now() - worker_stopped_->second > kStopGrace) {
      throw RankLost(fmt::format("{} was stopped by a signal",
                                 rank_name(e_.cluster_, worker_stopped_->first)));
    }
    sends_.progress();
    if (SteadyClock::now() - checked_ > kLivenessPeriod) {
      check_workers();
      checked_ = SteadyClock::now();
    }
    return active;
  }

  // Whether the batch is over: every chunk handed out is back, and a worker
  // that reported a stop signal has been matched by rank 0's own stop.
  bool finished() const {
    return drained() && (!worker_stopped_ || (e_.cancel_ && e_.cancel_->load()));
  }

  // Whether every chunk handed out has come back.
  bool drained() const {
    return std::all_of(in_flight_.begin(), in_flight_.end(),
                       [](const std::deque<TaskQueue::Tasks>& d) { return d.empty(); });
  }

 private:
  bool hand_out(int r) {
    const int cases = e_.problem_.case_count();
    // Guided: a quarter of what is left shared out over every thread, from
    // kLanes passes per thread (fewer would leave a worker's lanes empty and
    // its passes at one-lane speed) to twice that, so that chunks shrink
    // towards the end and the last ones to come back are short.
    const long left = queue_.left();
    const long size =
        e_.threads_[r] * std::clamp(left / (4 * all_threads_), long{kLanes}, 2L * kLanes);
    // Beyond its first chunk, a worker holds no more than its threads' share
    // of what is left to do, counting what it holds: with three chunks in
    // flight a small batch would otherwise go to the workers whole, and the
    // last chunks would come back long after rank 0's lanes ran dry.
    const long share = (left + held_all_) * e_.threads_[r] / all_threads_;
    long held = 0;
    for (const TaskQueue::Tasks& chunk : in_flight_[r]) held += chunk.count;
    if (held > 0 && held + std::min(size, left) > share) return false;
    const TaskQueue::Tasks chunk = queue_.take(size);
    if (chunk.count == 0) return false;
    const long first_individual = chunk.first_task / cases,
               last_individual = (chunk.first_task + chunk.count - 1) / cases;
    sends_.send(r, mpi::Tag::work,
                pack(WorkChunk{e_.batch_, chunk.first_task, chunk.count, first_individual,
                               std::vector<Genes>(batch_.begin() + first_individual,
                                                  batch_.begin() + last_individual + 1)}));
    in_flight_[r].push_back(chunk);
    held_all_ += chunk.count;
    ++e_.chunks_;
    return true;
  }

  void take_in(const mpi::Message& message) {
    const int r = message.source;
    if (message.tag != mpi::Tag::result || in_flight_[r].empty()) out_of_step(r);
    const ResultChunk chunk = unpack_result(message.bytes);
    const TaskQueue::Tasks expected = in_flight_[r].front();
    if (chunk.batch != e_.batch_ || chunk.first_task != expected.first_task ||
        static_cast<long>(chunk.results.size()) != expected.count) {
      out_of_step(r);
    }
    in_flight_[r].pop_front();
    held_all_ -= expected.count;
    if (chunk.cancelled) {  // incomplete: the batch cannot complete any more
      if (!worker_stopped_) worker_stopped_ = {r, SteadyClock::now()};
      return;
    }
    std::copy(chunk.results.begin(), chunk.results.end(), results_.begin() + expected.first_task);
  }

  // A worker with chunks in flight must exist; one on another host, which
  // cannot be looked at, must answer soon after a stop.
  void check_workers() {
    const std::string_view host = e_.cluster_.ranks()[0].host;
    for (int r = 1; r < e_.cluster_.size(); ++r) {
      if (in_flight_[r].empty()) continue;
      e_.check_alive(r);
      if (stop_seen_ && SteadyClock::now() - *stop_seen_ > kStopGrace &&
          std::string_view(e_.cluster_.ranks()[r].host) != host) {
        e_.cluster_.mark_lost();
        throw RankLost(fmt::format("{} did not answer within {} ms of the stop",
                                   rank_name(e_.cluster_, r), kStopGrace.count()));
      }
    }
  }

  [[noreturn]] void out_of_step(int r) {
    e_.cluster_.mark_lost();
    throw RankLost(fmt::format("{} answered out of step", rank_name(e_.cluster_, r)));
  }

  MpiEvaluator& e_;
  std::span<const Genes> batch_;
  std::span<EvaluationResult> results_;
  TaskQueue& queue_;
  long all_threads_ = 0;
  std::vector<std::deque<TaskQueue::Tasks>> in_flight_;
  long held_all_ = 0;  // the passes of every worker's chunks in flight
  mpi::PendingSends sends_;
  SteadyClock::time_point checked_ = SteadyClock::now();
  std::optional<SteadyClock::time_point> stop_seen_;
  std::optional<std::pair<int, SteadyClock::time_point>> worker_stopped_;  // which, and when
};

void MpiEvaluator::evaluate(std::span<const Genes> batch, std::span<EvaluationResult> results) {
  if (results.size() != batch.size() * problem_.cases.size()) {
    throw std::invalid_argument("results must hold one entry per chromosome and case");
  }
  if (cluster_.held_job() != job_) send_job();
  batch_ = cluster_.next_batch();
  TaskQueue queue(problem_, cancel_);
  queue.add(batch, 0, 0, results);
  Exchange exchange(*this, batch, results, queue);
  try {
    // Rank 0's share: tasks from the front of the queue the chunks come
    // from, kLanes passes side by side per thread. The first thread (the one
    // MPI was initialised on) trades messages whenever one of its lanes takes
    // a task, and once every lane has ended, until every chunk is back.
    queue.run(kLanes, workspaces_, [&] {
      const auto start = SteadyClock::now();
      exchange.step();
      trading_seconds_ += std::chrono::duration<double>(SteadyClock::now() - start).count();
    });
    mpi::Backoff backoff;
    while (!exchange.finished()) exchange.step() ? backoff.reset() : backoff.wait();
  } catch (...) {
    // Chunks still in flight hold workers (and MPI buffers): the job cannot
    // end in order.
    if (!exchange.drained()) cluster_.mark_lost();
    throw;
  }
}

}  // namespace deburr
