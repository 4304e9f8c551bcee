// Job sweeps: one job file that stands for many jobs. A [sweep] table lists
// values for job keys ("seed", "optimizer", "es.population", "settings.kb",
// ...); every combination of them is one job, the file's other keys shared.
//
//   [sweep]
//   seed = [1, 2, 3]
//   optimizer = ["es", "cmaes"]      # 6 jobs
#pragma once

#include <string>
#include <vector>

#include "optimizer/job.hpp"

namespace deburr {

struct SweptJob {
  Job job;
  std::string label;  // the combination, e.g. "seed=2 optimizer=cmaes"; empty without a sweep
  std::string toml;   // the job file of this combination alone
};

// The most combinations one sweep may make.
inline constexpr std::size_t kMaxSweepJobs = 10000;

struct JobSweep {
  std::vector<std::string> keys;  // the keys [sweep] lists, e.g. "seed"; none without it
  std::vector<SweptJob> jobs;
};

// The jobs of a job file's text: one for a file without [sweep], else one
// per combination, the keys taken in alphabetical order, the last varying
// fastest. Throws
// InputError naming the file for a bad sweep (not a list, an empty list, a
// list holding a table or a list, a key of no job table, too many
// combinations) and for a combination that is not a valid job. Profile paths are read relative to
// `base_dir` (or refused).
JobSweep parse_job_sweep(std::string_view text, const std::string& source,
                         const std::filesystem::path& base_dir,
                         ProfileFiles profiles = ProfileFiles::read);

}  // namespace deburr
