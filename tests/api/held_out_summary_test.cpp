// The held-out summary of a run trained in-process with validation and test
// sets and constraints: its figures against the stored rows, each held-out
// workpiece against the bounds, and the views that carry it (and those that
// do not, for a run without held-out sets).
#include "api/held_out_summary.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "api/run_views.hpp"
#include "optimizer/constraints.hpp"
#include "service/training_service.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

// Two generations of 6 on case1, validated on case2 and tested on case3 and
// case3 with a stiffer surface, under a burr and a force bound.
Job held_out_job() {
  CaseSpec stiff{"case3", ""};
  set_case_setting(stiff, "Ke1", 5000);
  Job job;
  job.validation = {{"case2", ""}};
  job.test = {{"case3", ""}, stiff};
  job.seed = 5;
  job.threads = 2;
  job.es.population = 6;
  job.stop.max_generations = 2;
  job.fitness = Aggregation::cvar;
  job.cvar_alpha = 0.5;
  job.constraints.burr_left = 0.5;  // mm
  job.constraints.max_force = 30;   // N
  return job;
}

class HeldOutSummaryTest : public test::TempDirTest {
 protected:
  // Trains `job` into a new file and opens it.
  void train_job(const Job& job) {
    path = dir + "/runs.db";
    train(path, NewTraining{job, "", {}}, EvaluatorFactory{});
    db.emplace(path, Database::Access::read);
    store.emplace(*db);
    run = store->find_run("1");
  }

  std::string path;
  std::optional<Database> db;
  std::optional<RunStore> store;  // reads db: declared after it
  RunInfo run;
};

double max_force_of(const EvaluationResult& r) { return std::max(r.max_abs_f1, r.max_abs_f2); }

// The figures of `set`, each worked out here from `results` as the summary
// promises them.
void expect_figures(const SetFigures& set, std::span<const EvaluationResult> results,
                    const Job& job) {
  ASSERT_EQ(set.workpieces, static_cast<int>(results.size()));
  double worst_removed = 1, burr_left = 0, gouge = 0, force = 0, mean = 0, min = results[0].score;
  int feasible = 0;
  for (const EvaluationResult& r : results) {
    worst_removed = std::min(worst_removed, r.removed_frac);
    burr_left = std::max(burr_left, r.max_burr_left);
    gouge = std::max(gouge, r.max_gouge);
    force = std::max(force, max_force_of(r));
    mean += r.score / static_cast<double>(results.size());
    min = std::min(min, r.score);
    feasible += !r.failed() && r.max_burr_left * 1e3 <= *job.constraints.burr_left &&
                max_force_of(r) <= *job.constraints.max_force;
  }
  EXPECT_EQ(set.worst_removed_frac, worst_removed);
  EXPECT_EQ(set.max_burr_left, burr_left);
  EXPECT_EQ(set.max_gouge, gouge);
  EXPECT_EQ(set.max_force, force);
  EXPECT_DOUBLE_EQ(set.scores.mean, mean);
  EXPECT_EQ(set.scores.min, min);
  // CVaR at 0.5 of one or two cases: the worst case's score.
  EXPECT_EQ(set.scores.cvar, min);
  EXPECT_EQ(set.fitness, set.scores.cvar);  // the job's fitness is cvar
  EXPECT_EQ(set.feasible, feasible);
}

// The fitness a run stores for a held-out set whose summary is `set`.
double stored_rank(const Job& job, const SetFigures& set,
                   std::span<const EvaluationResult> results) {
  return ranked_fitness(set.fitness, constraint_violation(job.constraints, results));
}

TEST_F(HeldOutSummaryTest, GivesTheSelectedRulesOnTrainingValidationAndTestFromTheStoredRows) {
  const Job job = held_out_job();
  train_job(job);
  const BestView best = best_view(*store, run, false);
  ASSERT_TRUE(best.held_out);
  const HeldOutSummary& s = *best.held_out;
  EXPECT_EQ(s.gen, best.best.gen);
  EXPECT_EQ(s.idx, best.best.idx);
  expect_figures(s.training, best.best.results, job);

  std::optional<HeldOutScore> validation;
  for (const HeldOutScore& v : store->validation_scores(run.id, s.gen)) {
    if (v.index == s.idx) validation = v;
  }
  ASSERT_TRUE(validation && s.validation);
  expect_figures(*s.validation, validation->results, job);
  // The run stored the ranked fitness: the job's, or below -1e6 by the violation.
  EXPECT_EQ(stored_rank(job, *s.validation, validation->results), validation->fitness);

  const std::optional<StoredHeldOut> test = store->test_scores(run.id);
  ASSERT_TRUE(test && s.test);
  expect_figures(*s.test, test->score.results, job);
  EXPECT_EQ(stored_rank(job, *s.test, test->score.results), test->score.fitness);
  ASSERT_TRUE(s.gap);
  EXPECT_EQ(s.gap->fitness, s.training.fitness - s.test->fitness);
  EXPECT_EQ(s.gap->cvar, s.training.scores.cvar - s.test->scores.cvar);
}

TEST_F(HeldOutSummaryTest, TrainingFitnessIsTheJobsFitnessNotTheRankedOne) {
  Job job = held_out_job();
  job.constraints.burr_left = 1e-3;  // no pass leaves so little: every individual is infeasible
  train_job(job);
  const BestView best = best_view(*store, run, false);
  ASSERT_TRUE(best.held_out);
  ASSERT_TRUE(best.best.violation && !best.best.violation->feasible());
  EXPECT_LT(best.best.fitness, -1e6);  // the stored, ranked fitness
  EXPECT_EQ(best.held_out->training.fitness, best.held_out->training.scores.cvar);
  EXPECT_EQ(best.held_out->training.feasible, 0);
}

TEST_F(HeldOutSummaryTest, EachHeldOutWorkpieceSaysByHowMuchItMissesEachBound) {
  const Job job = held_out_job();
  train_job(job);
  const HeldOutSummary s = *best_view(*store, run, false).held_out;
  ASSERT_EQ(s.workpieces.size(), 3u);
  const std::vector<std::string> names = {"case2", "case3", "case3 (Ke1=5000)"};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const HeldOutWorkpiece& w = s.workpieces[i];
    EXPECT_EQ(w.set, i == 0 ? HeldOutSet::validation : HeldOutSet::test);
    EXPECT_EQ(w.name, names[i]);
    ASSERT_TRUE(w.violation);
    EXPECT_DOUBLE_EQ(*w.violation->burr_left, w.result.max_burr_left * 1e3 - 0.5);
    EXPECT_DOUBLE_EQ(*w.violation->max_force, max_force_of(w.result) - 30);
    EXPECT_FALSE(w.violation->gouge);  // no gouge bound
    EXPECT_EQ(w.violation->feasible(),
              !w.result.failed() && *w.violation->burr_left <= 0 && *w.violation->max_force <= 0);
  }
  const nlohmann::json json = held_out_summary_json(s);
  EXPECT_EQ(json["workpieces"][2]["case"], "case3 (Ke1=5000)");
  EXPECT_EQ(json["workpieces"][2]["set"], "test");
  EXPECT_EQ(json["workpieces"][2]["constraints"]["burr_left_miss"],
            *s.workpieces[2].violation->burr_left);
  EXPECT_EQ(json["test"]["workpieces"], 2);
  EXPECT_EQ(json["gap"]["fitness"], s.gap->fitness);
}

TEST_F(HeldOutSummaryTest, BestAndTheRunViewCarryItAndTheListingTheValidationBest) {
  train_job(held_out_job());
  const BestView best = best_view(*store, run, false);
  const nlohmann::json summary = held_out_summary_json(*best.held_out);
  EXPECT_EQ(best_view_json(best)["held_out"], summary);
  EXPECT_EQ(run_view_json(run_view(*store, run))["held_out"], summary);
  EXPECT_EQ(run_listing_json(*store, run)["validation_best"], summary["validation"]["fitness"]);
}

TEST_F(HeldOutSummaryTest, ARunWithoutHeldOutSetsHasNoneAndItsViewsNoKeyForIt) {
  Job job = held_out_job();
  job.validation.clear();
  job.test.clear();
  train_job(job);
  const BestView best = best_view(*store, run, false);
  EXPECT_FALSE(best.held_out);
  EXPECT_FALSE(best_view_json(best).contains("held_out"));
  EXPECT_FALSE(run_view_json(run_view(*store, run)).contains("held_out"));
  EXPECT_FALSE(run_listing_json(*store, run).contains("validation_best"));
}

}  // namespace
}  // namespace deburr
