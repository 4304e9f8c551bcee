#include "held_out_summary.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <limits>

#include "api/result_views.hpp"
#include "core/input_error.hpp"
#include "service/run_lookup.hpp"

// The job's fitness (aggregate_fitness(), case_score_summary()) and its
// constraints (constraint_violation()) come with optimizer/job.hpp, the
// job's public header: the figures are the optimizer's own computations.
namespace deburr {

namespace {

// One pass against the job's [constraints] on its own; none without them.
std::optional<Violation> workpiece_violation(const Job& job, const EvaluationResult& result) {
  if (!job.constraints.any()) return std::nullopt;
  return constraint_violation(job.constraints, std::span(&result, 1));
}

SetFigures set_figures(const Job& job, std::span<const EvaluationResult> results) {
  SetFigures f;
  f.fitness = aggregate_fitness(results, job.fitness, job.cvar_alpha);
  f.scores = case_score_summary(results, job.cvar_alpha);
  f.worst_removed_frac = results.empty() ? 0 : std::numeric_limits<double>::infinity();
  for (const EvaluationResult& r : results) {
    f.worst_removed_frac = std::min(f.worst_removed_frac, r.removed_frac);
    f.max_burr_left = std::max(f.max_burr_left, r.max_burr_left);
    f.max_gouge = std::max(f.max_gouge, r.max_gouge);
    f.max_force = std::max({f.max_force, r.max_abs_f1, r.max_abs_f2});
  }
  f.workpieces = static_cast<int>(results.size());
  if (job.constraints.any()) {
    f.feasible = static_cast<int>(std::count_if(
        results.begin(), results.end(),
        [&](const EvaluationResult& r) { return workpiece_violation(job, r)->feasible(); }));
  }
  return f;
}

// Each workpiece of the held-out set `set`, named by `cases`, with its pass.
void add_workpieces(const Job& job, HeldOutSet set, const std::vector<CaseSpec>& cases,
                    const HeldOutScore& score, std::vector<HeldOutWorkpiece>& out) {
  for (std::size_t c = 0; c < score.results.size(); ++c) {
    const EvaluationResult& r = score.results[c];
    out.push_back({set, case_label(cases[c]), r, workpiece_violation(job, r)});
  }
}

// `score`, if any, checked to hold one result per case of the set `set` of
// run `run`'s job.
void check_set(const RunInfo& run, HeldOutSet set, const std::vector<CaseSpec>& cases,
               const std::optional<HeldOutScore>& score) {
  if (!score || score->results.size() == cases.size()) return;
  throw InputError(fmt::format(
      "run {}: its stored {} results are of {} workpiece(s), but its job's {} set has {}", run.id,
      enum_name(set), score->results.size(), enum_name(set), cases.size()));
}

// The validation results of individual `idx` of generation `gen`, if stored.
std::optional<HeldOutScore> validation_of(RunStore& store, const RunInfo& run, int gen, int idx) {
  for (HeldOutScore& score : store.validation_scores(run.id, gen)) {
    if (score.index == idx) return score;
  }
  return std::nullopt;
}

nlohmann::json set_figures_json(const std::optional<SetFigures>& f) {
  if (!f) return nullptr;
  return {{"fitness", f->fitness},
          {"mean", f->scores.mean},
          {"min", f->scores.min},
          {"cvar", f->scores.cvar},
          {"worst_removed_frac", f->worst_removed_frac},
          {"max_burr_left", f->max_burr_left},
          {"max_gouge", f->max_gouge},
          {"max_force", f->max_force},
          {"workpieces", f->workpieces},
          {"feasible", f->feasible ? nlohmann::json(*f->feasible) : nlohmann::json(nullptr)}};
}

}  // namespace

HeldOutSummary summarise_held_out(const Job& job, const StoredIndividual& selected,
                                  const std::optional<HeldOutScore>& validation,
                                  const std::optional<HeldOutScore>& test) {
  HeldOutSummary summary;
  summary.gen = selected.gen;
  summary.idx = selected.idx;
  summary.training = set_figures(job, selected.results);
  if (validation) {
    summary.validation = set_figures(job, validation->results);
    add_workpieces(job, HeldOutSet::validation, job.validation, *validation, summary.workpieces);
  }
  if (test) {
    summary.test = set_figures(job, test->results);
    summary.gap = GeneralisationGap{summary.training.fitness - summary.test->fitness,
                                    summary.training.scores.cvar - summary.test->scores.cvar};
    add_workpieces(job, HeldOutSet::test, job.test, *test, summary.workpieces);
  }
  return summary;
}

std::optional<HeldOutSummary> held_out_summary(RunStore& store, const RunInfo& run,
                                               const StoredIndividual& selected) {
  const std::optional<HeldOutScore> validation =
      validation_of(store, run, selected.gen, selected.idx);
  std::optional<HeldOutScore> test;
  if (std::optional<StoredHeldOut> stored = store.test_scores(run.id)) test = stored->score;
  if (!validation && !test) return std::nullopt;
  const Job job = stored_job(run);
  check_set(run, HeldOutSet::validation, job.validation, validation);
  check_set(run, HeldOutSet::test, job.test, test);
  return summarise_held_out(job, selected, validation, test);
}

nlohmann::json held_out_summary_json(const HeldOutSummary& s) {
  nlohmann::json workpieces = nlohmann::json::array();
  for (const HeldOutWorkpiece& w : s.workpieces) {
    nlohmann::json row = result_json(w.result);
    row["set"] = std::string(enum_name(w.set));
    row["case"] = w.name;
    row["constraints"] = violation_json(w.violation);
    workpieces.push_back(row);
  }
  return {{"gen", s.gen},
          {"idx", s.idx},
          {"training", set_figures_json(s.training)},
          {"validation", set_figures_json(s.validation)},
          {"test", set_figures_json(s.test)},
          {"gap", s.gap ? nlohmann::json{{"fitness", s.gap->fitness}, {"cvar", s.gap->cvar}}
                        : nlohmann::json(nullptr)},
          {"workpieces", workpieces}};
}

}  // namespace deburr
