// What deburr answers about stored results, as JSON: the query commands'
// --json output and the HTTP API's bodies are these, so the two never differ.
#pragma once

#include <nlohmann/json.hpp>

#include "core/evaluation_result.hpp"
#include "storage/job_queue.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// Every field of an evaluation result; fail_reason as its name.
nlohmann::json result_json(const EvaluationResult& result);

// A run as `deburr runs --json` lists it, with its lease while running and
// its sessions (the ranks and threads of each train, resume or worker's
// turn; none recorded before schema 6).
nlohmann::json run_json(const RunInfo& run);

// A generation's summary, as `deburr show RUN --json` lists them.
nlohmann::json generation_json(const GenerationSummary& generation);

// An individual with its genes and its result on each of the run's cases.
nlohmann::json individual_json(const StoredIndividual& individual, const RunInfo& run);

// The best individual of a run, as `deburr best RUN --json` prints it; with
// its rule base laid out like Table 1 (`--rules`) when `settings` is given.
nlohmann::json best_json(const StoredIndividual& best, const RunInfo& run,
                         const Settings* settings);

// A job as `deburr jobs --json` lists it.
nlohmann::json job_json(const JobInfo& job);

}  // namespace deburr
