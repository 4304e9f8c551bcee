// Passes stepped several at a time on one thread (evaluate_lanes): every
// lane's result must be bit-identical to a single evaluation, for any number
// of lanes, with passes of every length and every way of ending side by side.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "core/simulator.hpp"
#include "support/same_result.hpp"

namespace deburr {
namespace {

struct LaneTask {
  const Model* model;
  Genes genes;
  const Case* c;
};

class Lanes : public ::testing::Test {
 protected:
  Lanes() {
    Settings paper = settings[0];
    paper.objective = Objective::paper;
    settings[1] = paper;
    for (const Settings& s : settings) {
      models.emplace_back(s);
      for (std::string_view name : builtin_case_names()) {
        cases.push_back(make_builtin_case(name, s));
      }
    }
  }

  // Table-1 chromosome n on case c under objective o (0 line, 1 paper).
  LaneTask task(int o, const Genes& genes, int c) const {
    return {&models[o], genes, &cases[3 * o + c]};
  }

  // Every Table-1 chromosome on every case under both objectives, then 200
  // chromosomes scattered about them, from slightly to wildly (most of the
  // wild ones fail, in every way there is), each on one case under both.
  std::vector<LaneTask> all_tasks() const {
    std::vector<LaneTask> tasks;
    for (int o = 0; o < 2; ++o) {
      for (int n = 0; n < kTable1Count; ++n) {
        for (int c = 0; c < 3; ++c) tasks.push_back(task(o, table1_chromosome(n), c));
      }
    }
    std::mt19937_64 random(13);
    std::normal_distribution<double> normal;
    constexpr double kSpreads[] = {0.5, 3, 15, 60};
    for (int i = 0; i < 200; ++i) {
      Genes genes = table1_chromosome(i % kTable1Count);
      for (double& g : genes) {
        g = std::clamp(g + kSpreads[i % 4] * normal(random), settings[0].gene_min,
                       settings[0].gene_max);
      }
      for (int o = 0; o < 2; ++o) tasks.push_back(task(o, genes, i % 3));
    }
    return tasks;
  }

  Settings settings[2];
  std::vector<Model> models;
  std::vector<Case> cases;
};

// Runs `tasks` through evaluate_lanes with `lanes` lanes, one model at a time
// (a stream serves one model), in an order that mixes long and short passes.
std::vector<EvaluationResult> in_lanes(const std::vector<LaneTask>& tasks, int lanes) {
  std::vector<EvaluationResult> results(tasks.size());
  Workspace ws;
  for (const Model* model : {tasks.front().model, tasks.back().model}) {
    std::size_t next = 0;
    evaluate_lanes(*model, lanes, ws, [&](PassTask& pass) {
      while (next < tasks.size() && tasks[next].model != model) ++next;
      if (next == tasks.size()) return false;
      pass = {&tasks[next].genes, tasks[next].c, &results[next]};
      ++next;
      return true;
    });
  }
  return results;
}

TEST_F(Lanes, EveryLaneIsBitIdenticalToASingleEvaluation) {
  const std::vector<LaneTask> tasks = all_tasks();
  std::vector<EvaluationResult> single(tasks.size());
  Workspace ws;
  std::set<FailReason> endings;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    single[i] = evaluate(*tasks[i].model, tasks[i].genes, *tasks[i].c, ws);
    endings.insert(single[i].fail_reason);
  }
  // The set holds passes that end in each way SPEC 4 knows.
  EXPECT_EQ(endings, (std::set<FailReason>{FailReason::none, FailReason::too_slow,
                                           FailReason::force_limit, FailReason::unstable}));
  for (int lanes = 1; lanes <= kMaxLanes; ++lanes) {
    const std::vector<EvaluationResult> batched = in_lanes(tasks, lanes);
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      ASSERT_TRUE(same_result(batched[i], single[i])) << lanes << " lanes, task " << i;
    }
  }
}

TEST_F(Lanes, FewerTasksThanLanesAndNoneAtAll) {
  const std::vector<LaneTask> tasks = {task(0, table1_chromosome(2), 1),
                                       task(0, table1_chromosome(5), 2)};
  const std::vector<EvaluationResult> batched = in_lanes(tasks, kMaxLanes);
  Workspace ws;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_TRUE(same_result(batched[i], evaluate(models[0], tasks[i].genes, *tasks[i].c, ws)));
  }
  int asked = 0;
  evaluate_lanes(models[0], 4, ws, [&](PassTask&) {
    ++asked;
    return false;
  });
  EXPECT_EQ(asked, 1);
}

// The task queue relies on it: next() is called with the lane's last task,
// none for the lane's first call, else the pass just ended with its result
// written and its id as handed out, so that the queue can tell when a group
// of tasks is complete.
TEST_F(Lanes, EachCallCarriesThePassThatJustEndedWithItsResult) {
  std::vector<LaneTask> tasks;
  for (int n = 0; n < kTable1Count; ++n) tasks.push_back(task(0, table1_chromosome(n), n % 3));
  std::vector<EvaluationResult> single;
  Workspace ws;
  for (const LaneTask& t : tasks) single.push_back(evaluate(models[0], t.genes, *t.c, ws));
  constexpr int kLanesHere = 4;
  std::vector<EvaluationResult> results(tasks.size());
  std::vector<int> reported(tasks.size(), 0);
  std::size_t next = 0;
  int first_calls = 0;
  evaluate_lanes(models[0], kLanesHere, ws, [&](PassTask& pass) {
    if (pass.result == nullptr) {
      ++first_calls;
    } else {
      const std::size_t i = static_cast<std::size_t>(pass.result - results.data());
      EXPECT_LT(i, next) << "a task not handed out yet";
      EXPECT_EQ(pass.genes, &tasks[i].genes);
      EXPECT_EQ(pass.id, 100 + static_cast<long>(i));
      EXPECT_TRUE(same_result(*pass.result, single[i])) << "task " << i << " not written yet";
      ++reported[i];
    }
    if (next == tasks.size()) return false;
    pass = {&tasks[next].genes, tasks[next].c, &results[next], 100 + static_cast<long>(next)};
    ++next;
    return true;
  });
  EXPECT_EQ(first_calls, kLanesHere);
  EXPECT_EQ(reported, std::vector<int>(tasks.size(), 1));
}

TEST_F(Lanes, ALaneCountOutsideOneToEightIsRefused) {
  Workspace ws;
  auto none = [](PassTask&) { return false; };
  EXPECT_THROW(evaluate_lanes(models[0], 0, ws, none), std::invalid_argument);
  EXPECT_THROW(evaluate_lanes(models[0], kMaxLanes + 1, ws, none), std::invalid_argument);
}

}  // namespace
}  // namespace deburr
