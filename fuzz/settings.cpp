// Fuzzes --set NAME=VALUE: each input line is one assignment, applied to the
// default settings with apply_assignment() and then validated and turned into
// a Model, as `simulate`, `evaluate` and `train` do before simulating.
//
// Expected outcomes: settings, or InputError. A finding: any other exception,
// a crash, a sanitizer report or a hang; or accepted settings that break the
// bounds Settings::validate() exists to keep, which the simulator relies on:
// 1 to 1e6 physics steps per control period, at most 1e8 in one pass, 1 to
// 1e7 surface cells of which at least one is on the line; or a field whose
// printed value (setting_text, as job files and the settings list show it)
// does not apply back to the same value.
#include <string_view>

#include "core/model.hpp"
#include "core/settings.hpp"
#include "fuzz_support.hpp"

using deburr::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto parsed = deburr::fuzz::unless_refused([&] {
    deburr::Settings assigned;
    std::string_view text = deburr::fuzz::text_of(data, size);
    while (!text.empty()) {
      const std::size_t end = text.find('\n');
      deburr::apply_assignment(assigned, text.substr(0, end));
      text = end == std::string_view::npos ? std::string_view() : text.substr(end + 1);
    }
    assigned.validate();
    return assigned;
  });
  if (!parsed) return 0;
  const deburr::Settings& settings = *parsed;
  const deburr::Model model(settings);  // validates again: an InputError here is a finding
  const long long steps = model.steps_per_control();
  check(steps >= 1 && steps <= 1000000, "1 to 1e6 physics steps per control period");
  check(steps * settings.max_count <= 100000000, "at most 1e8 physics steps in one pass");
  const deburr::Grid& grid = model.grid();
  check(grid.cells >= 1 && grid.cells <= 10000000, "1 to 1e7 surface cells");
  check(grid.line_cells >= 1 && grid.line_cells <= grid.cells, "the line has a cell");

  deburr::Settings reread;
  for (const deburr::SettingField& field : deburr::setting_fields()) {
    deburr::apply_setting(reread, field.name, deburr::setting_text(settings, field));
  }
  for (const deburr::SettingField& field : deburr::setting_fields()) {
    check(deburr::setting_value(reread, field) == deburr::setting_value(settings, field),
          "every printed setting applies back to the same value");
  }
  return 0;
}
