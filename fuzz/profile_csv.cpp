// Fuzzes parse_profile_case(), the reader of a measured burr profile (the CSV
// of `simulate --profile FILE` and of profile cases in job files), on the
// default grid.
//
// Expected outcomes: a case, or InputError. A finding: any other exception, a
// crash, a sanitizer report or a hang; or a case whose surface does not have
// one value per grid cell, or whose burr height h = 0.4 - surface is not a
// finite number in [0, 0.05] (the parser refuses negative, non-finite and too
// high heights, and the simulator relies on it).
#include <cmath>
#include <string_view>

#include "core/burr_case.hpp"
#include "fuzz_support.hpp"

using deburr::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const deburr::Settings settings;
  const auto parsed = deburr::fuzz::unless_refused([&] {
    return deburr::parse_profile_case(deburr::fuzz::text_of(data, size), "fuzz.csv", settings);
  });
  if (!parsed) return 0;
  const deburr::Case& c = *parsed;
  check(c.surface.size() == static_cast<std::size_t>(deburr::Grid(settings).cells),
        "one surface value per grid cell");
  for (double s : c.surface) {
    check(std::isfinite(s), "the surface is finite");
    check(s <= deburr::kDesiredLine, "burr heights are not negative");
    check(s >= deburr::kDesiredLine - deburr::kInstabilityWindow,
          "burr heights are at most 0.05 m");
  }
  return 0;
}
