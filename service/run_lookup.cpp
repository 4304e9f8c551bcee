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
