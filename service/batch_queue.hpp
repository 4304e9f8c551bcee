// The batch queue as front ends use it: submitting jobs, listing them and
// cancelling one, each in one transaction on the results database at
// `db_path`, its times and leases by `clock`. Workers take the jobs
// (service/batch_worker.hpp).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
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

// A job's priority is from -kMaxPriority to kMaxPriority.
inline constexpr int kMaxPriority = 1000000;

// What a submission asks for beside its job file.
struct SubmitOverrides {
  std::optional<std::string> name;         // the jobs' name instead of the file's
  int priority = 0;                        // of every job
  std::optional<std::string> seeds;        // one job per seed: "1-20", "3" or "1,4,9-12"
  std::optional<OptimizerKind> optimizer;  // every job's instead of the file's
  std::vector<std::string> assignments;    // settings, name=value, applied after the file
};

// The jobs a job file's text stands for: one, or one per combination of its
// [sweep] (optimizer/job_sweep.hpp) and seed, named after the job with the
// combination, e.g. "default [optimizer=cmaes seed=2]". Profile paths are
// read relative to `base_dir`. InputError for a bad file, sweep or override.
std::vector<JobRequest> job_requests(std::string_view text, const std::string& source,
                                     const std::filesystem::path& base_dir,
                                     const SubmitOverrides& overrides,
                                     ProfileFiles profiles = ProfileFiles::read);

// Queues every request, or none: each job is checked as `train` checks it,
// and the first that cannot run is refused (InputError naming it) before the
// database is touched. Creates the database if missing. Returns the ids.
std::vector<std::int64_t> submit_jobs(const std::string& db_path,
                                      std::span<const JobRequest> requests,
                                      const Clock& clock = system_clock());

// Every job, oldest first (none in a file of schema < 5).
std::vector<JobInfo> list_jobs(const std::string& db_path, const Clock& clock = system_clock());

// One job; InputError when there is no such job.
JobInfo find_job(const std::string& db_path, std::int64_t job, const Clock& clock = system_clock());

// Cancels a queued job, or asks a running one to stop at its next generation
// boundary; true when cancelled at once. InputError for an unknown job and
// one that has ended.
bool cancel_job(const std::string& db_path, std::int64_t job, const Clock& clock = system_clock());

}  // namespace deburr
