#include "rule_analysis.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/input_error.hpp"
#include "service/batch_scoring.hpp"
#include "service/run_lookup.hpp"

namespace deburr {

RuleSet rules_of_run(const std::string& db_path, const std::string& run, std::optional<int> gen,
                     const std::vector<std::string>& assignments) {
  Database db(db_path, Database::Access::read);
  RunStore store(db);
  const RunInfo info = store.find_run(run);
  Settings settings = stored_job(info).settings;
  for (const std::string& a : assignments) apply_assignment(settings, a);
  const StoredIndividual chosen =
      gen ? best_of_generation(store, info, *gen) : best_of_run(store, info);
  return {fmt::format("run {} ({})", info.id, info.name), chosen.genes, settings};
}

std::vector<RuleSet> best_rules_of_runs(const std::string& db_path,
                                        const std::vector<std::string>& runs,
                                        const std::vector<std::string>& assignments) {
  std::vector<RuleSet> sets;
  for (const std::string& run : runs) {
    sets.push_back(rules_of_run(db_path, run, std::nullopt, assignments));
  }
  return sets;
}

RuleScores score_rules(const RuleSet& rules, const std::vector<CaseSpec>& cases,
                       const EvaluatorFactory& factory, Backend backend, int threads) {
  BatchScores batch = score_batch(std::span(&rules.genes, 1), cases, rules.settings,
                                  Aggregation::mean, kDefaultCvarAlpha, factory, backend, threads);
  RuleScores scores;
  scores.results = std::move(batch.results);
  scores.mean = batch.fitness.front();
  scores.min = min_score(scores.results);
  return scores;
}

Explanation explain_run(const std::string& db_path, const std::string& run, std::optional<int> gen,
                        double shift, const EvaluatorFactory& factory, Backend backend,
                        int threads) {
  if (!(shift > 0) || !std::isfinite(shift)) {
    throw InputError("--shift must be a finite number above 0");
  }
  Database db(db_path, Database::Access::read);
  RunStore store(db);
  Explanation e;
  e.run = store.find_run(run);
  e.chosen = gen ? best_of_generation(store, e.run, *gen) : best_of_run(store, e.run);
  e.job = generation_job(stored_job(e.run), e.chosen.gen);
  const Problem problem = make_problem(e.job);
  Evaluator evaluator = factory.make(e.job, problem, backend, threads);
  e.report = rule_influence(problem, *evaluator.evaluator, e.chosen.genes, shift,
                            e.job.settings.gene_min, e.job.settings.gene_max);
  return e;
}

TracedPass trace_best_pass(const std::string& db_path, const std::string& run, int case_index) {
  Database db(db_path, Database::Access::read);
  RunStore store(db);
  TracedPass pass;
  pass.run = store.find_run(run);
  if (case_index < 0 || case_index >= static_cast<int>(pass.run.case_names.size())) {
    throw InputError(fmt::format("run {} has no case {}: its cases are 0 to {} ({})", pass.run.id,
                                 case_index, pass.run.case_names.size() - 1,
                                 fmt::join(pass.run.case_names, ", ")));
  }
  pass.best = best_of_run(store, pass.run);
  const Job job = generation_job(stored_job(pass.run), pass.best.gen);
  const Problem problem = make_problem(job);
  const Case& c = problem.cases[static_cast<std::size_t>(case_index)];
  Workspace workspace;
  pass.case_name = case_label(job.cases[static_cast<std::size_t>(case_index)]);
  pass.result = evaluate(problem.model_of(case_index), pass.best.genes, c, workspace, &pass.trace);
  const Grid& grid = problem.model.grid();
  for (int i = 0; i < grid.cells; ++i) pass.x2.push_back(grid.centre(i));
  pass.initial = c.surface;
  pass.final_surface.assign(workspace.surface().begin(), workspace.surface().end());
  pass.line_length = grid.L;
  return pass;
}

}  // namespace deburr
