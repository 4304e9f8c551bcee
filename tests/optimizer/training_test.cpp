#include "optimizer/training.hpp"

#include <gtest/gtest.h>

#include "optimizer/constraints.hpp"
#include "support/collector.hpp"
#include "support/same_result.hpp"

namespace deburr {
namespace {

using test::Collector;

Job small_job(OptimizerKind optimizer = OptimizerKind::es) {
  Job job;
  job.optimizer = optimizer;
  job.seed = 3;
  job.es.population = 12;
  job.stop.max_generations = 6;
  job.cases = {{"case1", ""}, {"case3", ""}};
  return job;
}

std::vector<GenerationRecord> train(const Job& job, int threads,
                                    std::optional<StopReason>* reason = nullptr) {
  Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, threads);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  Collector collector;
  GenerationObserver* observers[] = {&collector};
  std::atomic<bool> interrupt{false};
  StopReason stop = trainer.run(observers, interrupt);
  if (reason) *reason = stop;
  return collector.records;
}

void expect_identical(const std::vector<GenerationRecord>& a,
                      const std::vector<GenerationRecord>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t g = 0; g < a.size(); ++g) {
    EXPECT_EQ(a[g].population, b[g].population) << "generation " << g;
    EXPECT_EQ(a[g].carried_from, b[g].carried_from);
    ASSERT_EQ(a[g].fitness.size(), b[g].fitness.size());
    for (std::size_t i = 0; i < a[g].fitness.size(); ++i) {
      EXPECT_TRUE(same_bits(a[g].fitness[i], b[g].fitness[i])) << "generation " << g << " " << i;
    }
    for (std::size_t r = 0; r < a[g].results.size(); ++r) {
      EXPECT_TRUE(same_bits(a[g].results[r].score, b[g].results[r].score));
      EXPECT_EQ(a[g].results[r].count, b[g].results[r].count);
    }
    EXPECT_TRUE(same_bits(a[g].mean, b[g].mean));
    ASSERT_TRUE(a[g].best_scores && b[g].best_scores);
    EXPECT_TRUE(same_bits(a[g].best_scores->mean, b[g].best_scores->mean));
    EXPECT_TRUE(same_bits(a[g].best_scores->min, b[g].best_scores->min));
    EXPECT_TRUE(same_bits(a[g].best_scores->cvar, b[g].best_scores->cvar));
    EXPECT_EQ(a[g].evaluations, b[g].evaluations);
  }
}

TEST(Training, OneAndTwoThreadsGiveBitIdenticalGenerations) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    expect_identical(train(small_job(optimizer), 1), train(small_job(optimizer), 2));
  }
}

// A small job of three cases whose fitness averages the worst two of them.
Job cvar_job(OptimizerKind optimizer) {
  Job job = small_job(optimizer);
  job.cases.push_back({"case2", ""});
  job.fitness = Aggregation::cvar;
  job.cvar_alpha = 0.5;
  job.stop.max_generations = 3;
  return job;
}

TEST(Training, ACvarJobGivesBitIdenticalGenerationsOnOneAndTwoThreads) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    expect_identical(train(cvar_job(optimizer), 1), train(cvar_job(optimizer), 2));
  }
}

// Each generation's best: its fitness is the cvar of its case scores, and
// the three figures are theirs.
// A small job with bounds that some individuals of case1 and case3 meet
// and others miss (their burr left is 0.1 to 3.5 mm, their forces 30 to
// 40 N), and some of whose passes fail.
Job constrained_job(OptimizerKind optimizer,
                    Constraints constraints = {1.0, std::nullopt, 40, std::nullopt}) {
  Job job = small_job(optimizer);
  job.stop.max_generations = 4;
  job.constraints = constraints;
  return job;
}

TEST(Training, AConstrainedJobRanksByTheViolationItsResultsGive) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    const Job job = constrained_job(optimizer);
    const Problem problem = make_problem(job);
    int feasible = 0, infeasible = 0;
    for (const GenerationRecord& record : train(job, 2)) {
      ASSERT_EQ(record.violations.size(), record.population.size());
      for (int i = 0; i < static_cast<int>(record.population.size()); ++i) {
        const Violation v = constraint_violation(job.constraints, record.results_of(i));
        EXPECT_TRUE(same_bits(record.violations[i].total, v.total));
        EXPECT_TRUE(
            same_bits(record.fitness[i], ranked_fitness(problem.fitness(record.results_of(i)), v)));
        ++(v.feasible() ? feasible : infeasible);
      }
    }
    EXPECT_GT(feasible, 0);
    EXPECT_GT(infeasible, 0);
  }
}

TEST(Training, AConstrainedJobGivesBitIdenticalGenerationsOnOneAndTwoThreads) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    expect_identical(train(constrained_job(optimizer), 1), train(constrained_job(optimizer), 2));
  }
}

// A small job of case1 and case3 in which no pass fails (seen in its
// generations), so that a loose bound leaves every individual feasible.
Job no_failure_job(OptimizerKind optimizer) {
  Job job = small_job(optimizer);
  job.seed = optimizer == OptimizerKind::es ? 5 : 3;
  job.es.population = 10;
  job.cmaes = CmaesConfig{.lambda = 8, .sigma = 0.5};
  job.stop.max_generations = 3;
  return job;
}

TEST(Training, ALooseConstraintLeavesEveryoneFeasibleAndTheRunBitIdentical) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    Job loose = no_failure_job(optimizer);
    loose.constraints = {1000, 1000, 1e6, 0};
    const std::vector<GenerationRecord> constrained = train(loose, 2);
    for (const GenerationRecord& record : constrained) {
      for (const EvaluationResult& r : record.results) ASSERT_FALSE(r.failed());
      for (const Violation& v : record.violations) EXPECT_TRUE(v.feasible());
    }
    expect_identical(constrained, train(no_failure_job(optimizer), 2));
  }
}

TEST(Training, ACvarJobsFitnessIsItsBestsCvarAmongItsCaseScores) {
  for (OptimizerKind optimizer : {OptimizerKind::es, OptimizerKind::cmaes}) {
    SCOPED_TRACE(enum_name(optimizer));
    for (const GenerationRecord& r : train(cvar_job(optimizer), 2)) {
      SCOPED_TRACE(r.generation);
      const std::span<const EvaluationResult> best = r.results_of(r.best_index);
      ASSERT_TRUE(r.best_scores);
      EXPECT_TRUE(same_bits(r.best_scores->cvar, r.best));
      EXPECT_TRUE(same_bits(r.best_scores->cvar, cvar_score(best, 0.5)));
      EXPECT_TRUE(same_bits(r.best_scores->mean, mean_score(best)));
      EXPECT_TRUE(same_bits(r.best_scores->min, min_score(best)));
      EXPECT_LE(r.best_scores->min, r.best_scores->cvar);
      EXPECT_LE(r.best_scores->cvar, r.best_scores->mean + 1e-12);
    }
  }
}

TEST(Training, MultiCaseFitnessIsTheMeanMinOrCvar) {
  Job job = small_job();
  job.stop.max_generations = 0;
  std::vector<GenerationRecord> mean = train(job, 2);
  job.fitness = Aggregation::min;
  std::vector<GenerationRecord> min = train(job, 2);
  job.fitness = Aggregation::cvar;  // of two cases at the default 0.2: the worst one
  std::vector<GenerationRecord> cvar = train(job, 2);
  job.cvar_alpha = 1;  // both, in ascending order
  std::vector<GenerationRecord> whole = train(job, 2);
  const GenerationRecord& r = mean.front();
  for (std::size_t i = 0; i < r.fitness.size(); ++i) {
    const double a = r.results[2 * i].score, b = r.results[2 * i + 1].score;
    EXPECT_EQ(r.fitness[i], a / 2 + b / 2);
    EXPECT_EQ(min.front().fitness[i], std::min(a, b));
    EXPECT_EQ(cvar.front().fitness[i], std::min(a, b));
    EXPECT_EQ(whole.front().fitness[i], std::min(a, b) / 2 + std::max(a, b) / 2);
  }
}

TEST(Training, StopCriteria) {
  Job job = small_job();
  std::optional<StopReason> reason;
  EXPECT_EQ(train(job, 2, &reason).size(), 7u);  // generation 0 and six rounds
  EXPECT_EQ(reason, StopReason::max_generations);

  job.stop.max_generations = 50;
  job.stop.target_score = 0;  // reached by generation 0
  EXPECT_EQ(train(job, 2, &reason).size(), 1u);
  EXPECT_EQ(reason, StopReason::target_score);

  job.stop.target_score.reset();
  job.stop.stall_generations = 2;
  std::vector<GenerationRecord> records = train(job, 2, &reason);
  EXPECT_EQ(reason, StopReason::stalled);
  ASSERT_GE(records.size(), 3u);
  // The last two rounds found no strictly better best.
  const std::size_t n = records.size();
  double before = records[0].best;
  for (std::size_t g = 1; g + 2 < n; ++g) before = std::max(before, records[g].best);
  EXPECT_LE(records[n - 1].best, before);
  EXPECT_LE(records[n - 2].best, before);
}

// stop.max_evaluations = E starts no generation once E evaluations are done:
// the ES of population 12 and one elite spends 12, then 11 a generation, so
// a budget of 40 ends after generation 3 (45), the first to reach it.
TEST(Training, MaxEvaluationsStopsTheFirstGenerationThatReachesTheBudget) {
  Job job = small_job();
  job.stop.max_generations = 50;
  job.stop.max_evaluations = 40;
  std::optional<StopReason> reason;
  const std::vector<GenerationRecord> records = train(job, 2, &reason);
  EXPECT_EQ(reason, StopReason::max_evaluations);
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[2].evaluations, 34);
  EXPECT_EQ(records[3].evaluations, 45);
}

// Resumes `job` after generation `stop_after` of `whole`, its uninterrupted
// run, and expects the rest of `whole`, bit for bit.
void expect_resumed_run_continues_exactly(const Job& job,
                                          const std::vector<GenerationRecord>& whole,
                                          int stop_after) {
  SCOPED_TRACE("resumed after generation " + std::to_string(stop_after));
  Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  std::vector<double> history;
  for (int g = 0; g <= stop_after; ++g) history.push_back(whole[g].best);
  trainer.resume_after(history, whole[stop_after]);
  Collector collector;
  GenerationObserver* observers[] = {&collector};
  std::atomic<bool> interrupt{false};
  trainer.run(observers, interrupt);
  std::vector<GenerationRecord> expected(whole.begin() + stop_after + 1, whole.end());
  expect_identical(collector.records, expected);
}

// Also under constraints, whose ranked fitness the ES's roulette reads back.
TEST(Training, ResumingAfterAnyGenerationContinuesExactly) {
  for (OptimizerKind kind : {OptimizerKind::es, OptimizerKind::cmaes}) {
    Job constrained = constrained_job(kind);
    constrained.stop.max_generations = small_job(kind).stop.max_generations;
    for (const Job& job : {small_job(kind), constrained}) {
      SCOPED_TRACE(std::string(enum_name(kind)) + (job.constraints.any() ? " constrained" : ""));
      const std::vector<GenerationRecord> whole = train(job, 2);
      for (int stop_after : {0, 2, 5}) expect_resumed_run_continues_exactly(job, whole, stop_after);
    }
  }
}

// CMA-ES restarting after each search's first update (any C but the
// identity exceeds condition number 1), twice: populations 4, 8, then 16.
Job ipop_job() {
  Job job = small_job(OptimizerKind::cmaes);
  job.cmaes.lambda = 4;
  job.cmaes.restarts = 2;
  job.cmaes.restart_condition = 1;
  return job;
}

TEST(Training, IpopRestartsDoubleThePopulationUntilNoRestartIsLeft) {
  std::vector<int> sizes, restarts;
  for (const GenerationRecord& r : train(ipop_job(), 2)) {
    sizes.push_back(static_cast<int>(r.population.size()));
    restarts.push_back(r.optimizer_state["restart"].get<int>());
    EXPECT_EQ(r.optimizer_state["population"].get<int>(), r.generation == 0 ? 4 : sizes.back());
  }
  EXPECT_EQ(sizes, (std::vector<int>{10, 4, 8, 16, 16, 16, 16}));
  EXPECT_EQ(restarts, (std::vector<int>{0, 0, 1, 2, 2, 2, 2}));
}

TEST(Training, AnIpopRunGivesBitIdenticalGenerationsOnOneAndTwoThreads) {
  expect_identical(train(ipop_job(), 1), train(ipop_job(), 2));
}

TEST(Training, AnIpopRunResumedAfterAnyGenerationContinuesExactly) {
  const Job job = ipop_job();
  const std::vector<GenerationRecord> whole = train(job, 2);
  // Before each restart, at the last one's start and within it.
  for (int stop_after : {1, 2, 3, 4}) expect_resumed_run_continues_exactly(job, whole, stop_after);
}

TEST(Training, InterruptFinishesTheGenerationInFlight) {
  struct InterruptAfter : GenerationObserver {
    std::atomic<bool>& flag;
    int after;
    int seen = 0;
    InterruptAfter(std::atomic<bool>& f, int a) : flag(f), after(a) {}
    void on_generation(const GenerationRecord&) override {
      if (++seen == after) flag = true;
    }
  };
  Job job = small_job();
  Problem problem = make_problem(job);
  std::unique_ptr<Optimizer> optimizer = make_optimizer(job);
  ThreadPoolEvaluator evaluator(problem, 2);
  Trainer trainer(*optimizer, evaluator, problem, job.stop);
  std::atomic<bool> interrupt{false};
  InterruptAfter stopper(interrupt, 3);
  GenerationObserver* observers[] = {&stopper};
  EXPECT_EQ(trainer.run(observers, interrupt), StopReason::interrupted);
  EXPECT_EQ(stopper.seen, 3);
}

// The job with a validation set: case2, which training does not see.
Job validated_job() {
  Job job = small_job();
  job.validation = {{"case2", ""}};
  return job;
}

// A trainer of `job` on `threads` with its validation set.
struct ValidatedTrainer {
  ValidatedTrainer(const Job& job, int threads)
      : problem(make_problem(job)),
        validation_problem(make_problem(held_out_job(job, job.validation))),
        optimizer(make_optimizer(job)),
        evaluator(problem, threads),
        validation_evaluator(validation_problem, threads),
        validation{validation_problem, validation_evaluator, job.validation_top_k},
        trainer(*optimizer, evaluator, problem, job.stop, &validation) {}

  // Runs it to its end: every generation, and why it stopped.
  std::pair<std::vector<GenerationRecord>, StopReason> run() {
    Collector collector;
    GenerationObserver* observers[] = {&collector};
    std::atomic<bool> interrupt{false};
    const StopReason stop = trainer.run(observers, interrupt);
    return {collector.records, stop};
  }

  Problem problem, validation_problem;
  std::unique_ptr<Optimizer> optimizer;
  ThreadPoolEvaluator evaluator, validation_evaluator;
  ValidationSet validation;
  Trainer trainer;
};

TEST(Validation, TheTopKAreTheHighestFitnessTheLowerIndexFirstOfEqualOnes) {
  const std::vector<double> fitness = {1, 3, 2, 3, 0, 2};
  EXPECT_EQ(top_by_fitness(fitness, 3), (std::vector<int>{1, 3, 2}));
  EXPECT_EQ(top_by_fitness(fitness, 4), (std::vector<int>{1, 3, 2, 5}));
  EXPECT_EQ(top_by_fitness(fitness, 1), (std::vector<int>{1}));
  EXPECT_EQ(top_by_fitness(fitness, 10), (std::vector<int>{1, 3, 2, 5, 0, 4}));
  const std::vector<HeldOutScore> scores = {{4, 2.0, {}}, {1, 5.0, {}}, {0, 5.0, {}}};
  EXPECT_EQ(validation_best(scores)->index, 0);
  EXPECT_EQ(validation_best({}), nullptr);
}

// Each generation's top k by training fitness are scored on the validation
// set, each result the bits of a single evaluation of that chromosome there,
// the same on 1 and 2 threads.
TEST(Validation, EachGenerationsTopKAreScoredAsSingleEvaluationsWouldScoreThem) {
  const Job job = validated_job();
  const std::vector<GenerationRecord> one = ValidatedTrainer(job, 1).run().first;
  const std::vector<GenerationRecord> two = ValidatedTrainer(job, 2).run().first;
  expect_identical(one, two);
  const Problem validation_problem = make_problem(held_out_job(job, job.validation));
  ThreadPoolEvaluator single(validation_problem, 1);
  ASSERT_EQ(one.size(), 7u);
  for (std::size_t g = 0; g < one.size(); ++g) {
    const GenerationRecord& record = one[g];
    ASSERT_EQ(record.validation.size(), 3u);
    const std::vector<int> top = top_by_fitness(record.fitness, 3);
    for (std::size_t t = 0; t < top.size(); ++t) {
      const HeldOutScore& score = record.validation[t];
      EXPECT_EQ(score.index, top[t]);
      EXPECT_TRUE(same_bits(score.fitness, two[g].validation[t].fitness));
      std::vector<EvaluationResult> alone(1);
      const Genes genes[] = {record.population[score.index]};
      single.evaluate(genes, alone);
      ASSERT_EQ(score.results.size(), 1u);
      EXPECT_TRUE(same_result(score.results[0], alone[0])) << "generation " << g;
      EXPECT_TRUE(same_bits(score.fitness, alone[0].score));
    }
  }
}

// Under [constraints] the validation set ranks as training does: a rule base
// that meets every bound on every validation workpiece above every one that
// does not, so the selected rules meet the tolerance where any top-k does.
TEST(Validation, UnderConstraintsTheValidationFitnessIsTheRankedFitness) {
  Job job = validated_job();
  job.constraints.burr_left = 0.2;  // mm: the Table-1 rules leave more on case2
  const std::vector<GenerationRecord> records = ValidatedTrainer(job, 2).run().first;
  const Problem validation_problem = make_problem(held_out_job(job, job.validation));
  int infeasible = 0;
  for (const GenerationRecord& record : records) {
    for (const HeldOutScore& score : record.validation) {
      EXPECT_TRUE(same_bits(score.fitness, validation_problem.ranked_fitness(score.results)));
      infeasible += !is_feasible_rank(score.fitness);
    }
  }
  EXPECT_GT(infeasible, 0);
}

// stop.validation_stall = G stops once G generations in a row bring no
// strictly better validation best, and not before.
TEST(Validation, ValidationStallStopsAtTheGenerationItCounts) {
  Job job = validated_job();
  job.stop.max_generations = 40;
  job.stop.validation_stall = 3;
  const auto [records, reason] = ValidatedTrainer(job, 2).run();
  ASSERT_EQ(reason, StopReason::validation_stall);
  RunningBest best;
  for (std::size_t g = 0; g < records.size(); ++g) {
    EXPECT_LT(best.stalled, 3) << "generation " << g << " ran after the stall";
    best.add(validation_best(records[g].validation)->fitness);
  }
  EXPECT_EQ(best.stalled, 3);
}

// Resumed after a generation, a run with a validation set goes on as the
// uninterrupted one, its validation bests counted on from the stored ones.
TEST(Validation, AResumedRunContinuesWithItsValidationBestSoFar) {
  Job job = validated_job();
  job.stop.max_generations = 20;
  job.stop.validation_stall = 5;
  const auto [whole, whole_reason] = ValidatedTrainer(job, 1).run();
  ASSERT_GT(whole.size(), 3u);
  const std::size_t stop_after = whole.size() - 3;
  ValidatedTrainer resumed(job, 2);
  std::vector<double> history, validation_history;
  for (std::size_t g = 0; g <= stop_after; ++g) {
    history.push_back(whole[g].best);
    validation_history.push_back(validation_best(whole[g].validation)->fitness);
  }
  resumed.trainer.resume_after(history, whole[stop_after], validation_history);
  const auto [records, reason] = resumed.run();
  EXPECT_EQ(reason, whole_reason);
  expect_identical(records,
                   std::vector(whole.begin() + static_cast<long>(stop_after) + 1, whole.end()));
}

}  // namespace
}  // namespace deburr
