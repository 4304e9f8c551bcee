// Fuzzes job_from_json(), the reader of the job stored with a run: `resume`,
// `refine`, `explain` and `evaluate --run` rebuild the job from the run's
// job_resolved text in the results file and train or score with it as it is.
//
// The input is JSON text; text that is not JSON is skipped (the JSON library's
// parser is not under test). Expected outcomes: a job, or InputError. A
// finding: any other exception (a JSON type or key error included), a crash,
// a sanitizer report (e.g. a number cast to int out of range) or a hang; or a
// job that is accepted but fails Job::validate() or does not store and read
// back the same.

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json json = nlohmann::json::parse(data, data + size, nullptr, false);
  if (json.is_discarded()) return 0;
  const auto job = deburr::fuzz::unless_refused([&] { return deburr::job_from_json(json); });
  if (job) deburr::fuzz::check_job_round_trip(*job);
  return 0;
}
