#include "passes.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "api/result_views.hpp"
#include "core/burr_case.hpp"
#include "core/input_error.hpp"
#include "core/model.hpp"
#include "core/simulator.hpp"
#include "python/arguments.hpp"
#include "python/json_objects.hpp"
#include "service/batch_scoring.hpp"

namespace py = pybind11;

namespace deburr::python {

namespace {

// One simulated pass with what it was asked to keep.
struct Pass {
  std::string case_name;
  EvaluationResult result;
  Trace trace;
  std::vector<double> x2, initial, final_surface;  // every cell of the grid [m]
};

// The pass of `genes` on the built-in case `case_name`, or on the profile
// CSV at `profile` when it is not empty; as `deburr simulate` runs it.
Pass run_pass(const Genes& genes, const std::string& case_name, const std::string& profile,
              const Settings& settings, bool trace, bool surface) {
  const Model model(settings);
  const Case c = profile.empty() ? make_builtin_case(case_name, settings)
                                 : load_profile_case(profile, settings);
  Workspace workspace;
  Pass pass;
  pass.case_name = c.name;
  pass.result = evaluate(model, genes, c, workspace, trace ? &pass.trace : nullptr);
  if (surface) {
    for (int i = 0; i < model.grid().cells; ++i) pass.x2.push_back(model.grid().centre(i));
    pass.initial = c.surface;
    pass.final_surface.assign(workspace.surface().begin(), workspace.surface().end());
  }
  return pass;
}

py::array_t<double> array_of(const std::vector<double>& values) {
  return py::array_t<double>(static_cast<py::ssize_t>(values.size()), values.data());
}

// The trace as one array per column, named as in `deburr simulate --trace`.
py::dict trace_arrays(const Trace& trace) {
  static constexpr std::pair<const char*, double TraceRow::*> kColumns[] = {
      {"t", &TraceRow::t},     {"x1", &TraceRow::x1},
      {"x2", &TraceRow::x2},   {"v1", &TraceRow::v1},
      {"v2", &TraceRow::v2},   {"xd1", &TraceRow::xd1},
      {"xd2", &TraceRow::xd2}, {"M1", &TraceRow::M1},
      {"M2", &TraceRow::M2},   {"B1", &TraceRow::B1},
      {"B2", &TraceRow::B2},   {"K1", &TraceRow::K1},
      {"K2", &TraceRow::K2},   {"F1", &TraceRow::F1},
      {"F2", &TraceRow::F2},   {"surface", &TraceRow::surface}};
  py::dict arrays;
  for (const auto& [name, member] : kColumns) {
    py::array_t<double> column(static_cast<py::ssize_t>(trace.size()));
    double* out = column.mutable_data();
    for (const TraceRow& row : trace) *out++ = row.*member;
    arrays[name] = column;
  }
  return arrays;
}

py::dict simulate(const py::object& genes, const py::object& case_name, const py::dict& settings,
                  const py::object& profile, bool trace, bool surface) {
  const Genes chromosome = chromosome_argument(genes, "genes");
  const Settings model_settings = settings_argument(settings);
  if (!case_name.is_none() && !profile.is_none()) {
    throw InputError("simulate takes a case or a profile, not both");
  }
  if (!case_name.is_none() && !py::isinstance<py::str>(case_name)) {
    throw InputError("case must be the name of a built-in case: case1, case2 or case3");
  }
  const std::string builtin = case_name.is_none() ? "case1" : case_name.cast<std::string>();
  const std::string profile_path = profile.is_none() ? "" : path_argument(profile, "profile");
  Pass pass;
  {
    py::gil_scoped_release release;
    pass = run_pass(chromosome, builtin, profile_path, model_settings, trace, surface);
  }
  py::dict out = to_python(result_json(pass.result));
  out["case"] = pass.case_name;
  out["objective"] = std::string(enum_name(model_settings.objective));
  if (trace) out["trace"] = trace_arrays(pass.trace);
  if (surface) {
    py::dict arrays;
    arrays["x2"] = array_of(pass.x2);
    arrays["initial"] = array_of(pass.initial);
    arrays["final"] = array_of(pass.final_surface);
    out["surface"] = arrays;
  }
  return out;
}

py::array_t<double> evaluate_batch(const py::object& genes, const py::object& cases, int threads,
                                   const py::dict& settings, const std::string& aggregation,
                                   bool per_case, double cvar_alpha) {
  const std::vector<Genes> batch = batch_argument(genes, "genes_2d");
  const std::vector<CaseSpec> specs = cases_argument(cases);
  const Settings model_settings = settings_argument(settings);
  const Aggregation combine = aggregation_argument(aggregation);
  const double share = cvar_alpha_argument(cvar_alpha);
  const int thread_count = threads_argument(threads);
  BatchScores scores;
  {
    py::gil_scoped_release release;
    scores = score_batch(batch, specs, model_settings, combine, share, EvaluatorFactory(),
                         Backend::threads, thread_count);
  }
  const auto rows = static_cast<py::ssize_t>(batch.size());
  if (!per_case) return py::array_t<double>(rows, scores.fitness.data());
  const auto columns = static_cast<py::ssize_t>(specs.size());
  py::array_t<double> out({rows, columns});
  double* values = out.mutable_data();
  for (const EvaluationResult& result : scores.results) *values++ = result.score;
  return out;
}

}  // namespace

void add_passes(py::module_& module) {
  module.def("simulate", &simulate, py::arg("genes"), py::arg("case") = py::none(),
             py::arg("settings") = py::dict(), py::arg("profile") = py::none(),
             py::arg("trace") = false, py::arg("surface") = false,
             R"(One deburring pass of a chromosome, scored: what `deburr simulate --json` prints.

genes: 34 numbers (a sequence or an array) in the gene order of docs/MODEL.md.
case: a built-in case, "case1" (the default), "case2" or "case3".
settings: {name: value} applied like --set name=value, e.g. {"kb": 2e-4,
    "objective": "paper"}; `deburr.settings()` lists them.
profile: instead of a case, a measured burr profile CSV (x2,h pairs in metres).
trace: also return "trace", one numpy array per column of --trace (t, x1, x2,
    v1, v2, xd1, xd2, M1, M2, B1, B2, K1, K2, F1, F2, surface), a row per
    control instant.
surface: also return "surface", numpy arrays x2, initial and final over every
    cell of the grid, as --surface writes them.

Returns a dict of every field of the result (score, score1, score2,
position_part, force_part, time_term, q, count, fail_reason, max_abs_f1,
max_abs_f2, max_gouge, max_burr_left, removed_frac) with "case" and
"objective". Bad input raises deburr.InputError (a ValueError).)");

  module.def("evaluate_batch", &evaluate_batch, py::arg("genes_2d"),
             py::arg("cases") = std::vector<std::string>{"case1"}, py::arg("threads") = 0,
             py::arg("settings") = py::dict(), py::arg("aggregation") = "mean",
             py::arg("per_case") = false, py::arg("cvar_alpha") = kDefaultCvarAlpha,
             R"(Scores of many chromosomes on one or more cases, on this process's threads.

genes_2d: an (n, 34) array, one chromosome per row.
cases: built-in case names or profile CSV paths, as in a job file.
threads: 0 for one per core (OMP_NUM_THREADS if set); the scores never
    depend on it.
settings: {name: value}, as for simulate.
aggregation: "mean", "min" or "cvar" of a chromosome's case scores, as a
    training job's fitness combines them.
per_case: return each case's score instead, shape (n, len(cases)).
cvar_alpha: for "cvar", the share of worst cases averaged, in (0, 1] (the
    job key cvar_alpha): the mean of the worst ceil(cvar_alpha * n) scores.

Returns a float64 array of shape (n,), or (n, len(cases)) with per_case.
The scores are bit-identical to the CLI's (`deburr evaluate --json`). The
GIL is released while the passes run.)");
}

}  // namespace deburr::python
