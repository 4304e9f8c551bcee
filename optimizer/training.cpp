#include "training.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace deburr {

void summarise_fitness(GenerationRecord& r) {
  const std::vector<double>& f = r.fitness;
  double sum = 0;
  r.best_index = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    sum += f[i];
    if (f[i] > f[r.best_index]) r.best_index = static_cast<int>(i);
  }
  r.best = f[r.best_index];
  r.mean = sum / static_cast<double>(f.size());
  double squares = 0;
  for (double x : f) squares += (x - r.mean) * (x - r.mean);
  r.stddev = std::sqrt(squares / static_cast<double>(f.size()));
}

void RunningBest::add(double figure) {
  if (!best || figure > *best) {
    best = figure;
    stalled = 0;
  } else {
    ++stalled;
  }
}

std::vector<int> top_by_fitness(std::span<const double> fitness, int k) {
  std::vector<int> order(fitness.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  const auto top = order.begin() + std::min<long>(k, static_cast<long>(order.size()));
  std::partial_sort(order.begin(), top, order.end(), [&](int a, int b) {
    return fitness[a] > fitness[b] || (fitness[a] == fitness[b] && a < b);
  });
  order.erase(top, order.end());
  return order;
}

Trainer::Trainer(Optimizer& optimizer, PopulationEvaluator& evaluator, const Problem& problem,
                 const StopCriteria& stop, const ValidationSet* validation,
                 const Resampling* resampling)
    : optimizer_(optimizer),
      evaluator_(evaluator),
      problem_(problem),
      stop_(stop),
      validation_(validation),
      resampling_(resampling) {}

void Trainer::resume_after(std::span<const double> history, GenerationRecord last,
                           std::span<const double> validation_history) {
  best_ = {};
  for (double best : history) best_.add(best);
  validation_best_ = {};
  for (double best : validation_history) validation_best_.add(best);
  evaluations_ = last.evaluations;
  optimizer_.restore(last.generation, last.population, last.fitness, last.optimizer_state);
  last_ = std::move(last);
}

std::optional<StopReason> Trainer::criterion_met(int next_generation) const {
  if (next_generation == 0) return std::nullopt;  // the initial population always runs
  if (next_generation > stop_.max_generations) return StopReason::max_generations;
  if (stop_.max_evaluations > 0 && evaluations_ >= stop_.max_evaluations) {
    return StopReason::max_evaluations;
  }
  if (stop_.target_score && best_.best && *best_.best >= *stop_.target_score) {
    return StopReason::target_score;
  }
  if (stop_.stall_generations > 0 && best_.stalled >= stop_.stall_generations) {
    return StopReason::stalled;
  }
  if (stop_.validation_stall > 0 && validation_best_.stalled >= stop_.validation_stall) {
    return StopReason::validation_stall;
  }
  return std::nullopt;
}

void Trainer::rank(GenerationRecord& record) const {
  const int n = static_cast<int>(record.population.size());
  record.fitness.resize(n);
  for (int i = 0; i < n; ++i) {
    const std::span<const EvaluationResult> results = record.results_of(i);
    const Violation violation = problem_.violation(results);
    record.fitness[i] = ranked_fitness(problem_.fitness(results), violation);
    if (problem_.constraints.any()) record.violations.push_back(violation);
  }
}

int Trainer::epoch_of(int generation) const {
  return resampling_ ? generation / resampling_->every : 0;
}

void Trainer::use_epoch(int epoch) {
  if (epoch == problem_epoch_) return;
  resampling_->use_epoch(epoch);
  problem_epoch_ = epoch;
}

std::optional<GenerationRecord> Trainer::next_generation(const std::atomic<bool>& interrupt) {
  const auto start = std::chrono::steady_clock::now();
  Proposal proposal = optimizer_.ask();
  const int n = static_cast<int>(proposal.population.size());
  const int epoch = epoch_of(proposal.generation);
  use_epoch(epoch);
  // Results carried from another epoch are of another set.
  const bool keeps_results = !last_ || epoch_of(last_->generation) == epoch;
  const int cases = problem_.case_count();

  GenerationRecord record;
  record.generation = proposal.generation;
  record.results.resize(static_cast<std::size_t>(n) * cases);
  // Evaluate the new individuals as one batch; carried ones keep their results.
  std::vector<Genes> batch;
  std::vector<int> batch_index;
  for (int i = 0; i < n; ++i) {
    int from = proposal.carried_from[i];
    if (from < 0 || !keeps_results) {
      batch.push_back(proposal.population[i]);
      batch_index.push_back(i);
    } else {
      std::copy_n(last_->results.begin() + static_cast<long>(from) * cases, cases,
                  record.results.begin() + static_cast<long>(i) * cases);
    }
  }
  std::vector<EvaluationResult> batch_results(batch.size() * cases);
  evaluator_.evaluate(batch, batch_results);
  if (interrupt.load()) {
    discarded_ = proposal.generation;
    return std::nullopt;
  }
  for (std::size_t b = 0; b < batch.size(); ++b) {
    std::copy_n(batch_results.begin() + static_cast<long>(b) * cases, cases,
                record.results.begin() + static_cast<long>(batch_index[b]) * cases);
  }

  record.population = std::move(proposal.population);
  record.carried_from = std::move(proposal.carried_from);
  rank(record);
  if (validation_ && !validate(record, interrupt)) {
    discarded_ = proposal.generation;
    return std::nullopt;
  }
  optimizer_.tell(record.fitness);
  record.evaluated = static_cast<int>(batch.size());
  record.evaluations = evaluations_ + record.evaluated;
  record.optimizer_state = optimizer_.save_state();
  summarise_fitness(record);
  record.best_scores =
      case_score_summary(record.results_of(record.best_index), problem_.cvar_alpha);
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return record;
}

bool Trainer::validate(GenerationRecord& record, const std::atomic<bool>& interrupt) {
  const std::vector<int> top = top_by_fitness(record.fitness, validation_->top_k);
  const int cases = validation_->problem.case_count();
  std::vector<Genes> batch;
  for (int i : top) batch.push_back(record.population[i]);
  std::vector<EvaluationResult> results(batch.size() * cases);
  validation_->evaluator.evaluate(batch, results);
  if (interrupt.load()) return false;
  for (std::size_t t = 0; t < top.size(); ++t) {
    HeldOutScore& score = record.validation.emplace_back();
    score.index = top[t];
    score.results.assign(results.begin() + static_cast<long>(t) * cases,
                         results.begin() + static_cast<long>(t + 1) * cases);
    // Ranked as training is, so that under [constraints] the rules selected
    // on validation meet its bounds there whenever any scored individual does.
    score.fitness = validation_->problem.ranked_fitness(score.results);
  }
  return true;
}

void Trainer::account(const GenerationRecord& record) {
  evaluations_ = record.evaluations;
  best_.add(record.best);
  if (const HeldOutScore* best = validation_best(record.validation)) {
    validation_best_.add(best->fitness);
  }
}

StopReason Trainer::run(std::span<GenerationObserver* const> observers,
                        const std::atomic<bool>& interrupt,
                        const std::function<bool()>& stop_before_next) {
  for (;;) {
    const int next = last_ ? last_->generation + 1 : 0;
    if (std::optional<StopReason> reason = criterion_met(next)) return *reason;
    if (interrupt.load() || (stop_before_next && stop_before_next())) {
      return StopReason::interrupted;
    }
    std::optional<GenerationRecord> evaluated = next_generation(interrupt);
    if (!evaluated) return StopReason::interrupted;
    GenerationRecord& record = *evaluated;
    account(record);
    for (GenerationObserver* observer : observers) observer->on_generation(record);
    last_ = std::move(record);
  }
}

}  // namespace deburr
