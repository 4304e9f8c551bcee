// Scoring a run's rules on the cases its job holds out of training: each
// generation's best on the validation set as it trains (the Trainer asks),
// and the run's selected rules on the test set at its end and again with
// deburr validate.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "optimizer/job.hpp"
#include "optimizer/population_evaluator.hpp"
#include "service/evaluator_factory.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// A held-out set of a job (its validation or test cases) and an evaluator of
// it of the training's kind, made by the factory: under MPI the workers
// build its problem from held_out_job().
class HeldOutEvaluation {
 public:
  HeldOutEvaluation(const Job& job, const std::vector<CaseSpec>& cases,
                    const EvaluatorFactory& factory, Backend backend, int threads,
                    const std::atomic<bool>* cancel);
  HeldOutEvaluation(const HeldOutEvaluation&) = delete;
  HeldOutEvaluation& operator=(const HeldOutEvaluation&) = delete;

  const Problem& problem() const { return problem_; }
  PopulationEvaluator& evaluator() { return *evaluator_.evaluator; }

  // The rules of `individual` scored on the set (incomplete if the cancel
  // flag was set meanwhile: the caller, who set it, discards them).
  HeldOutScore score(const StoredIndividual& individual);

 private:
  Problem problem_;
  Evaluator evaluator_;
};

// What deburr validate found: the run's selected rules scored again on its
// validation set (if it has one) and its test set, which is stored.
struct HeldOutReport {
  RunInfo run;
  StoredIndividual selected;
  std::optional<HeldOutScore> validation;
  StoredHeldOut test;
};

// Scores the selected rules of the run `run` (an id or a name) of the results
// database at `db_path` on its held-out sets on this process's threads
// (`threads`, 0: one per core), and stores the test scores in place of those
// it had (the same numbers for the same rules). InputError, with the file
// unchanged, for a run without a test set, without a stored generation, or
// that a live lease holds.
HeldOutReport validate_run(const std::string& db_path, const std::string& run, int threads);

}  // namespace deburr
