// Rule sets against cases: scoring rule bases (learned or given) on cases
// they may not have been trained on, and ranking a stored run's rules by how
// much each matters. The entry points of `deburr evaluate` and `deburr
// explain`.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "optimizer/job.hpp"
#include "optimizer/rule_influence.hpp"
#include "service/evaluator_factory.hpp"
#include "storage/run_store.hpp"

namespace deburr {

struct RuleSet {
  std::string label;
  Genes genes{};
  Settings settings;  // a run's own settings, or the defaults
};

// The best rules of each run in `runs` (ids or names) of the results
// database at `db_path`, with the run's settings and `assignments`
// (name=value) applied over them.
std::vector<RuleSet> best_rules_of_runs(const std::string& db_path,
                                        const std::vector<std::string>& runs,
                                        const std::vector<std::string>& assignments);

struct RuleScores {
  std::vector<EvaluationResult> results;  // one per case, in case order
  double mean = 0;
  double min = 0;
};

// `rules` on every case of `cases`, under the rule set's own settings.
RuleScores score_rules(const RuleSet& rules, const std::vector<CaseSpec>& cases,
                       const EvaluatorFactory& factory, Backend backend, int threads);

struct Explanation {
  RunInfo run;
  Job job;
  StoredIndividual chosen;  // the best of the run, or of one generation
  InfluenceReport report;
};

// The influence of each rule of run `run`'s best (of generation `gen`, if
// given) in the results database at `db_path`: the fitness change when its
// consequents move by ±shift.
Explanation explain_run(const std::string& db_path, const std::string& run, std::optional<int> gen,
                        double shift, const EvaluatorFactory& factory, Backend backend,
                        int threads);

}  // namespace deburr
