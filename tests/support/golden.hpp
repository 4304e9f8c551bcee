// Comparing with numbers the reference implementation printed to a given
// number of significant digits.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace deburr::test {

// Half a unit in the last of `digits` significant digits of `printed`, plus a
// hair for the reference's own rounding.
inline double printed_tolerance(double printed, int digits) {
  if (printed == 0) return 1e-15;
  const double unit = std::pow(10.0, std::floor(std::log10(std::abs(printed))) - digits + 1);
  return 0.5 * unit + 1e-12 * std::abs(printed);
}

inline void expect_printed(double value, double printed, int digits, const std::string& what) {
  EXPECT_NEAR(value, printed, printed_tolerance(printed, digits)) << what;
}

}  // namespace deburr::test
