// A stored run's parts as every front end asks for them, each looked up,
// checked and assembled here once: `deburr show --gen` and `best` print
// them, the HTTP API answers them (GET /api/runs/RUN/generations/GEN and
// /best) and the Python module's Results returns them. Errors are
// InputError, one line, which the HTTP API answers with 404.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "core/settings.hpp"
#include "storage/run_store.hpp"

namespace deburr {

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

// The best individual of a run, and when its rules were asked for, the
// run's stored settings, by which they are laid out like Table 1.
struct BestView {
  RunInfo run;
  StoredIndividual best;
  std::optional<Settings> rules_settings;
};

// The best of `run`, with its settings when `with_rules`. InputError for a
// run with no stored generation yet, and with `with_rules` for a run whose
// stored job is not valid.
BestView best_view(RunStore& store, const RunInfo& run, bool with_rules);

// As `deburr best RUN --json` prints it (with "rules" when they were asked for).
nlohmann::json best_view_json(const BestView& view);

}  // namespace deburr
