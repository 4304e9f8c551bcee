#include "task_queue.hpp"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <stdexcept>

namespace deburr {

TaskQueue::TaskQueue(const Problem& problem, const std::atomic<bool>* stop)
    : problem_(problem), stop_(stop) {}

void TaskQueue::add(std::span<const Genes> chromosomes, long first_individual, long first_task,
                    std::span<EvaluationResult> results) {
  const std::lock_guard lock(mutex_);
  groups_.push_back({chromosomes, first_individual, first_task, results, next_id_});
  next_id_ += groups_.back().count();
}

long TaskQueue::left() const {
  const std::lock_guard lock(mutex_);
  long left = 0;
  for (const Group& group : groups_) left += group.count() - group.handed;
  return left;
}

TaskQueue::Group* TaskQueue::open_group() {
  if (failed_ || (stop_ && stop_->load(std::memory_order_relaxed))) return nullptr;
  for (Group& group : groups_) {
    if (group.handed < group.count()) return &group;
  }
  return nullptr;
}

TaskQueue::Tasks TaskQueue::take(long count) {
  const std::lock_guard lock(mutex_);
  Group* group = open_group();
  if (!group) return {};
  const Tasks taken{group->first_task + group->handed,
                    std::min(count, group->count() - group->handed)};
  group->handed += taken.count;
  group->done += taken.count;
  return taken;
}

int TaskQueue::pop_finished() {
  const std::lock_guard lock(mutex_);
  int popped = 0;
  for (; !groups_.empty() && groups_.front().done == groups_.front().count(); ++popped) {
    groups_.pop_front();
  }
  return popped;
}

void TaskQueue::finish(long id) {
  const std::lock_guard lock(mutex_);
  // A group stays until every task of it is done, so the task's is here.
  for (Group& group : groups_) {
    if (id < group.first_id + group.count()) {
      ++group.done;
      return;
    }
  }
}

bool TaskQueue::hand_out(PassTask& pass) {
  const std::lock_guard lock(mutex_);
  Group* group = open_group();
  if (!group) return false;
  pass = problem_.pass_task(group->chromosomes, group->first_individual,
                            group->first_task + group->handed, &group->results[group->handed]);
  pass.id = group->first_id + group->handed;
  ++group->handed;
  return true;
}

void TaskQueue::run(int lanes, std::span<Workspace> workspaces,
                    const std::function<void()>& trade) {
  // Before the threads: an exception cannot leave them.
  check_lanes(lanes);
  if (workspaces.empty()) throw std::invalid_argument("the lanes need a thread: no workspace");
  // The lane's last task is counted before the first thread trades, so that
  // a group it completes goes back now rather than at its next pass.
  auto next = [&](PassTask& pass) {
    if (pass.result) finish(pass.id);
    if (trade && omp_get_thread_num() == 0) trade();
    return hand_out(pass);
  };
  std::exception_ptr error;  // the first thrown on any thread, under mutex_
#pragma omp parallel num_threads(static_cast <int>(workspaces.size()))
  {
    try {
      evaluate_lanes(problem_.model, lanes, workspaces[omp_get_thread_num()], next);
    } catch (...) {  // an exception must not leave the parallel region
      const std::lock_guard lock(mutex_);
      if (!error) error = std::current_exception();
      failed_ = true;
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace deburr
