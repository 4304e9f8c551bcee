#include "mpi_evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <exception>
#include <stdexcept>
#include <thread>

#include "core/simulator.hpp"
#include "service/chunk_messages.hpp"
#include "service/mpi_link.hpp"

namespace deburr {

namespace {

using Clock = std::chrono::steady_clock;

// How often rank 0 looks whether the workers of its host still exist.
constexpr auto kLivenessPeriod = std::chrono::milliseconds(20);
// How long a worker on another host, which cannot be looked at, may take to
// answer once a stop is requested: a stopped worker answers within one pass.
constexpr auto kStopGrace = std::chrono::milliseconds(500);

std::string rank_name(const Cluster& cluster, int rank) {
  const RunOwner owner = rank_owner(cluster.ranks()[rank]);
  return fmt::format("rank {} (process {} on {})", rank, owner.pid, owner.host);
}

struct Chunk {
  long first = 0;
  long count = 0;
};

}  // namespace

MpiEvaluator::MpiEvaluator(Cluster& cluster, const Job& job, const Problem& problem, int threads,
                           const std::atomic<bool>* cancel)
    : cluster_(cluster), problem_(problem), cancel_(cancel) {
  for (const RankIdentity& rank : cluster.ranks())
    threads_.push_back(threads > 0 ? threads : rank.cores);
  const std::vector<char> message = pack(JobMessage{threads, job_to_json(job).dump()});
  for (int r = 1; r < cluster.size(); ++r) mpi::send(r, mpi::Tag::job, message);
  int ready = 1;
  mpi::Backoff backoff;
  auto checked = Clock::now();
  while (ready < cluster.size()) {
    std::optional<mpi::Message> reply = mpi::poll();
    if (!reply) {
      if (Clock::now() - checked > kLivenessPeriod) {
        for (int r = 1; r < cluster.size(); ++r) check_alive(r);
        checked = Clock::now();
      }
      backoff.wait();
      continue;
    }
    if (reply->tag != mpi::Tag::job_ready) {
      cluster_.mark_lost();
      throw RankLost(fmt::format("{} answered out of step", rank_name(cluster, reply->source)));
    }
    if (!reply->bytes.empty()) {
      cluster_.mark_lost();
      throw RankLost(fmt::format("{} cannot build the job: {}", rank_name(cluster, reply->source),
                                 std::string(reply->bytes.begin(), reply->bytes.end())));
    }
    ++ready;
  }
}

void MpiEvaluator::check_alive(int rank) const {
  if (run_owner_alive(rank_owner(cluster_.ranks()[rank]))) return;
  cluster_.mark_lost();
  throw RankLost(fmt::format("{} died while the ranks were evaluating", rank_name(cluster_, rank)));
}

void MpiEvaluator::evaluate(std::span<const Genes> batch, std::span<EvaluationResult> results) {
  const int cases = problem_.case_count();
  const long tasks = static_cast<long>(batch.size()) * cases;
  if (static_cast<long>(results.size()) != tasks) {
    throw std::invalid_argument("results must hold one entry per chromosome and case");
  }
  ++batch_;
  std::atomic<long> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::thread dispatcher([&] {
    try {
      dispatch(batch, results, next, failed);
    } catch (...) {
      error = std::current_exception();
      failed.store(true);
    }
  });
  // Rank 0's share: single tasks from the front of the same queue.
#pragma omp parallel num_threads(threads_[0])
  {
    Workspace workspace;
    for (;;) {
      if (failed.load(std::memory_order_relaxed) ||
          (cancel_ && cancel_->load(std::memory_order_relaxed))) {
        break;
      }
      const long task = next.fetch_add(1);
      if (task >= tasks) break;
      results[task] = deburr::evaluate(problem_.model, batch[task / cases],
                                       problem_.cases[task % cases], workspace);
    }
  }
  dispatcher.join();
  if (error) std::rethrow_exception(error);
}

void MpiEvaluator::dispatch(std::span<const Genes> batch, std::span<EvaluationResult> results,
                            std::atomic<long>& next, const std::atomic<bool>& failed) {
  const int cases = problem_.case_count();
  const long tasks = static_cast<long>(results.size());
  long all_threads = 0;
  for (int t : threads_) all_threads += t;
  // About eight chunks per thread, each of 1 to 8 passes per thread.
  const long per_thread = std::clamp(tasks / (8 * all_threads), 1L, 8L);

  std::vector<std::deque<Chunk>> in_flight(cluster_.size());
  mpi::PendingSends sends;
  mpi::Backoff backoff;
  auto checked = Clock::now();
  std::optional<Clock::time_point> stop_seen;
  for (;;) {
    bool active = false;
    const bool stopping = cancel_ && cancel_->load();
    if (stopping && !stop_seen) stop_seen = Clock::now();
    for (int r = 1; r < cluster_.size() && !stopping; ++r) {
      while (in_flight[r].size() < 2) {
        const long size = threads_[r] * per_thread;
        const long first = next.fetch_add(size);
        if (first >= tasks) break;
        const long count = std::min(size, tasks - first);
        const long first_individual = first / cases, last_individual = (first + count - 1) / cases;
        sends.send(r, mpi::Tag::work,
                   pack(WorkChunk{batch_, first, count, first_individual,
                                  std::vector<Genes>(batch.begin() + first_individual,
                                                     batch.begin() + last_individual + 1)}));
        in_flight[r].push_back({first, count});
        active = true;
      }
    }
    while (std::optional<mpi::Message> message = mpi::poll()) {
      const int r = message->source;
      if (message->tag != mpi::Tag::result || in_flight[r].empty()) {
        cluster_.mark_lost();
        throw RankLost(fmt::format("{} answered out of step", rank_name(cluster_, r)));
      }
      const ResultChunk chunk = unpack_result(message->bytes);
      const Chunk expected = in_flight[r].front();
      if (chunk.batch != batch_ || chunk.first_task != expected.first ||
          static_cast<long>(chunk.results.size()) != expected.count) {
        cluster_.mark_lost();
        throw RankLost(fmt::format("{} answered out of step", rank_name(cluster_, r)));
      }
      if (chunk.cancelled && !stopping) {
        throw RankLost(fmt::format("{} was stopped by a signal", rank_name(cluster_, r)));
      }
      std::copy(chunk.results.begin(), chunk.results.end(), results.begin() + expected.first);
      in_flight[r].pop_front();
      active = true;
    }
    sends.progress();
    const bool handed_out = stopping || failed.load() || next.load() >= tasks;
    if (handed_out && std::all_of(in_flight.begin(), in_flight.end(),
                                  [](const std::deque<Chunk>& d) { return d.empty(); })) {
      return;
    }
    if (Clock::now() - checked > kLivenessPeriod) {
      for (int r = 1; r < cluster_.size(); ++r) {
        if (in_flight[r].empty()) continue;
        check_alive(r);
        const bool looked_at =
            rank_owner(cluster_.ranks()[r]).host == rank_owner(cluster_.ranks()[0]).host;
        if (!looked_at && stop_seen && Clock::now() - *stop_seen > kStopGrace) {
          cluster_.mark_lost();
          throw RankLost(fmt::format("{} did not answer within {} ms of the stop",
                                     rank_name(cluster_, r), kStopGrace.count()));
        }
      }
      checked = Clock::now();
    }
    active ? backoff.reset() : backoff.wait();
  }
}

}  // namespace deburr
