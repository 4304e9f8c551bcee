// What deburr answers about stored results, as JSON: the query commands'
// --json output, the HTTP API's bodies and the Python module's records are
// these, so that they never differ. The parts of a run looked up and
// assembled for them are in api/run_views.hpp, api/comparison.hpp and
// api/rule_statements.hpp.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <span>
#include <string>

#include "core/evaluation_result.hpp"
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

// The keys of violation_json(), which a table of individuals (a CSV, a
// DataFrame) has as its last columns, empty for a run without constraints.
inline constexpr std::array<const char*, 6> kConstraintColumns = {
    "feasible", "violation", "burr_left_miss", "gouge_miss", "max_force_miss", "removed_miss"};

// Whether a run is stale: stored as running, but no live lease holds it, so
// the process that trained it is gone ('deburr resume' continues it).
// `deburr runs` shows such a run's status as stale, and so does the dashboard.
bool is_stale(const RunInfo& run);

// A result on each case, as every command's --json lists them: result_json()
// of results[c] with its "case", case_names[c].
nlohmann::json case_results_json(std::span<const EvaluationResult> results,
                                 std::span<const std::string> case_names);

// A run as `deburr runs --json` lists it (api/run_views.hpp adds its
// validation best), with its lease while running,
// whether it is stale (is_stale()) and its sessions (the ranks and threads
// of each train, resume or worker's turn; none recorded before schema 6).
nlohmann::json run_json(const RunInfo& run);

// A generation's summary, as `deburr show RUN --json` lists them, with its
// best individual's case scores (best_mean_score, best_min_score,
// best_cvar_score: null before schema 8).
nlohmann::json generation_json(const GenerationSummary& generation);

// Every generation of `generations`, as "generations" of `deburr show RUN --json`.
nlohmann::json generations_json(std::span<const GenerationSummary> generations);

// A standing against a run's constraints (an individual's, or one
// workpiece's): null for a run without them, else feasible, the violation
// and each bound's worst miss m - b (null for a bound not set).
nlohmann::json violation_json(const std::optional<Violation>& violation);

// An individual with its genes and its result on each of the run's cases
// (`run` as its generation lists them: RunByGeneration).
nlohmann::json individual_json(const StoredIndividual& individual, const RunInfo& run);

// Every individual of `individuals` (of `run`), as "individuals" of
// `deburr export RUN --json`, each with its generation's case names.
nlohmann::json individuals_json(std::span<const StoredIndividual> individuals, const RunInfo& run);

// A job as `deburr jobs --json` lists it.
nlohmann::json job_json(const JobInfo& job);

// Every job of `jobs`, as `deburr jobs --json` lists them.
nlohmann::json jobs_json(std::span<const JobInfo> jobs);

}  // namespace deburr
