// What deburr answers about stored results, as JSON: the query commands'
// --json output and the HTTP API's bodies are these, so the two never differ.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>

#include "core/evaluation_result.hpp"
#include "core/settings.hpp"
#include "storage/job_queue.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// `value` as the text of one line of JSON: every JSON text deburr writes (the
// commands' --json output, the HTTP API's bodies) is made here. A string
// that is not valid UTF-8 (text a damaged row holds, or a BLOB read as text)
// has each invalid byte replaced by U+FFFD, so that one damaged row shows as
// such instead of failing the whole answer.
std::string json_text(const nlohmann::json& value);

// Every field of an evaluation result; fail_reason as its name. The object's
// keys come out in alphabetical order, as nlohmann::json keeps them.
nlohmann::json result_json(const EvaluationResult& result);

// The names of result_json()'s fields in the order of `deburr export
// --format csv`, which a table of results (a CSV, a DataFrame) follows: the
// score, its parts, the pass's length and ending, then what it left behind.
inline constexpr std::array<const char*, 14> kResultColumns = {
    "score",      "score1",    "score2",        "position_part", "force_part",
    "time_term",  "q",         "count",         "fail_reason",   "max_abs_f1",
    "max_abs_f2", "max_gouge", "max_burr_left", "removed_frac"};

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
