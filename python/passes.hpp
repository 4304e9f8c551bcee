// deburr.simulate (one pass, as `deburr simulate`) and deburr.evaluate_batch
// (chromosomes x cases on this process's threads, as `deburr evaluate`).
#pragma once

#include <pybind11/pybind11.h>

namespace deburr::python {

void add_passes(pybind11::module_& module);

}  // namespace deburr::python
