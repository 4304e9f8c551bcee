#include "results_view.hpp"

#include <fmt/format.h>
#include <pybind11/stl.h>

#include <initializer_list>
#include <memory>
#include <optional>
#include <string>

#include "api/result_views.hpp"
#include "api/run_views.hpp"
#include "core/input_error.hpp"
#include "python/arguments.hpp"
#include "python/json_objects.hpp"
#include "service/run_lookup.hpp"
#include "storage/database.hpp"
#include "storage/run_store.hpp"

namespace py = pybind11;

namespace deburr::python {

namespace {

// A JSON object as a dict with the `leading` keys first (those it has), then
// the rest in the JSON's order: how records read and DataFrames order columns.
py::dict record(const nlohmann::json& object, std::initializer_list<const char*> leading) {
  py::dict out;
  for (const char* key : leading) {
    if (object.contains(key)) out[key] = to_python(object[key]);
  }
  for (const auto& [key, value] : object.items()) {
    if (!out.contains(key)) out[py::str(key)] = to_python(value);
  }
  return out;
}

// A list of records as a pandas DataFrame (with the `leading` columns when
// there is no record to take them from).
py::object frame(const py::list& records, std::initializer_list<const char*> leading) {
  py::object pandas;
  try {
    pandas = py::module_::import("pandas");
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_ImportError)) throw;
    throw py::import_error("frame=True needs pandas (Debian: python3-pandas)");
  }
  if (records.empty()) {
    py::list columns;
    for (const char* key : leading) columns.append(key);
    return pandas.attr("DataFrame")(py::arg("columns") = columns);
  }
  return pandas.attr("DataFrame")(records);
}

class ResultsView {
 public:
  explicit ResultsView(const std::string& path)
      : path_(path),
        db_(std::make_unique<Database>(path, Database::Access::read)),
        store_(std::make_unique<RunStore>(*db_)) {}

  const std::string& path() const { return path_; }
  bool closed() const { return !store_; }

  void close() {
    store_.reset();
    db_.reset();
  }

  py::object runs(bool as_frame) {
    py::list out;
    for (const RunInfo& run : store().runs()) out.append(run_record(run));
    return as_frame ? frame(out, kRunColumns) : py::object(out);
  }

  py::dict run(const py::object& run) { return run_record(find(run)); }

  py::object generations(const py::object& run, bool as_frame) {
    const RunInfo info = find(run);
    py::list out;
    for (const GenerationSummary& g : store().generations(info.id)) {
      out.append(record(generation_json(g), {"gen", "best", "mean", "stddev"}));
    }
    return as_frame ? frame(out, {"gen"}) : py::object(out);
  }

  py::object individuals(const py::object& run, std::optional<int> gen, bool as_frame) {
    const RunInfo info = find(run);
    const std::vector<StoredIndividual> stored =
        gen ? generation_view(store(), info, *gen).individuals
            : store().individuals(info.id, std::nullopt, static_cast<int>(info.case_names.size()));
    py::list out;
    RunByGeneration labelled(info);  // each generation's case names
    for (const StoredIndividual& individual : stored) {
      const nlohmann::json json = individual_json(individual, labelled.at(individual.gen));
      if (as_frame) {
        add_case_rows(out, json);
      } else {
        out.append(record(json, kIndividualColumns));
      }
    }
    return as_frame ? frame(out, {"gen", "idx", "case"}) : py::object(out);
  }

  py::object held_out(const py::object& run) {
    const std::optional<HeldOutSummary> summary = selected_held_out(find(run));
    if (!summary) return py::none();
    return record(held_out_summary_json(*summary),
                  {"gen", "idx", "training", "validation", "test"});
  }

  py::object held_out_workpieces(const py::object& run, bool as_frame) {
    const std::optional<HeldOutSummary> summary = selected_held_out(find(run));
    py::list out;
    if (summary) {
      const nlohmann::json json = held_out_summary_json(*summary);
      for (const nlohmann::json& workpiece : json["workpieces"])
        out.append(workpiece_row(workpiece));
    }
    return as_frame ? frame(out, {"set", "case"}) : py::object(out);
  }

  py::dict best(const py::object& run, bool rules) {
    return record(best_view_json(best_view(store(), find(run), rules)),
                  {"run", "objective", "gen", "idx", "fitness", "removed_frac", "max_burr_left"});
  }

 private:
  static constexpr std::initializer_list<const char*> kRunColumns = {
      "id",          "name",        "status", "optimizer",         "objective",         "cases",
      "generations", "evaluations", "best",   "best_removed_frac", "best_max_burr_left"};
  static constexpr std::initializer_list<const char*> kIndividualColumns = {"gen", "idx", "fitness",
                                                                            "carried_from"};

  RunStore& store() {
    if (!store_) throw InputError("results database '" + path_ + "' is closed");
    return *store_;
  }

  RunInfo find(py::handle run) { return store().find_run(run_argument(run)); }

  // The held-out summary of the run's selected rules, as best() has it.
  std::optional<HeldOutSummary> selected_held_out(const RunInfo& run) {
    return best_view(store(), run, false).held_out;
  }

  // Adds the columns kConstraintColumns of `constraints` (violation_json())
  // to `row`: None for a run without constraints.
  static py::dict& add_constraint_columns(py::dict& row, const nlohmann::json& constraints) {
    for (const char* key : kConstraintColumns) {
      row[key] = constraints.is_null() ? py::none() : to_python(constraints[key]);
    }
    return row;
  }

  // One held-out workpiece: its set and case, its result's fields, then its
  // feasibility columns.
  static py::dict workpiece_row(const nlohmann::json& workpiece) {
    py::dict row;
    row["set"] = to_python(workpiece["set"]);
    row["case"] = to_python(workpiece["case"]);
    for (const char* key : kResultColumns) row[key] = to_python(workpiece[key]);
    return add_constraint_columns(row, workpiece["constraints"]);
  }

  py::dict run_record(const RunInfo& run) {
    return record(run_listing_json(store(), run), kRunColumns);
  }

  // One row per case of an individual, as `deburr export --format csv` has
  // them: the individual's fields, the case's result, then the genes g1..g34.
  static void add_case_rows(py::list& rows, const nlohmann::json& individual) {
    for (const nlohmann::json& result : individual["results"]) {
      py::dict row = record(individual, kIndividualColumns);
      row.attr("pop")("genes");
      row.attr("pop")("results");
      row.attr("pop")("constraints");  // spread into the last columns, as in the CSV
      row["case"] = to_python(result["case"]);
      for (const char* key : kResultColumns) row[key] = to_python(result[key]);
      const nlohmann::json& genes = individual["genes"];
      for (std::size_t g = 0; g < genes.size(); ++g) {
        row[py::str(fmt::format("g{}", g + 1))] = to_python(genes[g]);
      }
      rows.append(add_constraint_columns(row, individual["constraints"]));
    }
  }

  std::string path_;
  std::unique_ptr<Database> db_;
  std::unique_ptr<RunStore> store_;  // reads db_: declared after it, destroyed before it
};

}  // namespace

void add_results_view(py::module_& module) {
  py::class_<ResultsView>(module, "Results", R"(A read-only view of a results database (deburr.db).

Made by deburr.open_results(path); never writes to the file, and reads a
file while a run is still writing it. `run` arguments take a run's id or its
name (the newest run of that name), as the query commands take RUN. A
context manager: `with deburr.open_results("deburr.db") as db: ...` closes
it at the end.)")
      .def_property_readonly("path", &ResultsView::path, "The results file's path.")
      .def_property_readonly("closed", &ResultsView::closed, "Whether close() was called.")
      .def("close", &ResultsView::close, "Closes the file; further queries raise InputError.")
      .def("__enter__", [](py::object self) { return self; })
      .def("__exit__", [](ResultsView& view, py::args) { view.close(); })
      .def("__repr__",
           [](const ResultsView& view) {
             return fmt::format("<deburr.Results '{}'{}>", view.path(),
                                view.closed() ? " (closed)" : "");
           })
      .def("runs", &ResultsView::runs, py::arg("frame") = false,
           R"(Every run, as `deburr runs --json` lists them: a list of dicts, or with
frame=True a pandas DataFrame with one row per run.)")
      .def("run", &ResultsView::run, py::arg("run"),
           R"(One run, as in `deburr runs --json` (and "run" of `deburr show RUN --json`).)")
      .def("generations", &ResultsView::generations, py::arg("run"), py::arg("frame") = false,
           R"(A run's generations, as "generations" of `deburr show RUN --json`: best,
mean, stddev, the best's burr removed and burr left and its case scores'
mean, min and CVaR (best_mean_score, best_min_score, best_cvar_score; None
for generations stored before they were kept), evaluations, timings.
With frame=True a DataFrame with one row per generation.)")
      .def("individuals", &ResultsView::individuals, py::arg("run"), py::arg("gen") = py::none(),
           py::arg("frame") = false,
           R"(The individuals of generation `gen`, as "individuals" of
`deburr show RUN --gen GEN --json` (each with its genes and one result per
case), or of every generation with gen=None (`deburr export RUN --json`).
With frame=True a DataFrame with one row per individual and case, as
`deburr export --format csv` has them: gen, idx, fitness, carried_from,
case, the result's fields, g1 ... g34, then feasible, violation,
burr_left_miss, gouge_miss, max_force_miss and removed_miss (None for a
run without constraints).)")
      .def("best", &ResultsView::best, py::arg("run"), py::arg("rules") = false,
           R"(A run's best individual, as `deburr best RUN --json` prints it; with
rules=True also its rule tables laid out like Table 1 (`--rules`).)")
      .def("held_out", &ResultsView::held_out, py::arg("run"),
           R"(The run's selected rules on training, validation and test side by side,
as "held_out" of `deburr best RUN --json`: a dict of gen, idx, training,
validation and test (each a dict of fitness, mean, min, cvar,
worst_removed_frac, max_burr_left, max_gouge, max_force, workpieces and
feasible, or None for a set not scored), gap (training - test of fitness
and cvar, or None) and workpieces; None for a run without held-out results.)")
      .def("held_out_workpieces", &ResultsView::held_out_workpieces, py::arg("run"),
           py::arg("frame") = false,
           R"(Each validation and test workpiece's pass with the selected rules: set,
case, the result's fields, then feasible, violation, burr_left_miss,
gouge_miss, max_force_miss and removed_miss against the job's [constraints]
(None without them). A list of dicts, or with frame=True a DataFrame with one row per
workpiece; empty for a run without held-out results.)");

  module.def(
      "open_results",
      [](const py::object& path) { return ResultsView(path_argument(path, "path")); },
      py::arg("path"),
      R"(Opens a results database read-only: a deburr.Results. A missing file, or
one that is not a deburr results file, raises deburr.StorageError.)");
}

}  // namespace deburr::python
