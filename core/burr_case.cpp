#include "burr_case.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "input_error.hpp"
#include "numbers.hpp"
#include "text_file.hpp"

namespace deburr {

namespace {

constexpr std::array<std::string_view, 3> kBuiltinNames = {"case1", "case2", "case3"};
constexpr std::array<double, 3> kBuiltinHeights = {1e-3, 2e-3, 3e-3};

struct ProfilePoint {
  double x2;
  double h;
};

// Piecewise-linear height at `c` through `points` (SPEC 1); 0 outside them.
double interpolate(std::span<const ProfilePoint> points, double c) {
  if (c < points.front().x2 || c > points.back().x2) return 0;
  for (std::size_t j = 0; j + 1 < points.size(); ++j) {
    const ProfilePoint& a = points[j];
    const ProfilePoint& b = points[j + 1];
    if (c <= b.x2) {
      double t = b.x2 == a.x2 ? 0 : (c - a.x2) / (b.x2 - a.x2);
      return a.h + t * (b.h - a.h);
    }
  }
  return 0;
}

std::string file_line(const std::string& source, int line) {
  return source + ":" + std::to_string(line);
}

}  // namespace

Grid::Grid(const Settings& settings)
    : dx(settings.dx),
      w(settings.w),
      L(settings.L),
      cells(static_cast<int>(std::ceil((settings.L + settings.w) / settings.dx - 1e-9))),
      line_cells(0) {
  while (line_cells < cells && centre(line_cells) <= L) ++line_cells;
}

int Grid::cell_under(double x2) const {
  double i = std::floor(x2 / dx);
  if (!(i >= 0)) return 0;  // also catches NaN
  return i >= cells - 1 ? cells - 1 : static_cast<int>(i);
}

std::span<const std::string_view> builtin_case_names() { return kBuiltinNames; }

double builtin_burr_height(double H, double x2, const Settings& s) {
  if (x2 < s.burr_start || x2 > s.burr_end) return 0;
  double ramp = std::max(
      0.0, std::min({1.0, (x2 - s.burr_start) / s.burr_ramp, (s.burr_end - x2) / s.burr_ramp}));
  constexpr double two_pi = 2 * std::numbers::pi;
  double r = 0.5 * std::sin(two_pi * x2 / 0.007) + 0.3 * std::sin(two_pi * x2 / 0.0031 + 1.0) +
             0.2 * std::sin(two_pi * x2 / 0.0013 + 2.0);
  return H * ramp * (1 + 0.2 * r);
}

Case make_builtin_case(std::string_view name, const Settings& settings) {
  auto it = std::find(kBuiltinNames.begin(), kBuiltinNames.end(), name);
  if (it == kBuiltinNames.end()) {
    throw InputError("unknown case '" + std::string(name) +
                     "': the built-in cases are case1, case2 and case3");
  }
  double H = kBuiltinHeights[it - kBuiltinNames.begin()];
  Grid grid(settings);
  Case result{std::string(name), std::vector<double>(grid.cells)};
  for (int i = 0; i < grid.cells; ++i) {
    result.surface[i] = kDesiredLine - builtin_burr_height(H, grid.centre(i), settings);
  }
  return result;
}

Case parse_profile_case(std::string_view text, const std::string& source,
                        const Settings& settings) {
  std::vector<ProfilePoint> points;
  std::istringstream lines{std::string(without_utf8_bom(text))};
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    std::vector<std::string_view> fields = split_numbers(line);
    if (fields.empty()) continue;
    std::optional<double> x2 = fields.size() == 2 ? parse_finite(fields[0]) : std::nullopt;
    std::optional<double> h = fields.size() == 2 ? parse_finite(fields[1]) : std::nullopt;
    if (!x2 || !h) {
      if (points.empty() && number == 1) continue;  // a header line
      throw InputError(file_line(source, number) +
                       ": expected two numbers 'x2,h' in metres, got '" + line + "'");
    }
    if (*h < 0) {
      throw InputError(file_line(source, number) + ": burr height h = " + format_number(*h) +
                       " is negative; heights are measured outwards from the line x1 = 0.4");
    }
    if (*h > kInstabilityWindow) {
      throw InputError(file_line(source, number) + ": burr height h = " + format_number(*h) +
                       " m is more than the 0.05 m the tool may move off the line before a "
                       "pass fails as unstable; give heights in metres");
    }
    if (!points.empty() && *x2 < points.back().x2) {
      throw InputError(file_line(source, number) + ": x2 = " + format_number(*x2) +
                       " is smaller than the previous x2; sort the points by x2");
    }
    points.push_back({*x2, *h});
  }
  if (points.size() < 2) {
    throw InputError(source + ": a profile needs at least two 'x2,h' points, found " +
                     std::to_string(points.size()));
  }
  Grid grid(settings);
  Case result{source, std::vector<double>(grid.cells)};
  for (int i = 0; i < grid.cells; ++i) {
    result.surface[i] = kDesiredLine - interpolate(points, grid.centre(i));
  }
  return result;
}

Case load_profile_case(const std::string& path, const Settings& settings) {
  return parse_profile_case(read_text_file(path, "profile"), path, settings);
}

}  // namespace deburr
