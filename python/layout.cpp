#include "layout.hpp"

#include <pybind11/numpy.h>

#include <string>

#include "core/burr_case.hpp"
#include "core/rule_layout.hpp"
#include "core/settings.hpp"
#include "python/arguments.hpp"

namespace py = pybind11;

namespace deburr::python {

namespace {

py::array_t<double> table1() {
  py::array_t<double> out({kTable1Count, kGeneCount});
  double* values = out.mutable_data();
  for (int n = 0; n < kTable1Count; ++n) {
    for (double gene : table1_chromosome(n)) *values++ = gene;
  }
  return out;
}

// The default settings with `overrides`, validated.
Settings validated_settings(const py::dict& overrides) {
  Settings settings = settings_argument(overrides);
  settings.validate();
  return settings;
}

py::tuple gene_bounds(const py::dict& overrides) {
  const Settings settings = validated_settings(overrides);
  py::array_t<double> lo(kGeneCount), hi(kGeneCount);
  std::fill_n(lo.mutable_data(), kGeneCount, settings.gene_min);
  std::fill_n(hi.mutable_data(), kGeneCount, settings.gene_max);
  return py::make_tuple(lo, hi);
}

py::dict settings_values(const py::dict& overrides) {
  const Settings settings = validated_settings(overrides);
  py::dict out;
  for (const SettingField& field : setting_fields()) {
    const py::str name(std::string(field.name));
    if (field.is_choice()) {
      out[name] = setting_text(settings, field);
    } else if (field.is_integer()) {
      out[name] = static_cast<long long>(setting_value(settings, field));
    } else {
      out[name] = setting_value(settings, field);
    }
  }
  return out;
}

py::list rule_tables_layout(const py::dict& overrides) {
  const Settings settings = validated_settings(overrides);
  const auto scales = settings.scales();
  py::list out;
  for (int t = 0; t < kTableCount; ++t) {
    const RuleTableLayout& table = rule_tables()[t];
    py::list bounds;
    for (double bound : table.boundaries()) bounds.append(bound);
    py::dict entry;
    entry["name"] = std::string(table.name);
    entry["input"] = std::string(enum_name(table.input));
    entry["unit"] = std::string(table.si_unit);
    entry["scale"] = scales[static_cast<std::size_t>(t)];
    entry["first_gene"] = table.first_gene;
    entry["regions"] = table.regions;
    entry["bounds"] = bounds;
    out.append(entry);
  }
  return out;
}

}  // namespace

void add_layout(py::module_& module) {
  module.attr("GENE_COUNT") = kGeneCount;
  py::list cases;
  for (std::string_view name : builtin_case_names()) cases.append(std::string(name));
  module.attr("CASES") = py::tuple(cases);

  module.def("table1", &table1,
             R"(The paper's Table 1: the ten initial chromosomes, a (10, 34) float64 array
(row 0 is the paper's c1, `--table1 1`).)");
  module.def("gene_bounds", &gene_bounds, py::arg("settings") = py::dict(),
             R"((lo, hi): two arrays of 34, the gene bounds gene_min and gene_max of the
settings (the defaults with `settings` applied), which the optimizers keep
to; an evaluation takes genes as given.)");
  module.def("settings", &settings_values, py::arg("settings") = py::dict(),
             R"(Every setting's value, {name: value} in the order `deburr settings` lists
them: the defaults, with `settings` applied and validated. Whole-number
settings are ints, the objective its name ("line" or "paper").)");
  module.def("rule_tables", &rule_tables_layout, py::arg("settings") = py::dict(),
             R"(The eight rule tables in chromosome order: for each its name (M1 ... X2d),
input (e1, v2 or e2), the unit of its parameter, its scale (SI units per
table unit, from the settings), its first gene, its number of regions (and
genes) and the ascending region bounds of its input [m or m/s].)");
}

}  // namespace deburr::python
