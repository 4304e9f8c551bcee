#include "run_lookup.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/input_error.hpp"

namespace deburr {

namespace {

InputError no_such_generation(const RunInfo& run, int gen) {
  return InputError(
      fmt::format("run {} has no generation {} ({} stored)", run.id, gen, run.generations));
}

// "run 3 (main)"
std::string run_text(const RunInfo& run) { return fmt::format("run {} ({})", run.id, run.name); }

}  // namespace

Job stored_job(const RunInfo& run) {
  const nlohmann::json json = nlohmann::json::parse(run.job_resolved, nullptr, false);
  try {
    if (json.is_discarded()) throw InputError("the stored job is not valid: it is not JSON");
    return job_from_json(json);
  } catch (const InputError& e) {
    throw InputError("run " + std::to_string(run.id) + ": " + e.what());
  }
}

Job generation_job(const Job& job, int gen) { return epoch_job(job, resample_epoch(job, gen)); }

// Whether the stored job of `run` resamples; a job that is not JSON (read
// by whatever reads it in full) does not.
bool resamples(const RunInfo& run) {
  const nlohmann::json json = nlohmann::json::parse(run.job_resolved, nullptr, false);
  return json.is_object() && json.contains("resample") && json["resample"].is_number() &&
         json["resample"].get<double>() > 0;
}

RunByGeneration::RunByGeneration(const RunInfo& run) : run_(run) {
  if (resamples(run)) resampling_ = stored_job(run);
}

const RunInfo& RunByGeneration::at(int gen) {
  const int epoch = resampling_ ? resample_epoch(*resampling_, gen) : 0;
  if (epoch == 0) return run_;
  auto [found, added] = epochs_.try_emplace(epoch, run_);
  if (added) found->second.case_names = case_labels(epoch_job(*resampling_, epoch).cases);
  return found->second;
}

RunCases training_cases_of(const RunInfo& run, int gen) {
  if (gen < 0 || gen >= run.generations) throw no_such_generation(run, gen);
  const Job job = stored_job(run);
  const std::string epoch =
      job.resample > 0 ? fmt::format(" (epoch {})", resample_epoch(job, gen)) : "";
  return {generation_job(job, gen).cases,
          fmt::format("the training set of generation {}{} of {}", gen, epoch, run_text(run))};
}

RunCases held_out_cases_of(const RunInfo& run, HeldOutSet set) {
  const Job job = stored_job(run);
  const std::vector<CaseSpec>& cases = set == HeldOutSet::validation ? job.validation : job.test;
  const std::string_view name = enum_name(set);
  if (cases.empty()) {
    throw InputError(
        fmt::format("{} has no {} set: its job gives no {} cases", run_text(run), name, name));
  }
  return {cases, fmt::format("the {} set of {}", name, run_text(run))};
}

StoredIndividual best_of_run(RunStore& store, const RunInfo& run) {
  std::optional<StoredIndividual> best =
      store.best_individual(run.id, static_cast<int>(run.case_names.size()));
  if (!best) throw InputError(fmt::format("run {} has no stored generation yet", run.id));
  return *best;
}

StoredIndividual best_of_generation(RunStore& store, const RunInfo& run, int gen) {
  std::optional<StoredIndividual> best =
      store.best_of_generation(run.id, gen, static_cast<int>(run.case_names.size()));
  if (!best) throw no_such_generation(run, gen);
  return *best;
}

std::vector<StoredIndividual> individuals_of_generation(RunStore& store, const RunInfo& run,
                                                        int gen) {
  std::vector<StoredIndividual> individuals =
      store.individuals(run.id, gen, static_cast<int>(run.case_names.size()));
  if (individuals.empty()) throw no_such_generation(run, gen);
  return individuals;
}

}  // namespace deburr
