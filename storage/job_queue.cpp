#include "job_queue.hpp"

#include <fmt/format.h>

namespace deburr {

namespace {

// The condition of a running job whose worker is gone: its run's lease
// expired (by ?1, the time now in seconds), was released, or was never given
// (a file of an earlier schema).
const std::string kWorkerGone =
    "(r.id IS NULL OR r.status <> 'running' OR r.lease_expires IS NULL OR r.lease_expires <= ?1)";

// The condition of a job whose run another process holds (a `deburr resume`
// of a handed-back job's run): not to be claimed until it lets go.
const std::string kHeld = "(r.id IS NOT NULL AND NOT " + kWorkerGone + ")";

}  // namespace

std::vector<std::int64_t> JobQueue::submit(std::span<const NewJob> jobs) {
  std::vector<std::int64_t> ids;
  db_.transaction([&] {
    Statement insert = db_.prepare(
        "INSERT INTO jobs (name, priority, job_given, job_resolved, state, submitted_at) "
        "VALUES (?, ?, ?, ?, 'queued', ?) RETURNING id");
    const std::string now = stored_time(clock_.now());
    for (const NewJob& job : jobs) {
      insert.bind(1, job.name)
          .bind(2, job.priority)
          .bind(3, job.job_given)
          .bind(4, job.job_resolved)
          .bind(5, now);
      insert.step();
      ids.push_back(insert.column_int(0));
      insert.reset();
    }
  });
  return ids;
}

void JobQueue::set_state(std::int64_t job, JobState state, std::string_view reason) {
  const bool ended = state != JobState::queued && state != JobState::running;
  Statement update = db_.prepare(std::string("UPDATE jobs SET state = ?1, reason = ?2") +
                                 (ended ? ", ended_at = ?3" : "") + " WHERE id = ?4");
  update.bind(1, enum_name(state));
  if (reason.empty()) {
    update.bind(2, std::nullopt);
  } else {
    update.bind(2, reason);
  }
  update.bind(3, stored_time(clock_.now())).bind(4, job).run();
}

std::optional<ClaimedJob> JobQueue::claim_next(const Lease& lease, std::optional<int> threads,
                                               const RunMaker& make_run) {
  std::optional<ClaimedJob> claimed;
  db_.transaction([&] {
    Statement next = db_.prepare(
        "SELECT j.id, j.name, j.job_given, j.job_resolved, j.state, j.cancel_requested, "
        "j.attempts, r.id, r.status, r.owner FROM jobs j LEFT JOIN runs r ON r.id = j.run_id "
        "WHERE (j.state = 'queued' AND NOT " +
        kHeld + ") OR (j.state = 'running' AND " + kWorkerGone +
        ") ORDER BY j.priority DESC, j.id LIMIT 1");
    next.bind(1, epoch_seconds(clock_.now()));
    while (!claimed && next.step()) {
      const std::int64_t id = next.column_int(0);
      const std::string name = next.column_text(1);
      const std::string given = next.column_text(2), resolved = next.column_text(3);
      const bool was_running = next.column_enum<JobState>(4) == JobState::running;
      const bool cancel_requested = next.column_int(5) != 0;
      const int attempts = static_cast<int>(next.column_int(6)) + 1;
      const bool has_run = !next.column_is_null(7);
      const std::int64_t run = has_run ? next.column_int(7) : 0;
      const bool run_finished = has_run && next.column_enum<RunStatus>(8) == RunStatus::finished;
      const bool run_running = has_run && next.column_enum<RunStatus>(8) == RunStatus::running;
      const std::string previous = next.column_is_null(9) ? "" : next.column_text(9);
      next.reset();
      if (cancel_requested) {  // asked while running, then handed back or abandoned
        if (has_run) runs_.stop_abandoned(run, "cancelled");
        set_state(id, JobState::cancelled, "cancelled after its worker let go of it");
        continue;
      }
      if (run_finished) {  // its worker ended before it could say so
        set_state(id, JobState::finished, {});
        continue;
      }
      std::int64_t run_id = run;
      try {
        if (has_run) {
          runs_.claim(run, threads, lease, [](const RunInfo&) {});
        } else {
          run_id = runs_.create_run(make_run(name, resolved, given), lease);
        }
      } catch (const InputError& e) {
        set_state(id, JobState::failed, e.what());
        continue;
      }
      db_.prepare(
             "UPDATE jobs SET state = 'running', reason = NULL, run_id = ?, "
             "attempts = ?, started_at = coalesce(started_at, ?) WHERE id = ?")
          .bind(1, run_id)
          .bind(2, attempts)
          .bind(3, stored_time(clock_.now()))
          .bind(4, id)
          .run();
      claimed = ClaimedJob{id, name, run_id, attempts, std::nullopt};
      if (was_running && run_running) claimed->taken_from = previous;
    }
  });
  return claimed;
}

bool JobQueue::end(const ClaimedJob& claimed, JobState state, std::string_view reason) {
  bool ended = false;
  db_.transaction([&] {
    // Only the current claim may end it: after a takeover (the job's
    // attempts moved on) or a cancel, this worker's word is stale.
    Statement current = db_.prepare(
        "SELECT cancel_requested FROM jobs WHERE id = ? AND state = 'running' AND attempts = ?");
    current.bind(1, claimed.id).bind(2, claimed.attempts);
    if (!current.step()) return;
    const bool cancel_requested = current.column_int(0) != 0;
    current.reset();
    if (state == JobState::queued && cancel_requested) {
      set_state(claimed.id, JobState::cancelled, "cancelled while it was handed back");
    } else {
      set_state(claimed.id, state, reason);
    }
    ended = true;
  });
  return ended;
}

bool JobQueue::cancel(std::int64_t job) {
  bool at_once = false;
  db_.transaction([&] {
    const JobInfo info = find(job);
    if (info.state == JobState::queued) {
      set_state(job, JobState::cancelled, "cancelled while queued");
      at_once = true;
    } else if (info.state == JobState::running) {
      db_.prepare("UPDATE jobs SET cancel_requested = 1 WHERE id = ?").bind(1, job).run();
      if (!info.lease_left || *info.lease_left <= 0) {  // its worker is gone
        if (info.run) runs_.stop_abandoned(*info.run, "cancelled");
        set_state(job, JobState::cancelled, "cancelled after its worker was gone");
        at_once = true;
      }
    } else {
      throw InputError(
          fmt::format("job {} is {}: there is nothing to cancel", job, enum_name(info.state)));
    }
  });
  return at_once;
}

std::vector<JobInfo> JobQueue::select(std::string_view where, std::optional<std::int64_t> id) {
  Statement rows = db_.prepare(fmt::format(
      "SELECT j.id, j.name, j.priority, j.state, coalesce(j.reason, ''), j.cancel_requested, "
      "j.run_id, j.attempts, j.submitted_at, coalesce(j.started_at, ''), "
      "coalesce(j.ended_at, ''), "
      "CASE WHEN r.status = 'running' THEN coalesce(r.owner, '') ELSE '' END, "
      "CASE WHEN r.status = 'running' THEN ?1 - r.heartbeat_at END, "
      "CASE WHEN r.status = 'running' THEN r.lease_expires - ?1 END, "
      "(SELECT count(*) FROM generations g WHERE g.run_id = j.run_id), "
      "CASE WHEN json_valid(j.job_resolved) "
      "THEN coalesce(json_extract(j.job_resolved, '$.stop.max_generations'), 0) END, "
      "(SELECT max(best) FROM generations g WHERE g.run_id = j.run_id), "
      "json_valid(j.job_resolved) "
      "FROM jobs j LEFT JOIN runs r ON r.id = j.run_id {} ORDER BY j.id",
      where));
  rows.bind(1, epoch_seconds(clock_.now()));
  if (id) rows.bind(2, *id);
  std::vector<JobInfo> jobs;
  while (rows.step()) {
    JobInfo& j = jobs.emplace_back();
    j.id = rows.column_int(0);
    j.name = rows.column_text(1);
    j.priority = static_cast<int>(rows.column_int(2));
    j.state = rows.column_enum<JobState>(3);
    j.reason = rows.column_text(4);
    j.cancel_requested = rows.column_int(5) != 0;
    if (!rows.column_is_null(6)) j.run = rows.column_int(6);
    j.attempts = static_cast<int>(rows.column_int(7));
    j.submitted_at = rows.column_text(8);
    j.started_at = rows.column_text(9);
    j.ended_at = rows.column_text(10);
    j.worker = rows.column_text(11);
    if (!rows.column_is_null(12)) j.heartbeat_age = rows.column_double(12);
    if (!rows.column_is_null(13)) j.lease_left = rows.column_double(13);
    j.generations = static_cast<int>(rows.column_int(14));
    j.max_generations = static_cast<int>(rows.column_int(15));
    if (!rows.column_is_null(16)) j.best = rows.column_double(16);
    // A job whose stored JSON was damaged (edited by hand, say) is listed
    // all the same, saying what is wrong with it; a worker fails it.
    if (rows.column_int(17) == 0) {
      j.reason = std::string(kQueuedJobNotJson) + (j.reason.empty() ? "" : "; " + j.reason);
    }
  }
  return jobs;
}

std::vector<JobInfo> JobQueue::jobs() { return select("", std::nullopt); }

JobInfo JobQueue::find(std::int64_t job) {
  std::vector<JobInfo> found = select("WHERE j.id = ?2", job);
  if (found.empty()) {
    throw InputError(fmt::format("no job {} in '{}': 'deburr jobs --db {}' lists them", job,
                                 db_.path(), db_.path()));
  }
  return found.front();
}

}  // namespace deburr
