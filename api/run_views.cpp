#include "run_views.hpp"

#include "api/result_views.hpp"
#include "api/rule_tables.hpp"
#include "service/run_lookup.hpp"

namespace deburr {

std::optional<double> validation_best_of_run(RunStore& store, const RunInfo& run) {
  std::optional<double> best;
  for (const GenerationSummary& g : store.generations(run.id)) {
    if (g.validation_best && (!best || *g.validation_best > *best)) best = g.validation_best;
  }
  return best;
}

nlohmann::json run_listing_json(RunStore& store, const RunInfo& run) {
  nlohmann::json out = run_json(run);
  if (const std::optional<double> validation = validation_best_of_run(store, run)) {
    out["validation_best"] = *validation;
  }
  return out;
}

nlohmann::json runs_listing_json(RunStore& store) {
  nlohmann::json out = nlohmann::json::array();
  for (const RunInfo& run : store.runs()) out.push_back(run_listing_json(store, run));
  return out;
}

GenerationView generation_view(RunStore& store, const RunInfo& run, int gen) {
  return {RunByGeneration(run).at(gen), gen, individuals_of_generation(store, run, gen)};
}

nlohmann::json generation_view_json(const GenerationView& view) {
  return {{"run", run_json(view.run)},
          {"gen", view.gen},
          {"individuals", individuals_json(view.individuals, view.run)}};
}

BestView best_view(RunStore& store, const RunInfo& run, bool with_rules) {
  BestView view{run, best_of_run(store, run), std::nullopt, std::nullopt};
  view.held_out = held_out_summary(store, run, view.best);
  view.run = RunByGeneration(run).at(view.best.gen);
  if (with_rules) view.rules_settings = stored_job(run).settings;
  return view;
}

nlohmann::json best_view_json(const BestView& view) {
  nlohmann::json out = individual_json(view.best, view.run);
  const BurrRemoval removal = burr_removal(view.best.results);
  out["run"] = view.run.id;
  out["objective"] = view.run.objective;
  out["removed_frac"] = removal.removed_frac;
  out["max_burr_left"] = removal.max_burr_left;
  if (view.held_out) out["held_out"] = held_out_summary_json(*view.held_out);
  if (view.rules_settings) out["rules"] = rule_tables_json(view.best.genes, *view.rules_settings);
  return out;
}

RunView run_view(RunStore& store, const RunInfo& run) {
  RunView view{run, store.generations(run.id), std::nullopt};
  const std::optional<StoredIndividual> selected =
      store.best_individual(run.id, static_cast<int>(run.case_names.size()));
  if (selected) view.held_out = held_out_summary(store, run, *selected);
  return view;
}

nlohmann::json run_view_json(const RunView& view) {
  nlohmann::json out = {{"run", run_json(view.run)},
                        {"generations", generations_json(view.generations)}};
  if (view.held_out) out["held_out"] = held_out_summary_json(*view.held_out);
  return out;
}

}  // namespace deburr
