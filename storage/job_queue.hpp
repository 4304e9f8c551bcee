// JobQueue: the batch jobs of a results database (schema: docs/SCHEMA.md),
// waiting their turn for a worker. A worker claims the next job in one write
// transaction that also creates the job's run, or claims the run again
// (handed back by a drained worker, or held by a worker whose lease expired):
// so no job is ever trained by two workers at once, and none stays running
// after its worker is gone.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "storage/database.hpp"
#include "storage/lease.hpp"
#include "storage/run_store.hpp"

namespace deburr {

enum class JobState { queued, running, finished, failed, cancelled };

constexpr std::array<EnumName<JobState>, 5> enum_names(JobState) {
  return {{{JobState::queued, "queued"},
           {JobState::running, "running"},
           {JobState::finished, "finished"},
           {JobState::failed, "failed"},
           {JobState::cancelled, "cancelled"}}};
}

// Why a job whose stored JSON is not JSON cannot run.
inline constexpr std::string_view kQueuedJobNotJson = "the queued job is not valid: it is not JSON";

struct NewJob {
  std::string name;
  int priority = 0;          // higher runs first; among equals, the older first
  std::string job_given;     // the job file's text and the overriding flags
  std::string job_resolved;  // JSON, every value filled in
};

struct JobInfo {
  std::int64_t id = 0;
  std::string name, reason;
  JobState state = JobState::queued;
  int priority = 0;
  bool cancel_requested = false;
  std::optional<std::int64_t> run;  // created when a worker first claims the job
  int attempts = 0;                 // claims so far (takeovers and resumptions count)
  std::string submitted_at, started_at, ended_at;
  // Of its run: the lease holder while running, the seconds since its last
  // heartbeat and until its lease expires, the generations stored (of
  // max_generations + 1) and the best fitness so far.
  std::string worker;
  std::optional<double> heartbeat_age, lease_left;
  int generations = 0, max_generations = 0;
  std::optional<double> best;
};

// A job a worker has claimed, its run held by the worker's lease.
struct ClaimedJob {
  std::int64_t id = 0;
  std::string name;
  std::int64_t run = 0;
  int attempts = 0;
  // Taken over from a worker whose lease expired (named here), rather than
  // started or handed back.
  std::optional<std::string> taken_from;
};

// Makes the run of a job claimed for the first time: from its name, its
// resolved job (JSON) and the job as given. Throws InputError for a job that
// cannot run; the job then fails with that reason.
using RunMaker = std::function<NewRun(const std::string& name, const std::string& resolved,
                                      const std::string& given)>;

class JobQueue {
 public:
  // The times it stores and the leases it checks are by `clock`.
  explicit JobQueue(Database& db, const Clock& clock = system_clock())
      : db_(db), clock_(clock), runs_(db, clock) {}

  // Queues `jobs` in one transaction, all or none; returns their ids.
  std::vector<std::int64_t> submit(std::span<const NewJob> jobs);

  // Claims the next job for `lease`: of the queued jobs (whose run nobody
  // else holds) and the running ones whose run's lease has expired, the one
  // of the highest priority, and of those the oldest. Nothing when there is
  // none. On the way, a job asked to be cancelled whose worker let go of it
  // is cancelled, one whose run finished is marked finished, and one whose
  // run cannot be made fails. A run claimed again keeps its threads unless
  // `threads` is given.
  std::optional<ClaimedJob> claim_next(const Lease& lease, std::optional<int> threads,
                                       const RunMaker& make_run);

  // Ends a worker's turn with a job it claimed: finished, failed (with
  // `reason`), cancelled, or queued again (handed back, resumable; cancelled
  // instead if a cancel came meanwhile). False, changing nothing, when the
  // claim is not the job's current one any more (another worker took it
  // over, or it was cancelled).
  bool end(const ClaimedJob& claimed, JobState state, std::string_view reason = {});

  // Cancels a queued job at once, and asks a running one to stop at its next
  // generation boundary (its worker's next heartbeat sees it), unless its
  // worker is gone, when it is cancelled at once. True when cancelled at
  // once. InputError for an unknown job and one that has ended.
  bool cancel(std::int64_t job);

  // Every job, oldest first; or one (InputError when there is no such job).
  // A job whose stored JSON is not JSON is listed with kQueuedJobNotJson
  // before its reason (and no max_generations).
  std::vector<JobInfo> jobs();
  JobInfo find(std::int64_t job);

 private:
  // The jobs `where` selects (a condition on j, its parameter ?2 the `id`).
  std::vector<JobInfo> select(std::string_view where, std::optional<std::int64_t> id);
  void set_state(std::int64_t job, JobState state, std::string_view reason);

  Database& db_;
  const Clock& clock_;
  RunStore runs_;
};

}  // namespace deburr
