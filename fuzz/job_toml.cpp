// Fuzzes parse_job_toml(), the job file `deburr train --config FILE` reads.
//
// Expected outcomes: a job, or InputError (the project's bad-input error).
// A finding: any other exception, a crash, a sanitizer report or a hang; or a
// job that parses but (a) fails Job::validate(), or (b) does not come back the
// same after being stored and read back as `train` and `resume` do it
// (job_to_json, dump, parse, job_from_json, job_to_json): resume trusts the
// stored job, so what train stores must read back as the job it trained.

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Relative case paths name files in profiles/ (step.csv, rough.csv, ...).
  const auto job = deburr::fuzz::unless_refused([&] {
    return deburr::parse_job_toml(deburr::fuzz::text_of(data, size), "fuzz.toml",
                                  DEBURR_PROFILES_DIR);
  });
  if (job) deburr::fuzz::check_job_round_trip(*job);
  return 0;
}
