#include "batch_queue.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <map>

#include "core/numbers.hpp"
#include "optimizer/job_sweep.hpp"
#include "service/training_service.hpp"

namespace deburr {

namespace {

// "1-20", "3" or "1,4,9-12": the seeds --seeds names, in order, each at most
// kMaxSeed, as many as kMaxSweepJobs.
std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  const std::string usage = "--seeds '" + text + "' is not a list of seeds: use e.g. 1-20 or 1,4,9";
  auto number = [&](const std::string& digits) {
    std::uint64_t value = 0;
    const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || end != digits.data() + digits.size() ||
        (error != std::errc() && error != std::errc::result_out_of_range)) {
      throw InputError(usage);
    }
    if (error == std::errc::result_out_of_range || value > kMaxSeed) {
      throw InputError(fmt::format("--seeds '{}': seed {} is out of range: use 0 to {}", text,
                                   digits, kMaxSeed));
    }
    return value;
  };
  std::vector<std::uint64_t> seeds;
  for (const std::string_view piece : split_list(text)) {
    const std::string part(piece);
    const std::size_t dash = part.find('-');
    const std::uint64_t first = number(part.substr(0, dash));
    const std::uint64_t last = dash == std::string::npos ? first : number(part.substr(dash + 1));
    if (last < first) throw InputError(usage + " (a range runs upwards)");
    const std::uint64_t count = last - first + 1;
    if (count > kMaxSweepJobs - seeds.size()) {
      throw InputError(fmt::format("--seeds '{}' names more than {} seeds", text, kMaxSweepJobs));
    }
    for (std::uint64_t k = 0; k < count; ++k) seeds.push_back(first + k);
  }
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
  if (twice != sorted.end()) {
    throw InputError(
        fmt::format("--seeds '{}' names seed {} more than once: each seed is one job, name it once",
                    text, *twice));
  }
  return seeds;
}

// Refuses a key both swept and set for every job by `flag`, which would
// override each value the sweep lists.
void refuse_swept_and_set(const JobSweep& sweep, std::string_view key, std::string_view flag,
                          const std::string& source) {
  if (std::find(sweep.keys.begin(), sweep.keys.end(), key) != sweep.keys.end()) {
    throw InputError(fmt::format("{}: its [sweep] lists {} and {} sets it too: set it in one place",
                                 source, key, flag));
  }
}

// A text equal for two jobs exactly when they train alike: the job as
// stored, but for its name and the table of the optimizer it does not use.
std::string training_key(const Job& job) {
  nlohmann::json json = job_to_json(job);
  json.erase("name");
  // Each optimizer's settings are the table of its name.
  for (const auto& [optimizer, table] : enum_names(OptimizerKind{})) {
    if (optimizer != job.optimizer) json.erase(std::string(table));
  }
  return json.dump();
}

// Refuses two requests that would train alike: a value swept twice, a
// setting overridden for every job, a key the optimizer does not use.
void refuse_twins(std::span<const JobRequest> requests, const std::string& source) {
  std::map<std::string, const JobRequest*> seen;
  for (const JobRequest& request : requests) {
    const auto [first, added] = seen.emplace(training_key(request.job), &request);
    if (!added) {
      throw InputError(fmt::format(
          "{}: jobs '{}' and '{}' would train alike: sweep only values that change the job "
          "(CMA-ES uses no es.* key, the ES no cmaes.* key)",
          source, first->second->job.name, request.job.name));
    }
  }
}

}  // namespace

std::vector<JobRequest> job_requests(std::string_view text, const std::string& source,
                                     const std::filesystem::path& base_dir,
                                     const SubmitOverrides& overrides, ProfileFiles profiles) {
  const JobSweep sweep = parse_job_sweep(text, source, base_dir, profiles);
  const std::vector<SweptJob>& swept = sweep.jobs;
  // Each job's seed: the file's own (none given), or each of --seeds.
  std::vector<std::optional<std::uint64_t>> seeds = {std::nullopt};
  if (overrides.seeds) {
    refuse_swept_and_set(sweep, "seed", "--seeds", source);
    const std::vector<std::uint64_t> given = parse_seeds(*overrides.seeds);
    seeds.assign(given.begin(), given.end());
  }
  if (overrides.optimizer) refuse_swept_and_set(sweep, "optimizer", "--optimizer", source);
  if (swept.size() * seeds.size() > kMaxSweepJobs) {
    throw InputError(
        fmt::format("{}: the sweep and the seeds make more than {} jobs", source, kMaxSweepJobs));
  }
  std::vector<JobRequest> requests;
  for (const SweptJob& s : swept) {
    for (const std::optional<std::uint64_t>& seed : seeds) {
      JobRequest request{s.job, s.toml, overrides.priority};
      Job& job = request.job;
      std::string label = s.label;
      std::string flags;
      if (overrides.name) job.name = *overrides.name;
      if (overrides.optimizer) {
        job.optimizer = *overrides.optimizer;
        flags += " --optimizer " + std::string(enum_name(job.optimizer));
      }
      if (seed) {
        job.seed = *seed;
        label += fmt::format("{}seed={}", label.empty() ? "" : " ", job.seed);
        flags += fmt::format(" --seed {}", job.seed);
      }
      for (const std::string& assignment : overrides.assignments) {
        apply_assignment(job.settings, assignment);
        flags += " --set " + assignment;
      }
      if (!label.empty()) job.name += " [" + label + "]";
      if (!flags.empty()) request.job_as_given += "# overrides:" + flags + "\n";
      requests.push_back(std::move(request));
    }
  }
  refuse_twins(requests, source);
  return requests;
}

std::vector<std::int64_t> submit_jobs(const std::string& db_path,
                                      std::span<const JobRequest> requests, const Clock& clock) {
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
  return JobQueue(db, clock).submit(jobs);
}

std::vector<JobInfo> list_jobs(const std::string& db_path, const Clock& clock) {
  Database db(db_path, Database::Access::read);
  if (db.schema_version() < 5) return {};
  return JobQueue(db, clock).jobs();
}

JobInfo find_job(const std::string& db_path, std::int64_t job, const Clock& clock) {
  Database db(db_path, Database::Access::read);
  if (db.schema_version() < 5) {
    throw InputError(fmt::format("no job {} in '{}': it holds no jobs", job, db_path));
  }
  return JobQueue(db, clock).find(job);
}

bool cancel_job(const std::string& db_path, std::int64_t job, const Clock& clock) {
  Database db(db_path, Database::Access::update);
  return JobQueue(db, clock).cancel(job);
}

}  // namespace deburr
