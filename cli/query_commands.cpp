// deburr runs, show, best and export: reading a results database, also while
// a run is being written to it.
#include <fmt/format.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "api/result_views.hpp"
#include "api/rule_tables.hpp"
#include "api/run_views.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "cli/output.hpp"
#include "core/input_error.hpp"
#include "service/run_lookup.hpp"
#include "storage/run_store.hpp"

namespace deburr::cli {

namespace {

struct QueryOptions {
  std::string db = kDefaultDatabase;
  std::string run;
  std::optional<int> gen;
  bool json = false;
  bool rules = false;
  std::optional<std::string> format;  // export's; csv when neither it nor --json is given
};

int run_runs(const QueryOptions& o) {
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  if (o.json) {
    print_json(runs_listing_json(store));
    return 0;
  }
  const std::vector<RunInfo> runs = store.runs();
  // A listing with a run of a validation set has a column of its selected
  // rules' validation fitness, as "best" is the best training fitness.
  std::vector<std::optional<double>> validation;
  for (const RunInfo& r : runs) validation.push_back(validation_best_of_run(store, r));
  const bool validated = std::any_of(validation.begin(), validation.end(),
                                     [](const std::optional<double>& v) { return v.has_value(); });
  auto validation_cell = [&](const std::string& text) {
    return validated ? fmt::format(" {:>11}", text) : "";
  };
  std::size_t name_width = 16;  // as wide as the longest name, so that columns line up
  for (const RunInfo& r : runs) name_width = std::max(name_width, r.name.size());
  const std::string row = fmt::format(
      "{{:>4}}  {{:<{}}} {{:<11}} {{:<5}} {{:<9}} {{:>5}} {{:>11}} {{:>12}}{{}} {{:>8}} {{:>8}}  "
      "{{:<24}} {{}}\n",
      name_width);
  print_row(row, "id", "name", "status", "opt", "objective", "gens", "evaluations", "best",
            validation_cell("validation"), "removed", "left mm", "started", "cases");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunInfo& r = runs[i];
    // gens: the generations after the initial population (generation 0),
    // so 100 for a run of max_generations = 100, which stores 101.
    print_row(row, r.id, r.name, is_stale(r) ? "stale" : enum_name(r.status), r.optimizer,
              r.objective, r.generations > 0 ? std::to_string(r.generations - 1) : "-",
              r.evaluations, r.best ? fmt::format("{:.6f}", *r.best) : "-",
              validation_cell(validation[i] ? fmt::format("{:.6f}", *validation[i]) : "-"),
              r.best_removed_frac ? percent_text(*r.best_removed_frac) : "-",
              r.best_max_burr_left ? fmt::format("{:.4f}", *r.best_max_burr_left * 1e3) : "-",
              r.started_at, fmt::format("{}", fmt::join(r.case_names, ",")));
  }
  if (validated) {
    std::cout << "best, removed, left mm: the best training fitness and its individual's burr; "
                 "validation: the\nselected rules' validation fitness (deburr best RUN shows "
                 "them)\n";
  }
  return 0;
}

// What evaluated a run's generations, session by session: "3 ranks x 2
// thread(s) from generation 0; 1 rank x 2 thread(s) from generation 6".
std::string sessions_text(const std::vector<RunSession>& sessions) {
  if (sessions.empty()) return "not recorded (trained before deburr recorded its ranks)";
  std::string text;
  for (const RunSession& s : sessions) {
    text += fmt::format("{}{} rank{} x {} thread(s) from generation {}", text.empty() ? "" : "; ",
                        s.ranks, s.ranks == 1 ? "" : "s", s.threads, s.first_gen);
  }
  return text;
}

// One figure of a generation's best scores, as show's table has it: "-"
// for a generation stored before they were kept.
std::string best_score_text(const GenerationSummary& g, double CaseScoreSummary::*figure) {
  return g.best_scores ? fmt::format("{:.6f}", (*g.best_scores).*figure) : "-";
}

int run_show(const QueryOptions& o) {
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run(o.run);
  const int cases = static_cast<int>(run.case_names.size());
  if (o.gen) {
    const GenerationView generation = generation_view(store, run, *o.gen);
    if (o.json) {
      print_json(generation_view_json(generation));
      return 0;
    }
    std::cout << fmt::format("run {} ({}, {} objective), generation {}:\n", run.id, run.name,
                             run.objective, *o.gen);
    for (const StoredIndividual& ind : generation.individuals) {
      std::cout << fmt::format(
          "individual {} fitness {:.6f}{}{}\n", ind.idx, ind.fitness,
          ind.carried_from ? fmt::format(" (elite, from individual {})", *ind.carried_from) : "",
          feasibility_text(ind.violation));
      const std::vector<std::string>& names = generation.run.case_names;  // the generation's
      const std::size_t width = first_column_width(names);
      std::cout << "  " << result_table_header("case", width) << '\n';
      for (int c = 0; c < cases; ++c) {
        std::cout << "  " << result_table_row(names[c], ind.results[c], width) << '\n';
      }
    }
    std::cout << result_table_legend();
    return 0;
  }
  const RunView view = run_view(store, run);
  if (o.json) {
    print_json(run_view_json(view));
    return 0;
  }
  std::cout << fmt::format(
      "run {} ({}): {}{}, {} on {}, {} objective, seed {}, {} thread(s), deburr {}\n"
      "  started {}, {} {}\n"
      "  evaluated on {}\n",
      run.id, run.name, enum_name(run.status),
      run.stop_reason.empty() ? "" : " (" + run.stop_reason + ")", run.optimizer,
      fmt::join(run.case_names, ", "), run.objective, run.seed, run.threads, run.program_version,
      run.started_at, run.ended_at.empty() ? "updated" : "ended",
      run.ended_at.empty() ? run.updated_at : run.ended_at, sessions_text(run.sessions));
  constexpr std::string_view kHeader =
      "{:>5} {:>12} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12} {:>10} {:>9} {:>10} {:>9} {:>9}\n";
  std::cout << fmt::format(kHeader, "gen", "best", "removed", "left mm", "case mean", "case min",
                           "case cvar", "mean", "stddev", "evaluated", "cumulative", "wall s",
                           "store s");
  for (const GenerationSummary& g : view.generations) {
    std::cout << fmt::format(
        "{:>5} {:>12.6f} {:>8} {:>9.4f} {:>12} {:>12} {:>12} {:>12.6f} {:>10.6f} {:>9} {:>10} "
        "{:>9.3f} {:>9}\n",
        g.gen, g.best, percent_text(g.best_removed_frac), g.best_max_burr_left * 1e3,
        best_score_text(g, &CaseScoreSummary::mean), best_score_text(g, &CaseScoreSummary::min),
        best_score_text(g, &CaseScoreSummary::cvar), g.mean, g.stddev, g.evaluated, g.evaluations,
        g.wall_seconds, g.store_seconds ? fmt::format("{:.4f}", *g.store_seconds) : "-");
  }
  std::cout << "best, removed, left mm: the generation's best individual's fitness and burr;\n"
               "case mean, case min, case cvar: its scores over the cases, their mean, min and\n"
               "CVaR at the job's cvar_alpha (-: stored before they were kept); mean, stddev:\n"
               "of every individual's fitness\n";
  if (view.held_out) std::cout << held_out_text(*view.held_out);
  return 0;
}

int run_best(const QueryOptions& o) {
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  const BestView view = best_view(store, store.find_run(o.run), o.rules);
  if (o.json) {
    print_json(best_view_json(view));
    return 0;
  }
  const RunInfo& run = view.run;
  const StoredIndividual& best = view.best;
  std::cout << fmt::format(
      "run {} ({}): best fitness {:.6f} ({} objective; {}{}), generation {}, individual {}\n",
      run.id, run.name, best.fitness, run.objective, removal_text(burr_removal(best.results)),
      feasibility_text(best.violation), best.gen, best.idx);
  const std::size_t width = first_column_width(run.case_names);
  std::cout << "  " << result_table_header("case", width) << '\n';
  for (std::size_t c = 0; c < best.results.size(); ++c) {
    std::cout << "  " << result_table_row(run.case_names[c], best.results[c], width) << '\n';
  }
  if (view.held_out) std::cout << held_out_text(*view.held_out);
  std::cout << result_table_legend();
  std::cout << "genes (for --genes): " << fmt::format("{}", fmt::join(best.genes, " ")) << '\n';
  if (view.rules_settings) std::cout << '\n' << rule_tables_text(best.genes, *view.rules_settings);
  return 0;
}

// The CSV's last fields, kConstraintColumns, each after a comma: feasible (1
// or 0), the violation and each bound's miss; empty for a run without
// constraints and for a bound it does not set.
std::string constraint_fields(const std::optional<Violation>& violation) {
  if (!violation) return std::string(kConstraintColumns.size(), ',');
  auto miss = [](const std::optional<double>& m) { return m ? fmt::format("{}", *m) : ""; };
  return fmt::format(",{},{},{},{},{},{}", violation->feasible() ? 1 : 0, violation->total,
                     miss(violation->burr_left), miss(violation->gouge), miss(violation->max_force),
                     miss(violation->removed));
}

int run_export(const QueryOptions& o) {
  if (o.json && o.format && *o.format != "json") {
    throw InputError("--json and --format " + *o.format + " contradict each other: choose one");
  }
  const std::string format = o.json ? "json" : o.format.value_or("csv");
  if (format != "csv" && format != "json") {
    throw InputError("--format must be csv or json, not '" + format + "'");
  }
  Database db(o.db, Database::Access::read);
  RunStore store(db);
  const RunInfo run = store.find_run(o.run);
  std::vector<StoredIndividual> individuals =
      store.individuals(run.id, o.gen, static_cast<int>(run.case_names.size()));
  if (o.gen && individuals.empty()) {
    throw InputError(fmt::format("run {} has no generation {}", run.id, *o.gen));
  }
  if (format == "json") {
    print_json({{"run", run_json(run)}, {"individuals", individuals_json(individuals, run)}});
    return 0;
  }
  RunByGeneration labelled(run);  // each generation's case names
  std::cout << "gen,idx,fitness,carried_from,case";
  for (const char* column : kResultColumns) std::cout << ',' << column;  // the values' order below
  for (int g = 1; g <= kGeneCount; ++g) std::cout << ",g" << g;
  for (const char* column : kConstraintColumns) std::cout << ',' << column;
  std::cout << '\n';
  for (const StoredIndividual& ind : individuals) {
    for (std::size_t c = 0; c < ind.results.size(); ++c) {
      const EvaluationResult& r = ind.results[c];
      std::cout << fmt::format(
          "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}", ind.gen, ind.idx, ind.fitness,
          ind.carried_from ? std::to_string(*ind.carried_from) : "",
          csv_field(labelled.at(ind.gen).case_names[c]), r.score, r.score1, r.score2,
          r.position_part, r.force_part, r.time_term, r.q, r.count, enum_name(r.fail_reason),
          r.max_abs_f1, r.max_abs_f2, r.max_gouge, r.max_burr_left,
          std::isnan(r.removed_frac) ? "" : fmt::format("{}", r.removed_frac));
      for (double gene : ind.genes) std::cout << ',' << fmt::format("{}", gene);
      std::cout << constraint_fields(ind.violation) << '\n';
    }
  }
  return 0;
}

CLI::App* add_query(CLI::App& app, const std::string& name, const std::string& help,
                    std::shared_ptr<QueryOptions> o, bool takes_run) {
  CLI::App* cmd = app.add_subcommand(name, help);
  add_db_option(cmd, o->db);
  if (takes_run)
    cmd->add_option("RUN", o->run, "Run id or name (the newest run of that name)")->required();
  return cmd;
}

}  // namespace

void add_query_commands(CLI::App& app, int& exit_code) {
  auto runs = std::make_shared<QueryOptions>();
  add_query(app, "runs",
            "List the runs in a results database. gens: the generations after the initial "
            "population, generation 0 (the JSON's \"generations\" counts it too). best: the best "
            "training fitness; a listing with a run of a validation set adds a validation column, "
            "its selected rules' validation fitness (the JSON's \"validation_best\").",
            runs, false)
      ->add_flag("--json", runs->json, "Print JSON");
  app.get_subcommand("runs")->callback([runs, &exit_code] { exit_code = run_runs(*runs); });

  auto show = std::make_shared<QueryOptions>();
  CLI::App* show_cmd = add_query(
      app, "show",
      "Show a run's generations, or one generation's individuals\n"
      "Each generation's best with its burr removed and burr left, mean, spread, "
      "evaluations and timings; with --gen, every individual of that generation. "
      "evaluated: the individuals evaluated for the generation (elites carried over are "
      "not evaluated again); cumulative: evaluated since generation 0. A run with held-out "
      "results ends with its selected rules on training, validation and test side by "
      "side.",
      show, true);
  show_cmd->add_option("--gen", show->gen, "Show the individuals of this generation")
      ->transform(generation_number());
  show_cmd->add_flag("--json", show->json, "Print JSON");
  show_cmd->callback([show, &exit_code] { exit_code = run_show(*show); });

  auto best = std::make_shared<QueryOptions>();
  CLI::App* best_cmd =
      add_query(app, "best",
                "The best individual of a run: its results and genes\n"
                "The run's selected rules (the best on validation if the job has a validation "
                "set); with held-out results, also on training, validation and test side by side "
                "and each held-out workpiece's pass.",
                best, true);
  best_cmd->add_flag("--rules", best->rules,
                     "Also print the learned rule tables in the layout of the paper's Table 1");
  best_cmd->add_flag("--json", best->json, "Print JSON");
  best_cmd->callback([best, &exit_code] { exit_code = run_best(*best); });

  auto exported = std::make_shared<QueryOptions>();
  CLI::App* export_cmd = add_query(
      app, "export",
      "Export a run's individuals with their genes and results\n"
      "Every individual of the run (or of one generation), as CSV (one row per individual and "
      "case) or JSON. The CSV's columns: gen, idx, fitness, carried_from, case, the result's "
      "fields, the genes g1 ... g34, then the individual's standing against the job's "
      "[constraints]: feasible (1 or 0), violation, burr_left_miss, gouge_miss, max_force_miss, "
      "removed_miss (empty without constraints).",
      exported, true);
  export_cmd->add_option("--gen", exported->gen, "Only this generation")
      ->transform(generation_number());
  export_cmd->add_option("--format", exported->format,
                         "csv (one row per individual and case) or json (default: csv)");
  export_cmd->add_flag("--json", exported->json, "The same as --format json");
  export_cmd->callback([exported, &exit_code] { exit_code = run_export(*exported); });
}

}  // namespace deburr::cli
