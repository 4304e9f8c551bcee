// deburr.open_results(path): a read-only view of a results database. Runs,
// generations, individuals and bests as the query commands' --json prints
// them (the views of api/result_views.hpp), or as pandas DataFrames.
#pragma once

#include <pybind11/pybind11.h>

namespace deburr::python {

void add_results_view(pybind11::module_& module);

}  // namespace deburr::python
