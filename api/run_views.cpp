#include "run_views.hpp"

#include "api/result_views.hpp"
#include "api/rule_tables.hpp"
#include "service/run_lookup.hpp"

namespace deburr {

GenerationView generation_view(RunStore& store, const RunInfo& run, int gen) {
  return {RunByGeneration(run).at(gen), gen, individuals_of_generation(store, run, gen)};
}

nlohmann::json generation_view_json(const GenerationView& view) {
  return {{"run", run_json(view.run)},
          {"gen", view.gen},
          {"individuals", individuals_json(view.individuals, view.run)}};
}

BestView best_view(RunStore& store, const RunInfo& run, bool with_rules) {
  BestView view{run, best_of_run(store, run), std::nullopt};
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
  if (view.rules_settings) out["rules"] = rule_tables_json(view.best.genes, *view.rules_settings);
  return out;
}

}  // namespace deburr
