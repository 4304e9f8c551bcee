// The service layer on its own, without a command-line process: training,
// interrupting and resuming through train(), the summary it returns, its
// refusals, and refinement, scoring and explaining through their entry points.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>

#include "core/input_error.hpp"
#include "optimizer/population_evaluator.hpp"
#include "optimizer/workpiece_set.hpp"
#include "service/refinement_service.hpp"
#include "service/rule_analysis.hpp"
#include "service/run_lookup.hpp"
#include "service/training_service.hpp"
#include "storage/run_store.hpp"
#include "support/same_result.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

Job service_job() {
  Job job;
  job.name = "service";
  job.seed = 3;
  job.es.population = 12;
  job.stop.max_generations = 4;
  job.threads = 2;
  return job;
}

// The service job of `optimizer` cut to two generations (of 8 for CMA-ES).
Job short_job(OptimizerKind optimizer) {
  Job job = service_job();
  job.optimizer = optimizer;
  job.cmaes.lambda = 8;
  job.stop.max_generations = 2;
  return job;
}

// Sets a flag once generation `at` is seen: an interrupt at a known point.
struct InterruptAt : GenerationObserver {
  int at;
  std::atomic<bool> flag{false};
  explicit InterruptAt(int generation) : at(generation) {}
  void on_generation(const GenerationRecord& record) override {
    if (record.generation == at) flag.store(true);
  }
};

class Service : public test::TempDirTest {
 protected:
  std::string path(const std::string& name) { return dir + "/" + name; }
  const EvaluatorFactory factory;
};

TEST_F(Service, TrainsANewRunAndSummarisesIt) {
  const std::string db = path("runs.db");
  std::optional<std::int64_t> started;
  TrainingHooks hooks;
  hooks.on_start = [&](const StartedRun& run) {
    started = run.id;
    EXPECT_EQ(run.name, "service");
    EXPECT_FALSE(run.continues_after);
    EXPECT_EQ(run.evaluator.backend, Backend::threads);
    EXPECT_EQ(run.evaluator.threads, 2);
  };
  const TrainingSummary s = train(db, NewTraining{service_job(), "seed = 3\n", {}}, factory, hooks);
  EXPECT_EQ(started, 1);
  EXPECT_EQ(s.run, 1);
  EXPECT_EQ(s.stop_reason, StopReason::max_generations);
  EXPECT_FALSE(s.interrupted());
  EXPECT_FALSE(s.discarded_generation);
  EXPECT_EQ(s.last_generation, 4);
  EXPECT_EQ(s.evaluations, 12 + 4 * 11);  // the elite is carried
  EXPECT_EQ(s.session_evaluations, s.evaluations);
  EXPECT_EQ(s.objective, "line");
  EXPECT_EQ(s.evaluator.text(), "2 thread(s)");
  ASSERT_TRUE(s.best && s.best_initial);
  EXPECT_EQ(s.best_initial->gen, 0);
  EXPECT_GE(s.best->fitness, s.best_initial->fitness);
  EXPECT_EQ(test::sql_value(db, "SELECT gen FROM generations ORDER BY best DESC, gen LIMIT 1"),
            std::to_string(s.best->gen));
  EXPECT_GT(s.wall_seconds, 0);
  EXPECT_GE(s.storage_share(), 0);
  EXPECT_LT(s.storage_share(), 1);
  EXPECT_EQ(test::sql_value(db, "SELECT status || ' ' || threads || ' ' || job_given FROM runs"),
            "finished 2 seed = 3\n");
}

// A job with constraints trains with either optimizer, and every stored
// individual's feasibility, violation and misses are those its stored
// results give; an unconstrained run stores them NULL.
TEST_F(Service, AConstrainedJobStoresEachIndividualsViolationAsItsResultsGiveIt) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    Job job = short_job(optimizer);
    job.constraints = {1.0, 0.5, 40, 0.0};  // any share removed meets 0: its margin stored
    job.cases = {{"case1", ""}, {"case3", ""}};
    const int cases = 2;
    const std::string db = path(std::string(enum_name(optimizer)) + "-constrained.db");
    train(db, NewTraining{job, "", {}}, factory);
    Database file(db, Database::Access::read);
    RunStore store(file);
    int feasible = 0, infeasible = 0;
    for (const StoredIndividual& ind : store.individuals(1, std::nullopt, cases)) {
      SCOPED_TRACE(ind.gen * 100 + ind.idx);
      ASSERT_TRUE(ind.violation);
      const Violation expected = constraint_violation(job.constraints, ind.results);
      EXPECT_EQ(ind.violation->total, expected.total);
      EXPECT_EQ(ind.violation->burr_left, expected.burr_left);
      EXPECT_EQ(ind.violation->gouge, expected.gouge);
      EXPECT_EQ(ind.violation->max_force, expected.max_force);
      EXPECT_EQ(ind.violation->removed, expected.removed);
      ASSERT_TRUE(ind.violation->removed);
      ++(expected.feasible() ? feasible : infeasible);
    }
    EXPECT_GT(feasible, 0);
    EXPECT_GT(infeasible, 0);
    EXPECT_EQ(test::sql_value(db,
                              "SELECT count(*) FROM individuals WHERE feasible != "
                              "(violation = 0)"),
              "0");
    EXPECT_EQ(test::sql_value(db,
                              "SELECT count(*) FROM runs WHERE json_extract(job_resolved, "
                              "'$.constraints.gouge') = 0.5"),
              "1");
  }
  const std::string plain = path("unconstrained.db");
  train(plain, NewTraining{service_job(), "", {}}, factory);
  EXPECT_EQ(test::sql_value(plain,
                            "SELECT count(*) FROM individuals WHERE feasible IS NOT NULL "
                            "OR violation IS NOT NULL OR burr_left_miss IS NOT NULL"),
            "0");
}

// A cvar job trains with either optimizer, and every stored generation's
// best fitness is its stored best_cvar_score, which the best's stored case
// scores give, between their min and their mean.
TEST_F(Service, ACvarJobStoresItsBestFitnessAsTheBestsCvarScore) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    Job job = short_job(optimizer);
    job.cases = {{"case1", ""}, {"case2", ""}, {"case3", ""}};
    job.fitness = Aggregation::cvar;
    job.cvar_alpha = 0.5;
    const std::string db = path(std::string(enum_name(optimizer)) + ".db");
    train(db, NewTraining{job, "", {}}, factory);
    EXPECT_EQ(test::sql_value(db,
                              "SELECT count(*) FROM generations WHERE best = best_cvar_score "
                              "AND best_min_score <= best_cvar_score AND "
                              "best_cvar_score <= best_mean_score + 1e-12"),
              "3");
    Database file(db, Database::Access::read);
    RunStore store(file);
    for (const GenerationSummary& g : store.generations(1)) {
      SCOPED_TRACE(g.gen);
      const std::vector<StoredIndividual> individuals = store.individuals(1, g.gen, 3);
      const std::vector<EvaluationResult>& best = individuals.at(g.best_index).results;
      ASSERT_TRUE(g.best_scores);
      EXPECT_EQ(g.best_scores->cvar, cvar_score(best, 0.5));
      EXPECT_EQ(g.best_scores->mean, mean_score(best));
      EXPECT_EQ(g.best_scores->min, min_score(best));
    }
  }
}

TEST_F(Service, StoresGenerationsWithMoreResultsThanAnInsertBatchHolds) {
  // 60 individuals on 2 cases: 120 results, several insert statements' worth
  // and more than the individuals'.
  Job job = service_job();
  job.cases = {{"case1", ""}, {"case2", ""}};
  job.es.population = 60;
  job.stop.max_generations = 1;
  const std::string db = path("runs.db");
  const TrainingSummary s = train(db, NewTraining{job, "", {}}, factory);
  EXPECT_EQ(s.last_generation, 1);
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM results"), "240");
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM individuals"), "120");
}

TEST_F(Service, AnInterruptedRunResumesToTheUninterruptedResult) {
  const std::string whole = path("whole.db"), cut = path("cut.db");
  train(whole, NewTraining{service_job(), "", {}}, factory);

  InterruptAt interrupt(1);
  TrainingHooks hooks;
  hooks.observers = {&interrupt};
  hooks.interrupt = &interrupt.flag;
  hooks.commit_interval = kMaxCommitInterval;  // nothing is committed before the stop
  const TrainingSummary first = train(cut, NewTraining{service_job(), "", {}}, factory, hooks);
  EXPECT_TRUE(first.interrupted());
  EXPECT_EQ(first.last_generation, 1);       // both generations, stored by the stop's commit
  EXPECT_FALSE(first.discarded_generation);  // set between generations: none was cut short
  EXPECT_EQ(test::sql_value(cut, "SELECT status FROM runs"), "interrupted");

  std::optional<int> continued;
  TrainingHooks resume_hooks;
  resume_hooks.on_start = [&](const StartedRun& run) { continued = run.continues_after; };
  const TrainingSummary second = train(
      cut, ResumeTraining{"service", 1, Backend::threads, {}, std::nullopt}, factory, resume_hooks);
  EXPECT_EQ(continued, 1);
  EXPECT_EQ(second.last_generation, 4);
  EXPECT_EQ(first.session_evaluations, 12 + 11);
  EXPECT_EQ(second.evaluations, 12 + 4 * 11);
  EXPECT_EQ(second.session_evaluations, 3 * 11);  // generations 2 to 4
  EXPECT_EQ(second.evaluator.threads, 1);
  EXPECT_EQ(test::run_content(cut, 1), test::run_content(whole, 1));
}

// Through the results file: an IPOP run's generations hold 10, 4, 8 and then
// 16 individuals, and a run interrupted within its second restart resumes
// from what was stored to the uninterrupted run's rows, bit for bit.
TEST_F(Service, AnIpopRunInterruptedInItsSecondRestartResumesToTheUninterruptedResult) {
  Job job = service_job();
  job.optimizer = OptimizerKind::cmaes;
  job.cmaes.lambda = 4;
  job.cmaes.restarts = 2;
  job.cmaes.restart_condition = 1;  // a restart after each search's first update
  job.stop.max_generations = 6;
  const std::string whole = path("whole.db"), cut = path("cut.db");
  train(whole, NewTraining{job, "", {}}, factory);
  EXPECT_EQ(test::sql_rows(whole,
                           "SELECT gen, count(*), json_extract(optimizer_state, '$.restart') "
                           "FROM individuals JOIN generations USING (run_id, gen) GROUP BY gen"),
            (std::vector<std::string>{"0|10|0", "1|4|0", "2|8|1", "3|16|2", "4|16|2", "5|16|2",
                                      "6|16|2"}));

  InterruptAt interrupt(4);  // the second restart's second generation
  TrainingHooks hooks;
  hooks.observers = {&interrupt};
  hooks.interrupt = &interrupt.flag;
  EXPECT_EQ(train(cut, NewTraining{job, "", {}}, factory, hooks).last_generation, 4);
  EXPECT_EQ(train(cut, ResumeTraining{"service", 1, Backend::threads, {}, std::nullopt}, factory)
                .last_generation,
            6);
  EXPECT_EQ(test::run_content(cut, 1), test::run_content(whole, 1));
}

TEST_F(Service, RefusesAFinishedRunAndABadJobLeavingTheFileAsItWas) {
  const std::string db = path("runs.db");
  train(db, NewTraining{service_job(), "", {}}, factory);
  const std::vector<std::string> before = test::run_content(db, 1);
  try {
    train(db, ResumeTraining{"1", std::nullopt, std::nullopt, {}, std::nullopt}, factory);
    FAIL() << "a finished run was resumed";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "run 1 is finished (max_generations): there is nothing to resume");
  }
  EXPECT_EQ(test::run_content(db, 1), before);

  Job bad = service_job();
  bad.name = "123";
  EXPECT_THROW(train(path("new.db"), NewTraining{bad, "", {}}, factory), InputError);
  TrainingHooks bad_interval;
  bad_interval.commit_interval = -1;
  EXPECT_THROW(train(path("new.db"), NewTraining{service_job(), "", {}}, factory, bad_interval),
               InputError);
  EXPECT_FALSE(std::filesystem::exists(path("new.db")));
}

TEST_F(Service, WithoutAnMpiWorldEveryBackendIsThreads) {
  EXPECT_EQ(factory.resolve(Backend::automatic), Backend::threads);
  EXPECT_EQ(factory.resolve(Backend::mpi), Backend::threads);
  EXPECT_EQ(factory.resolve(Backend::threads), Backend::threads);
  const Job job = service_job();
  const Problem problem = make_problem(job);
  const Evaluator made = factory.make(job, problem, Backend::mpi, 3);
  EXPECT_EQ(made.info.backend, Backend::threads);
  EXPECT_EQ(made.info.threads, 3);
}

TEST_F(Service, RefinesScoresAndExplainsAStoredRun) {
  const std::string db = path("runs.db");
  const TrainingSummary trained = train(db, NewTraining{service_job(), "", {}}, factory);

  const std::atomic<bool> never{false};
  RefineRequest request{"1", "best", {}, 1, Backend::automatic};
  request.config.max_evals = 6;
  const RefinementSummary refined = refine_run(db, request, factory, never);
  EXPECT_EQ(refined.id, 1);
  EXPECT_EQ(refined.result.evaluations, 6);
  EXPECT_EQ(refined.result.start_fitness, trained.best->fitness);
  EXPECT_GE(refined.result.best_fitness, refined.result.start_fitness);
  EXPECT_EQ(test::sql_value(db, "SELECT count(*) FROM refinement_evaluations"), "6");

  const std::vector<RuleSet> rules = best_rules_of_runs(db, {"service"}, {});
  ASSERT_EQ(rules.size(), 1u);
  EXPECT_EQ(rules[0].genes, trained.best->genes);
  const RuleScores scores =
      score_rules(rules[0], service_job().cases, factory, Backend::automatic, 1);
  EXPECT_EQ(scores.mean, trained.best->fitness);
  EXPECT_EQ(scores.min, trained.best->fitness);

  const Explanation explained = explain_run(db, "1", 0, 3, factory, Backend::automatic, 2);
  EXPECT_EQ(explained.chosen.genes, trained.best_initial->genes);
  EXPECT_EQ(explained.report.fitness, trained.best_initial->fitness);
  EXPECT_FALSE(explained.report.rules.empty());
}

// A job that resamples its drawn set every 2 generations, with an elite to
// carry across the epochs and a validation set, on `threads`.
Job resampling_job(int threads, int resample = 2) {
  Job job = parse_job_toml(
      "name = \"service\"\nseed = 3\ncases = [\"case1\", { generate = 2, seed = 11 }]\n"
      "validation = [\"case2\"]\nvalidation_top_k = 2\n[es]\npopulation = 6\nelite = 1\n"
      "[stop]\nmax_generations = 4\n",
      "job.toml", ".");
  job.resample = resample;
  job.threads = threads;
  return job;
}

// Resampled, with validation on: the same rows on 1 and 2 threads, and after
// an interrupt at the end of an epoch (the resumed run starts the next one)
// or within one (it goes on in the epoch it stopped in).
TEST_F(Service, AResampledRunIsTheSameOnAnyThreadsAndAfterAnInterruptAndResume) {
  const std::string whole = path("whole.db");
  train(whole, NewTraining{resampling_job(1), "", {}}, factory);
  const std::vector<std::string> reference = test::run_content(whole, 1);
  const std::string two = path("two.db");
  train(two, NewTraining{resampling_job(2), "", {}}, factory);
  EXPECT_EQ(test::run_content(two, 1), reference);
  for (int at : {1, 2}) {
    SCOPED_TRACE(at);
    const std::string cut = path("cut" + std::to_string(at) + ".db");
    InterruptAt interrupt(at);
    TrainingHooks hooks;
    hooks.observers = {&interrupt};
    hooks.interrupt = &interrupt.flag;
    EXPECT_EQ(train(cut, NewTraining{resampling_job(2), "", {}}, factory, hooks).last_generation,
              at);
    train(cut, ResumeTraining{"service", 1, Backend::threads, {}, std::nullopt}, factory);
    EXPECT_EQ(test::run_content(cut, 1), reference);
  }
}

// Epoch 0 (generations 0 and 1) is the run without resample, bit for bit;
// each stored individual's results are its chromosome's on its generation's
// epoch's set, the elite carried into an epoch's first generation scored
// again there and counted, and show lists each generation's cases.
TEST_F(Service, EachGenerationIsScoredOnItsEpochsSetItsElitesScoredAgain) {
  const std::string resampled = path("resampled.db"), fixed = path("fixed.db");
  const Job job = resampling_job(2);
  train(resampled, NewTraining{job, "", {}}, factory);
  train(fixed, NewTraining{resampling_job(2, 0), "", {}}, factory);
  const std::string first_epoch =
      "SELECT gen, idx, fitness, case_index, score FROM individuals JOIN results "
      "USING (run_id, gen, idx) WHERE gen < 2 ORDER BY gen, idx, case_index";
  EXPECT_EQ(test::sql_rows(resampled, first_epoch), test::sql_rows(fixed, first_epoch));
  EXPECT_NE(test::sql_value(resampled, "SELECT best FROM generations WHERE gen = 2"),
            test::sql_value(fixed, "SELECT best FROM generations WHERE gen = 2"));
  // The elite is evaluated again at each epoch's start, and only there.
  EXPECT_EQ(test::sql_rows(resampled, "SELECT evaluated FROM generations ORDER BY gen"),
            (std::vector<std::string>{"6", "5", "6", "5", "6"}));

  Database db(resampled, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run("1");
  RunByGeneration labelled(run);
  for (int gen = 0; gen <= 4; ++gen) {
    SCOPED_TRACE(gen);
    const Job scored_with = epoch_job(job, gen / 2);
    EXPECT_EQ(labelled.at(gen).case_names, case_labels(scored_with.cases));
    const Problem problem = make_problem(scored_with);
    ThreadPoolEvaluator alone(problem, 1);
    for (const StoredIndividual& ind : store.individuals(run.id, gen, 3)) {
      std::vector<EvaluationResult> results(3);
      const Genes genes[] = {ind.genes};
      alone.evaluate(genes, results);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(ind.results[c].score, results[c].score) << "individual " << ind.idx;
      }
    }
  }
  EXPECT_EQ(labelled.at(1).case_names, run.case_names);
  EXPECT_TRUE(labelled.at(2).case_names[1].starts_with("seed11/e1/"))
      << labelled.at(2).case_names[1];
}

// A job that resamples every generation, every set of it drawn or a profile
// (with a setting of its own) so that each can be written as a workpiece set.
Job written_sets_job() {
  Job job = parse_job_toml(
      "name = \"sets\"\nseed = 5\nresample = 1\nvalidation_top_k = 2\n"
      "cases = [{ generate = 2, seed = 11 }, { case = \"profiles/terrace.csv\", settings = { Ke1 = "
      "8000 } }]\n"
      "validation = [{ generate = 2, seed = 21 }]\ntest = [{ generate = 1, seed = 31 }]\n"
      "[es]\npopulation = 4\nelite = 1\n[stop]\nmax_generations = 1\n",
      "job.toml", test::data_path("golden"));
  job.threads = 2;
  return job;
}

// `cases` written as a workpiece set into `folder` and read back, as a job
// naming its manifest reads it.
std::vector<CaseSpec> written_and_read_back(const RunCases& cases, const std::string& folder) {
  write_workpiece_set(folder, workpieces_of_cases(cases.cases), cases.description);
  return workpiece_set_cases(folder + "/" + std::string(kManifestName), ".");
}

// Each of `results` holds the same bits as the rules `genes` score on `cases`
// under `settings`.
void expect_scored_alike(const Genes& genes, const Settings& settings,
                         const std::vector<CaseSpec>& cases,
                         const std::vector<EvaluationResult>& results,
                         const EvaluatorFactory& factory) {
  const RuleScores scores =
      score_rules(RuleSet{"rules", genes, settings}, cases, factory, Backend::threads, 1);
  ASSERT_EQ(scores.results.size(), results.size());
  for (std::size_t c = 0; c < results.size(); ++c) {
    EXPECT_TRUE(same_result(scores.results[c], results[c])) << cases[c].name;
  }
}

// The training set of a generation in epoch 1, and the validation and test
// sets, written out and named as a set score the rules as the run stored
// them, bit for bit.
TEST_F(Service, ARunsSetsWrittenOutScoreItsRulesAsTheRunDid) {
  const std::string db = path("sets.db");
  train(db, NewTraining{written_sets_job(), "", {}}, factory);
  Database database(db, Database::Access::read);
  RunStore store(database);
  const RunInfo run = store.find_run("sets");
  const Settings settings = stored_job(run).settings;

  const RunCases epoch1 = training_cases_of(run, 1);
  EXPECT_EQ(epoch1.description, "the training set of generation 1 (epoch 1) of run 1 (sets)");
  ASSERT_EQ(epoch1.cases.size(), 3u);
  EXPECT_TRUE(epoch1.cases[0].name.starts_with("seed11/e1/")) << epoch1.cases[0].name;
  const std::vector<CaseSpec> training = written_and_read_back(epoch1, path("train"));
  for (const StoredIndividual& ind : individuals_of_generation(store, run, 1)) {
    SCOPED_TRACE(ind.idx);
    expect_scored_alike(ind.genes, settings, training, ind.results, factory);
  }

  const std::vector<CaseSpec> validation =
      written_and_read_back(held_out_cases_of(run, HeldOutSet::validation), path("validation"));
  const std::vector<HeldOutScore> validated = store.validation_scores(run.id, 1);
  ASSERT_EQ(validated.size(), 2u);
  for (const HeldOutScore& score : validated) {
    expect_scored_alike(individuals_of_generation(store, run, 1)[score.index].genes, settings,
                        validation, score.results, factory);
  }

  const std::vector<CaseSpec> test_set =
      written_and_read_back(held_out_cases_of(run, HeldOutSet::test), path("test"));
  const std::optional<StoredHeldOut> tested = store.test_scores(run.id);
  ASSERT_TRUE(tested);
  expect_scored_alike(individuals_of_generation(store, run, tested->gen)[tested->score.index].genes,
                      settings, test_set, tested->score.results, factory);
}

}  // namespace
}  // namespace deburr
