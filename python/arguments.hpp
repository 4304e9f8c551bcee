// Python arguments as deburr's values, checked: chromosomes from sequences
// or numpy arrays, settings from a dict, cases, the aggregation with its
// cvar_alpha and the thread count. Each refusal is an InputError with a one-line message that
// names the argument, as the CLI names its option.
#pragma once

#include <pybind11/pybind11.h>

#include <string>
#include <string_view>
#include <vector>

#include "core/rule_layout.hpp"
#include "core/settings.hpp"
#include "optimizer/job.hpp"

namespace deburr::python {

// One chromosome: 34 finite numbers, a sequence or a 1-D array.
Genes chromosome_argument(pybind11::handle genes, std::string_view name);

// A batch of chromosomes: an (n, 34) array of finite numbers (or a sequence
// of n sequences of 34).
std::vector<Genes> batch_argument(pybind11::handle genes, std::string_view name);

// The default settings with each entry of `overrides` (name -> value)
// applied as `--set name=value` applies it: a number (int, float, numpy
// scalar) or text ("2e-4"; a choice's name, e.g. "paper"). Not validated as a
// whole: the Model (or validate()) does that.
Settings settings_argument(const pybind11::dict& overrides);

// Case names (built-in, or profile CSV paths as in job files, relative to the
// working directory): a sequence of str or path-like, or one of them alone.
std::vector<CaseSpec> cases_argument(pybind11::handle cases);

// An aggregation's name: "mean", "min" or "cvar".
Aggregation aggregation_argument(std::string_view name);

// A share of worst cases for the cvar aggregation, in the job key
// cvar_alpha's range, (0, 1], as a job file takes it.
double cvar_alpha_argument(double alpha);

// A thread count in the job key threads' range, as --threads takes.
int threads_argument(int threads);

// A run's id (an int) or name (a str), as the query commands take RUN.
std::string run_argument(pybind11::handle run);

// A path, a str or an os.PathLike (`name` names the argument in errors); an
// empty one is refused, as the CLI refuses it, since a call would read it as
// the argument left out.
std::string path_argument(pybind11::handle path, std::string_view name);

}  // namespace deburr::python
