#include "batch_queue.hpp"

#include <fmt/format.h>

#include "service/training_service.hpp"

namespace deburr {

std::vector<std::int64_t> submit_jobs(const std::string& db_path,
                                      std::span<const JobRequest> requests) {
  std::vector<NewJob> jobs;
  for (const JobRequest& request : requests) {
    try {
      check_new_job(request.job);
    } catch (const InputError& e) {
      throw InputError(requests.size() == 1
                           ? std::string(e.what())
                           : fmt::format("job '{}' ({} of {}): {}", request.job.name,
                                         &request - requests.data() + 1, requests.size(),
                                         e.what()));
    }
    jobs.push_back({request.job.name, request.priority, request.job_as_given,
                    job_to_json(request.job).dump()});
  }
  Database db(db_path, Database::Access::write);
  return JobQueue(db).submit(jobs);
}

std::vector<JobInfo> list_jobs(const std::string& db_path) {
  Database db(db_path, Database::Access::read);
  if (db.schema_version() < 5) return {};
  return JobQueue(db).jobs();
}

bool cancel_job(const std::string& db_path, std::int64_t job) {
  Database db(db_path, Database::Access::update);
  return JobQueue(db).cancel(job);
}

}  // namespace deburr
