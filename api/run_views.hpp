// A stored run's parts as every front end asks for them, each looked up,
// checked and assembled here once: `deburr show --gen` and `best` print
// them, the HTTP API answers them (GET /api/runs/RUN/generations/GEN and
// /best) and the Python module's Results returns them. Errors are
// InputError, one line, which the HTTP API answers with 404.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "api/held_out_summary.hpp"
#include "core/settings.hpp"
#include "storage/run_store.hpp"

namespace deburr {

// Of a run with a validation set, its selected rules' validation fitness:
// the highest validation best of its generations; none without a validation
// set or before its first generation.
std::optional<double> validation_best_of_run(RunStore& store, const RunInfo& run);

// A run as `deburr runs --json` lists it: run_json() and, for a run with a
// validation set, "validation_best" (validation_best_of_run()) beside
// "best", the best training fitness, which other rules than the selected
// ones may have.
nlohmann::json run_listing_json(RunStore& store, const RunInfo& run);

// Every run of the file, as `deburr runs --json` lists them.
nlohmann::json runs_listing_json(RunStore& store);

// One generation of a run with every individual of it.
struct GenerationView {
  RunInfo run;
  int gen = 0;
  std::vector<StoredIndividual> individuals;  // never empty
};

// Generation `gen` of `run`; InputError "run 3 has no generation 50 (41
// stored)" for one not stored.
GenerationView generation_view(RunStore& store, const RunInfo& run, int gen);

// {"run", "gen", "individuals"}, as `deburr show RUN --gen GEN --json` prints it.
nlohmann::json generation_view_json(const GenerationView& view);

// The best individual of a run (its selected rules), its held-out summary
// when it has one, and when its rules were asked for, the run's stored
// settings, by which they are laid out like Table 1.
struct BestView {
  RunInfo run;
  StoredIndividual best;
  std::optional<HeldOutSummary> held_out;
  std::optional<Settings> rules_settings;
};

// The best of `run`, with its settings when `with_rules`. InputError for a
// run with no stored generation yet, and for a run whose stored job is not
// valid when `with_rules` or when the run has held-out results (which its
// job's fitness summarises).
BestView best_view(RunStore& store, const RunInfo& run, bool with_rules);

// As `deburr best RUN --json` prints it (with "held_out" for a run with
// held-out results, "rules" when they were asked for).
nlohmann::json best_view_json(const BestView& view);

// A run with every generation's summary and, once its selected rules have
// held-out results, their held-out summary: `deburr show RUN`.
struct RunView {
  RunInfo run;
  std::vector<GenerationSummary> generations;
  std::optional<HeldOutSummary> held_out;
};

// InputError as best_view() for a run with held-out results whose stored
// job is not valid.
RunView run_view(RunStore& store, const RunInfo& run);

// {"run", "generations"} and, with a held-out summary, "held_out", as
// `deburr show RUN --json` prints it.
nlohmann::json run_view_json(const RunView& view);

}  // namespace deburr
