// The module's exceptions. deburr.Error is the base of both:
// deburr.InputError (also a ValueError) carries deburr::InputError, with the
// one-line message the CLI prints after "deburr: error: "; deburr.StorageError
// (also a RuntimeError) carries deburr::StorageError, a results file that
// cannot be read. Every other C++ exception reaches Python as pybind11 maps
// it (RuntimeError, MemoryError).
#pragma once

#include <pybind11/pybind11.h>

namespace deburr::python {

// Adds Error, InputError and StorageError to `module` and translates the C++
// exceptions into them.
void register_errors(pybind11::module_& module);

}  // namespace deburr::python
