// The Python module `deburr`: docs/PYTHON.md.
#include <pybind11/pybind11.h>

#include "python/errors.hpp"
#include "python/layout.hpp"
#include "python/passes.hpp"
#include "python/results_view.hpp"

PYBIND11_MODULE(deburr, module) {
  module.doc() = R"(deburr: fuzzy rules that tune a robot's impedance controller while it
deburrs a workpiece, scored by a deterministic simulator.

simulate()        one pass of a chromosome on a case (as `deburr simulate --json`)
evaluate_batch()  many chromosomes on one or more cases, on this process's threads
table1()          the paper's ten initial chromosomes, gene_bounds(), settings(),
                  rule_tables()
open_results()    a read-only view of a results database (as the query commands)

Bad input raises deburr.InputError (a ValueError) with the CLI's one-line
message; an unreadable results file deburr.StorageError (a RuntimeError).
Both derive from deburr.Error. docs/PYTHON.md has the whole API.)";
  module.attr("__version__") = DEBURR_VERSION;
  deburr::python::register_errors(module);
  deburr::python::add_passes(module);
  deburr::python::add_layout(module);
  deburr::python::add_results_view(module);
}
