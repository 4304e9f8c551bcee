// Rule sets against cases: scoring rule bases (learned or given) on cases
// they may not have been trained on, ranking a stored run's rules by how
// much each matters, and tracing the pass of a run's best. The entry points
// of `deburr evaluate` and `deburr explain`, and of the dashboard's pass view.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/simulator.hpp"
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

// The best rules of run `run` (an id or a name) of the results database at
// `db_path`, or of its generation `gen`, with the run's settings and
// `assignments` (name=value) applied over them; labelled "run ID (NAME)".
// InputError for an unknown run or generation.
RuleSet rules_of_run(const std::string& db_path, const std::string& run, std::optional<int> gen,
                     const std::vector<std::string>& assignments);

// rules_of_run() of each run in `runs`, best of all generations.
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
  Job job;                  // as `chosen` was scored with it (generation_job())
  StoredIndividual chosen;  // the best of the run, or of one generation
  InfluenceReport report;
};

// The influence of each rule of run `run`'s best (of generation `gen`, if
// given) in the results database at `db_path`: the fitness change when its
// consequents move by ±shift.
Explanation explain_run(const std::string& db_path, const std::string& run, std::optional<int> gen,
                        double shift, const EvaluatorFactory& factory, Backend backend,
                        int threads);

// One pass of the best chromosome of a run, traced: the surface before and
// after it at every cell centre, and the samples of the pass.
struct TracedPass {
  RunInfo run;
  StoredIndividual best;
  std::string case_name;
  EvaluationResult result;
  std::vector<double> x2, initial, final_surface;  // [m]
  double line_length = 0;                          // L [m]: the cells beyond are the tool's margin
  Trace trace;
};

// The pass of run `run`'s best (an id or a name) in the results database at
// `db_path` on its case number `case_index` (0-based), simulated again: the
// simulator is deterministic, so it is the pass that was scored. InputError
// for an unknown run or case, or a run without a stored generation.
TracedPass trace_best_pass(const std::string& db_path, const std::string& run, int case_index);

}  // namespace deburr
