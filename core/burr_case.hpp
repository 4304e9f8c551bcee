// Cases (SPEC 1): the workpiece surface a pass starts from, on the grid the
// settings define. Built-in burrs case1..case3, or a measured profile from CSV.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "settings.hpp"

namespace deburr {

// The desired, finished line x1 = 0.4 [m].
inline constexpr double kDesiredLine = 0.4;

// How far the tool may move off the line before a pass fails as unstable:
// |x1 - 0.4| > 0.05 (SPEC 4) [m].
inline constexpr double kInstabilityWindow = 0.05;

// The surface grid along x2: cells [i dx, (i+1) dx), i = 0 .. cells-1.
struct Grid {
  double dx;
  double w;        // tool width
  double L;        // line length
  int cells;       // ceil((L + w)/dx - 1e-9)
  int line_cells;  // the cells of the line: the first ones whose centre (i + 1/2) dx <= L

  explicit Grid(const Settings& settings);
  double centre(int i) const { return (i + 0.5) * dx; }
  // The cell under x2: floor(x2/dx) clamped to [0, cells-1].
  int cell_under(double x2) const;
};

struct Case {
  std::string name;             // "case1" or the profile's file name
  std::vector<double> surface;  // initial s = 0.4 - h at every cell centre
};

// Names of the built-in cases, in order.
std::span<const std::string_view> builtin_case_names();

// Burr height of a built-in case at x2: H ramp(x2) (1 + 0.2 r(x2)) on the burr span.
double builtin_burr_height(double H, double x2, const Settings& settings);

// Built-in case "case1", "case2" or "case3". Throws InputError for other names.
Case make_builtin_case(std::string_view name, const Settings& settings);

// A measured burr profile: CSV of "x2,h" pairs in metres, x2 non-decreasing,
// an optional header line, after an optional UTF-8 byte order mark. Throws InputError naming the
// file and line.
Case load_profile_case(const std::string& path, const Settings& settings);

// The same from text already read (`source` names it in errors).
Case parse_profile_case(std::string_view text, const std::string& source, const Settings& settings);

}  // namespace deburr
