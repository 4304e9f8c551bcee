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

enum class StopReason { max_generations, target_score, stalled, interrupted };

constexpr std::array<EnumName<StopReason>, 4> enum_names(StopReason) {
  return {{{StopReason::max_generations, "max_generations"},
           {StopReason::target_score, "target_score"},
           {StopReason::stalled, "stalled"},
           {StopReason::interrupted, "interrupted"}}};
}

class Trainer {
 public:
  Trainer(Optimizer& optimizer, PopulationEvaluator& evaluator, const Problem& problem,
          const StopCriteria& stop);

  // Continues a run after `history` (its stored generations' best fitness, in
  // order) and `last`, the last stored generation in full.
  void resume_after(std::span<const double> history, GenerationRecord last);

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
  std::optional<double> best_so_far() const { return best_so_far_; }

 private:
  std::optional<StopReason> criterion_met(int next_generation) const;
  // Nothing when `interrupt` was set before the evaluation ended.
  std::optional<GenerationRecord> next_generation(const std::atomic<bool>& interrupt);
  void account(const GenerationRecord& record);
  // Fills the ranked fitness and the violations of `record`'s individuals
  // from their results.
  void rank(GenerationRecord& record) const;

  Optimizer& optimizer_;
  PopulationEvaluator& evaluator_;
  const Problem& problem_;
  StopCriteria stop_;
  std::optional<GenerationRecord> last_;
  std::optional<double> best_so_far_;
  int stalled_rounds_ = 0;
  long evaluations_ = 0;
  std::optional<int> discarded_;
};

}  // namespace deburr
