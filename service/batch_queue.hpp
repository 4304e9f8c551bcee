// The batch queue as front ends use it: submitting jobs, listing them and
// cancelling one, each in one transaction on the results database at
// `db_path`. Workers take the jobs (service/batch_worker.hpp).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "optimizer/job.hpp"
#include "storage/job_queue.hpp"

namespace deburr {

struct JobRequest {
  Job job;                   // its name is the job's and its run's
  std::string job_as_given;  // the job file's text and the overrides, as written
  int priority = 0;          // higher first; among equals, the older first
};

// Queues every request, or none: each job is checked as `train` checks it,
// and the first that cannot run is refused (InputError naming it) before the
// database is touched. Creates the database if missing. Returns the ids.
std::vector<std::int64_t> submit_jobs(const std::string& db_path,
                                      std::span<const JobRequest> requests);

// Every job, oldest first (none in a file of schema < 5).
std::vector<JobInfo> list_jobs(const std::string& db_path);

// Cancels a queued job, or asks a running one to stop at its next generation
// boundary; true when cancelled at once. InputError for an unknown job and
// one that has ended.
bool cancel_job(const std::string& db_path, std::int64_t job);

}  // namespace deburr
