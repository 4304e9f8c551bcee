#include "evaluator_factory.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <string>

#include "service/mpi_evaluator.hpp"

namespace deburr {

std::string EvaluatorInfo::text() const {
  if (backend == Backend::mpi) return fmt::format("{} ranks x {} thread(s)", ranks, threads);
  return fmt::format("{} thread(s)", threads);
}

void Evaluator::problem_changed(const Job& job) {
  if (mpi) mpi->send_job(job);
}

Backend EvaluatorFactory::resolve(Backend requested) const {
  const int ranks = cluster_ ? cluster_->size() : 1;
  if (requested == Backend::automatic) return ranks > 1 ? Backend::mpi : Backend::threads;
  return requested == Backend::mpi && ranks == 1 ? Backend::threads : requested;
}

Evaluator EvaluatorFactory::make(const Job& job, const Problem& problem, Backend backend,
                                 int threads, const std::atomic<bool>* cancel) const {
  const Backend resolved = resolve(backend);
  if (backend == Backend::mpi && resolved == Backend::threads) {
    spdlog::warn("backend mpi on a world of one rank: evaluating on this process's threads");
  }
  if (resolved == Backend::mpi) {
    auto mpi = std::make_unique<MpiEvaluator>(*cluster_, job, problem, threads, cancel);
    const EvaluatorInfo info{Backend::mpi, cluster_->size(), mpi->threads()};
    MpiEvaluator* on_ranks = mpi.get();
    return {std::move(mpi), info, on_ranks};
  }
  if (cluster_ && cluster_->size() > 1) {
    const int idle = cluster_->size() - 1;
    spdlog::warn("backend threads: {} idle",
                 idle == 1 ? std::string("rank 1 stays") : fmt::format("ranks 1 to {} stay", idle));
  }
  auto pool = std::make_unique<ThreadPoolEvaluator>(problem, threads, cancel);
  const EvaluatorInfo info{Backend::threads, 1, pool->threads()};
  return {std::move(pool), info};
}

}  // namespace deburr
