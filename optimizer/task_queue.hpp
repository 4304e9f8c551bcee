// The queue every evaluator's lanes take their passes from. A lane takes the
// next task whenever its pass ends (passes differ up to 50x in length, so a
// static split would leave threads idle); each result is the same
// deterministic pass whichever thread runs it, so results do not depend on
// threads or lanes. What the evaluators put in:
//
// - the thread pool: the batch, as one group of tasks;
// - MPI rank 0: the batch, whose chunks for the workers it take()s from the
//   front while its own lanes take tasks one by one;
// - an MPI worker rank: each chunk as it arrives, as a group, sending its
//   results back once pop_finished() counts it.
//
//   std::vector<Workspace> workspaces(threads);  // the evaluator's, one per thread
//   TaskQueue queue(problem, cancel);
//   queue.add(batch, 0, 0, results);
//   queue.run(kLanes, workspaces);
//
// add(), left(), take() and pop_finished() may be called from any thread,
// also while run() runs (from its `trade`, say).
#pragma once

#include <atomic>
#include <deque>
#include <functional>
#include <mutex>
#include <span>

#include "core/simulator.hpp"
#include "optimizer/population_evaluator.hpp"

namespace deburr {

class TaskQueue {
 public:
  // Tasks of `problem`; once `stop` (if given) is set, none is handed out.
  TaskQueue(const Problem& problem, const std::atomic<bool>* stop);

  // Appends a group: tasks first_task, first_task + 1, ... of a batch, one
  // per entry of `results`, which receives their results in that order
  // (task t is chromosome t / case_count on case t % case_count, and
  // chromosomes[0] is the batch's chromosome `first_individual`). Both spans
  // must outlive the group's last pass.
  void add(std::span<const Genes> chromosomes, long first_individual, long first_task,
           std::span<EvaluationResult> results);

  // The tasks not handed out yet.
  long left() const;

  // Tasks of one group, by their numbers in the batch.
  struct Tasks {
    long first_task = 0;
    long count = 0;
  };

  // Hands up to `count` tasks from the front, of one group, to be evaluated
  // elsewhere (no count when none is left, or once stopped): the taker
  // writes their results, and pop_finished() counts them as done.
  Tasks take(long count);

  // Removes the groups at the front whose every task is done (evaluated by
  // a lane, or taken) and returns how many: in the order they were added.
  int pop_finished();

  // Evaluates the tasks on workspaces.size() threads, `lanes` passes side by
  // side on each (evaluate_lanes()), each thread in its own workspace, until
  // no task is left to hand out (or the stop is set) and every pass has
  // ended. `trade` (if given) runs on the first thread, the calling one,
  // whenever one of its lanes is about to take a task: the messaging that
  // must stay on one thread, between its passes. The first exception on any
  // thread lets no lane take another task, and is rethrown here once all
  // have ended. Throws std::invalid_argument unless `lanes` is 1..kMaxLanes
  // and there is a workspace.
  void run(int lanes, std::span<Workspace> workspaces, const std::function<void()>& trade = {});

 private:
  struct Group {
    std::span<const Genes> chromosomes;
    long first_individual;
    long first_task;
    std::span<EvaluationResult> results;
    long first_id;    // the queue's number for its first task, counted over every group added
    long handed = 0;  // tasks handed out (to a lane, or taken), from the front
    long done = 0;    // tasks evaluated by a lane, or taken

    long count() const { return static_cast<long>(results.size()); }
  };

  // The first group with a task left to hand out; none once stopped.
  Group* open_group();
  // Counts the task a lane has just evaluated towards its group.
  void finish(long id);
  // Fills `pass` with the next task for a lane; false when there is none.
  bool hand_out(PassTask& pass);

  const Problem& problem_;
  const std::atomic<bool>* stop_;
  mutable std::mutex mutex_;  // guards everything below
  std::deque<Group> groups_;  // in the order added; finished ones until popped
  long next_id_ = 0;
  bool failed_ = false;  // a thread threw: nothing more is handed out
};

}  // namespace deburr
