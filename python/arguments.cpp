#include "arguments.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <cmath>

#include "core/input_error.hpp"
#include "core/numbers.hpp"

namespace py = pybind11;

namespace deburr::python {

namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// An array's shape as Python writes it: (34,) or (5, 33).
std::string shape_text(const py::array& array) {
  std::vector<std::string> sizes;
  for (py::ssize_t d = 0; d < array.ndim(); ++d) sizes.push_back(std::to_string(array.shape(d)));
  return sizes.size() == 1 ? "(" + sizes.front() + ",)"
                           : fmt::format("({})", fmt::join(sizes, ", "));
}

std::string value_text(double value) {
  return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
}

// Whether `value` is a whole number: an int or an integer numpy scalar, not a bool.
bool is_integer(py::handle value) {
  return !py::isinstance<py::bool_>(value) && PyIndex_Check(value.ptr());
}

// The text `--set name=value` would carry for a Python value.
std::string setting_text(std::string_view name, py::handle value) {
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (is_integer(value)) return py::str(py::int_(py::reinterpret_borrow<py::object>(value)));
  if (!py::isinstance<py::bool_>(value) &&
      (PyFloat_Check(value.ptr()) || py::hasattr(value, "__float__"))) {
    return format_number(py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>());
  }
  throw InputError(fmt::format("setting {} = {}: give a number, or a name such as 'paper'", name,
                               py::repr(value).cast<std::string>()));
}

}  // namespace

Genes chromosome_argument(py::handle genes, std::string_view name) {
  const DoubleArray array = DoubleArray::ensure(genes);
  if (!array) {
    throw InputError(
        fmt::format("{} must be {} numbers, a sequence or an array", name, kGeneCount));
  }
  if (array.ndim() != 1) {
    throw InputError(fmt::format("{} has shape {}: a chromosome is one row of {} values", name,
                                 shape_text(array), kGeneCount));
  }
  if (array.size() != kGeneCount) {
    throw InputError(
        fmt::format("{} has {} values; a chromosome has {}", name, array.size(), kGeneCount));
  }
  Genes out{};
  for (int i = 0; i < kGeneCount; ++i) {
    out[i] = array.at(i);
    if (!std::isfinite(out[i])) {
      throw InputError(
          fmt::format("{}[{}] is {}, not a finite number", name, i, value_text(out[i])));
    }
  }
  return out;
}

std::vector<Genes> batch_argument(py::handle genes, std::string_view name) {
  const DoubleArray array = DoubleArray::ensure(genes);
  if (!array) {
    throw InputError(fmt::format("{} must be an (n, {}) array of numbers, or n sequences of {}",
                                 name, kGeneCount, kGeneCount));
  }
  if (array.ndim() != 2) {
    throw InputError(fmt::format("{} has shape {}: give one chromosome per row, shape (n, {})",
                                 name, shape_text(array), kGeneCount));
  }
  if (array.shape(1) != kGeneCount) {
    throw InputError(fmt::format("{} has {} values per row; a chromosome has {}", name,
                                 array.shape(1), kGeneCount));
  }
  const auto values = array.unchecked<2>();
  std::vector<Genes> batch(static_cast<std::size_t>(array.shape(0)));
  for (py::ssize_t r = 0; r < array.shape(0); ++r) {
    for (int i = 0; i < kGeneCount; ++i) {
      const double value = values(r, i);
      if (!std::isfinite(value)) {
        throw InputError(
            fmt::format("{}[{}, {}] is {}, not a finite number", name, r, i, value_text(value)));
      }
      batch[static_cast<std::size_t>(r)][i] = value;
    }
  }
  return batch;
}

Settings settings_argument(const py::dict& overrides) {
  Settings settings;
  for (auto [key, value] : overrides) {
    if (!py::isinstance<py::str>(key)) {
      throw InputError(
          fmt::format("settings: {} is not a setting's name (a str, as 'deburr "
                      "settings' lists them)",
                      py::repr(key).cast<std::string>()));
    }
    const std::string name = key.cast<std::string>();
    apply_setting(settings, name, setting_text(name, value));
  }
  return settings;
}

std::vector<CaseSpec> cases_argument(py::handle cases) {
  std::vector<std::string> names;
  if (py::isinstance<py::str>(cases) || py::hasattr(cases, "__fspath__")) {
    names.push_back(path_argument(cases, "cases"));
  } else if (py::isinstance<py::iterable>(cases)) {
    for (py::handle name : cases) names.push_back(path_argument(name, "cases"));
  } else {
    throw InputError("cases must be a list of case names or profile CSV paths, e.g. ['case1']");
  }
  if (names.empty()) throw InputError("cases needs at least one case, e.g. ['case1', 'case2']");
  std::vector<CaseSpec> specs;
  for (const std::string& name : names) specs.push_back(case_spec(name, "."));
  return specs;
}

Aggregation aggregation_argument(std::string_view name) {
  if (const std::optional<Aggregation> aggregation = parse_enum<Aggregation>(name)) {
    return *aggregation;
  }
  throw InputError(fmt::format("aggregation must be {}, not \"{}\"",
                               quoted_alternatives(enum_name_list<Aggregation>()), name));
}

double cvar_alpha_argument(double alpha) {
  const JobKey& key = job_key("", "cvar_alpha");
  if (!key.range().contains(alpha)) throw InputError(out_of_range(key.name, alpha, key.range()));
  return alpha;
}

int threads_argument(int threads) {
  const JobKey& key = job_key("", "threads");
  if (!key.range().contains(threads)) {
    throw InputError(
        fmt::format("threads = {} is out of range: use {} to {}", threads, key.min, key.max));
  }
  return threads;
}

std::string run_argument(py::handle run) {
  if (py::isinstance<py::str>(run)) return run.cast<std::string>();
  if (is_integer(run)) return py::str(py::int_(py::reinterpret_borrow<py::object>(run)));
  throw InputError(fmt::format("run must be a run's id (an int) or name (a str), not {}",
                               py::repr(run).cast<std::string>()));
}

std::string path_argument(py::handle path, std::string_view name) {
  std::string text;
  if (py::isinstance<py::str>(path)) {
    text = path.cast<std::string>();
  } else if (py::hasattr(path, "__fspath__")) {
    text = py::module_::import("os").attr("fsdecode")(path).cast<std::string>();
  } else {
    throw InputError(fmt::format("{}: {} is not a path (a str or an os.PathLike)", name,
                                 py::repr(path).cast<std::string>()));
  }
  if (text.empty()) throw InputError(fmt::format("{}: the path is empty: name a file", name));
  return text;
}

}  // namespace deburr::python
