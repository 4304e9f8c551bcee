// Fuzzes parse_generator_config(), the [generator] table `deburr workpieces
// --config FILE` reads (and a manifest holds), then draws workpieces with it.
//
// Expected outcomes: a configuration, or InputError. A finding: any other
// exception, a crash, a sanitizer report or a hang (a range that made the
// generator loop without end or fill memory); or an accepted configuration
// that (a) fails GeneratorConfig::validate(), (b) does not read back the same
// from the table generator_toml() writes for it, or (c) draws a workpiece
// whose profile does not parse, peaks above its height range or leaves the
// line, or whose settings leave their ranges.
#include <sstream>

#include "core/burr_case.hpp"
#include "core/numbers.hpp"
#include "fuzz_support.hpp"
#include "optimizer/workpiece_generator.hpp"

using deburr::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto config = deburr::fuzz::unless_refused([&] {
    return deburr::parse_generator_config(deburr::fuzz::text_of(data, size), "fuzz.toml");
  });
  if (!config) return 0;
  config->validate();  // an InputError escaping here is a finding
  check(deburr::parse_generator_config(deburr::generator_toml(*config), "again.toml") == *config,
        "an accepted configuration reads back the same from its own table");

  const deburr::Settings settings;
  for (const deburr::WorkpieceSpec& spec : deburr::generate_workpieces(*config, 1, 4, settings)) {
    deburr::parse_profile_case(spec.profile_csv, spec.name, settings);  // InputError: a finding
    std::istringstream lines(spec.profile_csv);
    std::string line;
    std::getline(lines, line);  // the header
    while (std::getline(lines, line)) {
      const auto fields = deburr::split_list(line);
      const double x2 = *deburr::parse_finite(fields.at(0));
      const double h = *deburr::parse_finite(fields.at(1));
      check(h >= 0 && h <= config->height.max, "every height within the height range");
      check(x2 >= settings.w + 1e-3 && x2 <= settings.L,
            "every point w + 1 mm past the tool's start, by L");
    }
    for (std::size_t i = 0; i < spec.settings.size(); ++i) {
      const deburr::Range range = config->spread.at(i).range;
      check(spec.settings[i].value >= range.min && spec.settings[i].value <= range.max,
            "every setting within its range");
    }
  }
  return 0;
}
