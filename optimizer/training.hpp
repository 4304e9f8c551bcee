// Training: the generation loop that connects an optimizer, a population
// evaluator and the observers (storage, progress, logs). It knows none of
// them beyond their interfaces.
#pragma once

#include <array>
#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <vector>

#include "optimizer/generation_record.hpp"
#include "optimizer/job.hpp"
#include "optimizer/optimizer.hpp"
#include "optimizer/population_evaluator.hpp"

namespace deburr {

enum class StopReason {
  max_generations,
  max_evaluations,
  target_score,
  stalled,
  validation_stall,
  interrupted
};

constexpr std::array<EnumName<StopReason>, 6> enum_names(StopReason) {
  return {{{StopReason::max_generations, "max_generations"},
           {StopReason::max_evaluations, "max_evaluations"},
           {StopReason::target_score, "target_score"},
           {StopReason::stalled, "stalled"},
           {StopReason::validation_stall, "validation_stall"},
           {StopReason::interrupted, "interrupted"}}};
}

// The best of a sequence of figures so far, and how many came after it
// without beating it strictly.
struct RunningBest {
  std::optional<double> best;
  int stalled = 0;

  void add(double figure);
};

// The indices of the `k` highest of `fitness` (all of them if fewer),
// highest first; of equal ones the lower index first.
std::vector<int> top_by_fitness(std::span<const double> fitness, int k);

// What each generation's best are scored on besides training: the
// validation set's problem, an evaluator of it (the training's kind), and
// how many of the best by training fitness.
struct ValidationSet {
  const Problem& problem;
  PopulationEvaluator& evaluator;
  int top_k;
};

// How the training set changes from generation to generation (a job's
// resample): generation g belongs to epoch g / every, and use_epoch(e)
// makes the Trainer's problem, and what its evaluator evaluates, epoch e's
// set. The problem starts as epoch 0's.
struct Resampling {
  int every;  // generations per epoch, at least 1
  std::function<void(int epoch)> use_epoch;
};

class Trainer {
 public:
  // With `validation` (if given), each generation's top_k best are scored on
  // it, and StopCriteria::validation_stall counts its bests. With
  // `resampling` (if given), each generation is scored on its epoch's set,
  // changed between generations, never during one: the individuals a
  // generation carries from one of another epoch are scored again, on the
  // new set, and counted as evaluations.
  Trainer(Optimizer& optimizer, PopulationEvaluator& evaluator, const Problem& problem,
          const StopCriteria& stop, const ValidationSet* validation = nullptr,
          const Resampling* resampling = nullptr);

  // Continues a run after `history` (its stored generations' best fitness, in
  // order), `last`, the last stored generation in full, and
  // `validation_history`, the validation best of each stored generation
  // (empty without a validation set).
  void resume_after(std::span<const double> history, GenerationRecord last,
                    std::span<const double> validation_history = {});

  // Runs generations until a stop criterion holds, `interrupt` is set, or
  // `stop_before_next` (if given; asked before each generation) says to stop
  // at this generation boundary. A generation whose evaluation `interrupt`
  // cut short is discarded, never reported: resuming after the last reported
  // one evaluates it again, the same. (Give the evaluator the same flag to
  // cut it short.) Both stops return StopReason::interrupted.
  StopReason run(std::span<GenerationObserver* const> observers, const std::atomic<bool>& interrupt,
                 const std::function<bool()>& stop_before_next = {});

  // The generation an interrupt discarded, if one did.
  std::optional<int> discarded_generation() const { return discarded_; }

  // Best fitness over every generation so far (nullopt before the first).
  std::optional<double> best_so_far() const { return best_.best; }

  // Best validation fitness over every generation so far (nullopt before
  // the first, or without a validation set).
  std::optional<double> validation_best_so_far() const { return validation_best_.best; }

 private:
  std::optional<StopReason> criterion_met(int next_generation) const;
  // Nothing when `interrupt` was set before the evaluation ended.
  std::optional<GenerationRecord> next_generation(const std::atomic<bool>& interrupt);
  // The record's top individuals scored on the validation set; false when
  // `interrupt` was set before the evaluation ended.
  bool validate(GenerationRecord& record, const std::atomic<bool>& interrupt);
  void account(const GenerationRecord& record);
  int epoch_of(int generation) const;
  // Makes the problem epoch `epoch`'s set, if it is not already.
  void use_epoch(int epoch);
  // Fills the ranked fitness and the violations of `record`'s individuals
  // from their results.
  void rank(GenerationRecord& record) const;

  Optimizer& optimizer_;
  PopulationEvaluator& evaluator_;
  const Problem& problem_;
  StopCriteria stop_;
  const ValidationSet* validation_;
  const Resampling* resampling_;
  int problem_epoch_ = 0;  // the epoch whose set the problem holds
  std::optional<GenerationRecord> last_;
  RunningBest best_;
  RunningBest validation_best_;
  long evaluations_ = 0;
  std::optional<int> discarded_;
};

}  // namespace deburr
