// What a chromosome is: deburr.table1() (the paper's initial chromosomes),
// deburr.gene_bounds(), deburr.settings() and deburr.rule_tables().
#pragma once

#include <pybind11/pybind11.h>

namespace deburr::python {

void add_layout(pybind11::module_& module);

}  // namespace deburr::python
