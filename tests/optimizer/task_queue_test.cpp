// The queue the evaluators' lanes take their passes from (TaskQueue): every
// task evaluated once, bit-identical to a single evaluation, on any threads
// and lanes and in workspaces kept from run to run; groups counted finished
// in order and only once every result is written; tasks taken from the
// front for elsewhere; a stop or an exception ends the hand-out.
#include "optimizer/task_queue.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "optimizer/job.hpp"
#include "support/same_result.hpp"

namespace deburr {
namespace {

class TaskQueueTest : public ::testing::Test {
 protected:
  TaskQueueTest() : problem(make_problem(two_cases())), chromosomes(table1_chromosomes()) {
    Workspace ws;
    for (const Genes& genes : chromosomes) {
      for (const Case& c : problem.cases) single.push_back(evaluate(problem.model, genes, c, ws));
    }
  }

  static Job two_cases() {
    Job job;
    job.cases = {{"case1", ""}, {"case2", ""}};
    return job;
  }

  long tasks() const { return static_cast<long>(single.size()); }

  // Whether results[i] is task first_task + i, evaluated.
  bool evaluated(std::span<const EvaluationResult> results, long first_task) const {
    for (std::size_t i = 0; i < results.size(); ++i) {
      if (!same_result(results[i], single[first_task + i])) return false;
    }
    return true;
  }

  Problem problem;
  std::vector<Genes> chromosomes;
  std::vector<EvaluationResult> single;  // every task evaluated on its own, in task order
};

TEST_F(TaskQueueTest, EveryTaskIsEvaluatedAsOnItsOwnOnAnyThreadsInWorkspacesKeptFromRunToRun) {
  for (int threads = 1; threads <= 3; ++threads) {
    std::vector<Workspace> workspaces(threads);
    for (int lanes : {1, 4, kMaxLanes}) {
      SCOPED_TRACE(std::to_string(threads) + " thread(s) x " + std::to_string(lanes) + " lanes");
      std::vector<EvaluationResult> results(single.size());
      TaskQueue queue(problem, nullptr);
      queue.add(chromosomes, 0, 0, results);
      EXPECT_EQ(queue.left(), tasks());
      queue.run(lanes, workspaces);
      EXPECT_EQ(queue.left(), 0);
      EXPECT_TRUE(evaluated(results, 0));
      EXPECT_EQ(queue.pop_finished(), 1);
    }
  }
}

// A worker's chunks: groups that start inside a batch, each holding the
// chromosomes it needs.
TEST_F(TaskQueueTest, GroupsAreCountedFinishedInOrderOnceEveryResultIsWritten) {
  // Tasks 3..8, 9, 10..19: chromosomes 1..4, 4, 5..9 (two cases each).
  const std::span<const Genes> all(chromosomes);
  std::vector<EvaluationResult> a(6), b(1), c(10);
  TaskQueue queue(problem, nullptr);
  queue.add(all.subspan(1, 4), 1, 3, a);
  queue.add(all.subspan(4, 1), 4, 9, b);
  queue.add(all.subspan(5, 5), 5, 10, c);
  EXPECT_EQ(queue.pop_finished(), 0);
  const std::span<EvaluationResult> groups[] = {a, b, c};
  const long first_tasks[] = {3, 9, 10};
  int popped = 0;
  auto check_popped = [&] {
    for (int n = queue.pop_finished(); n > 0; --n, ++popped) {
      EXPECT_TRUE(evaluated(groups[popped], first_tasks[popped])) << "group " << popped;
    }
  };
  std::vector<Workspace> workspaces(2);
  queue.run(4, workspaces, check_popped);
  check_popped();
  EXPECT_EQ(popped, 3);
}

// One thread of two lanes, a long pass in the first group and a short one
// in the second: the second is done first, and waits for the first.
TEST_F(TaskQueueTest, AGroupDoneBeforeAnEarlierOneWaitsForIt) {
  Genes fails_at_once;
  fails_at_once.fill(-30);  // unstable within 6 control periods; Table-1 chromosome 1 takes 558
  const Genes long_then_short[] = {chromosomes[0], fails_at_once};
  const std::span<const Genes> genes(long_then_short);
  Problem one_case = make_problem(Job{});
  std::vector<EvaluationResult> first(1), second(1);
  TaskQueue queue(one_case, nullptr);
  queue.add(genes.first(1), 0, 0, first);
  queue.add(genes.subspan(1), 1, 1, second);
  std::vector<int> popped_at;  // how many groups each trade found finished
  std::vector<Workspace> workspace(1);
  queue.run(2, workspace, [&] {
    const int popped = queue.pop_finished();
    if (popped > 0) {
      EXPECT_GT(first.front().count, 0) << "the first group popped unfinished";
    }
    popped_at.push_back(popped);
  });
  // Two lanes' first calls, the short pass's end, then the long one's: both.
  EXPECT_EQ(popped_at, (std::vector<int>{0, 0, 0, 2}));
  EXPECT_LT(second.front().count, first.front().count);
}

TEST_F(TaskQueueTest, TakenTasksComeFromTheFrontAndTheLanesEvaluateTheRest) {
  std::vector<EvaluationResult> results(single.size() - 4);
  TaskQueue queue(problem, nullptr);
  queue.add(std::span(chromosomes).subspan(2), 2, 4, results);
  const TaskQueue::Tasks taken = queue.take(5);
  EXPECT_EQ(taken.first_task, 4);
  EXPECT_EQ(taken.count, 5);
  EXPECT_EQ(queue.left(), tasks() - 4 - 5);
  std::vector<Workspace> workspaces(2);
  queue.run(4, workspaces);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(results[i].count, 0) << "a taken task evaluated";
  EXPECT_TRUE(evaluated(std::span(results).subspan(5), 9));
  EXPECT_EQ(queue.take(5).count, 0);
  EXPECT_EQ(queue.pop_finished(), 1);  // taken tasks are the taker's: the group is done
}

TEST_F(TaskQueueTest, AStopHandsOutNothingMore) {
  std::atomic<bool> stop{false};
  std::vector<EvaluationResult> results(single.size());
  TaskQueue queue(problem, &stop);
  queue.add(chromosomes, 0, 0, results);
  std::vector<Workspace> workspace(1);
  int trades = 0;
  // The stop comes when the first pass ends: the other lanes' passes finish.
  queue.run(4, workspace, [&] { stop = ++trades > 4; });
  EXPECT_EQ(trades, 8);  // 4 first calls, then each lane's end
  EXPECT_TRUE(evaluated(std::span(results).first(4), 0));
  for (std::size_t i = 4; i < results.size(); ++i) EXPECT_EQ(results[i].count, 0);
  EXPECT_EQ(queue.take(1).count, 0);
  EXPECT_EQ(queue.pop_finished(), 0);
}

TEST_F(TaskQueueTest, AnExceptionOnTheFirstThreadEndsTheHandOutAndIsRethrown) {
  std::vector<EvaluationResult> results(single.size());
  TaskQueue queue(problem, nullptr);
  queue.add(chromosomes, 0, 0, results);
  std::vector<Workspace> workspace(1);
  int trades = 0;
  // The second lane's first call throws: the first lane holds the one task
  // handed out.
  EXPECT_THROW(queue.run(4, workspace,
                         [&] {
                           if (++trades == 2) throw std::runtime_error("a message out of step");
                         }),
               std::runtime_error);
  EXPECT_EQ(queue.left(), tasks() - 1);
  EXPECT_EQ(queue.take(1).count, 0);
}

// A pass that cannot start throws on whichever thread takes it; each thread
// takes at most one, and the first exception comes back to the caller.
TEST_F(TaskQueueTest, AnExceptionOnAnyThreadIsRethrownOnceEveryThreadHasEnded) {
  Settings longer_line;
  longer_line.L = 0.1;
  problem.cases = {make_builtin_case("case1", longer_line)};
  std::vector<EvaluationResult> results(chromosomes.size());
  TaskQueue queue(problem, nullptr);
  queue.add(chromosomes, 0, 0, results);
  std::vector<Workspace> workspaces(2);
  EXPECT_THROW(queue.run(1, workspaces), std::invalid_argument);
  EXPECT_GE(queue.left(), static_cast<long>(chromosomes.size()) - 2);
  EXPECT_EQ(queue.take(1).count, 0);
}

TEST_F(TaskQueueTest, LanesOutsideOneToEightOrNoThreadIsRefused) {
  std::vector<EvaluationResult> results(single.size());
  TaskQueue queue(problem, nullptr);
  queue.add(chromosomes, 0, 0, results);
  std::vector<Workspace> workspaces(1);
  EXPECT_THROW(queue.run(0, workspaces), std::invalid_argument);
  EXPECT_THROW(queue.run(kMaxLanes + 1, workspaces), std::invalid_argument);
  EXPECT_THROW(queue.run(4, {}), std::invalid_argument);
  EXPECT_EQ(queue.left(), tasks());
}

}  // namespace
}  // namespace deburr
