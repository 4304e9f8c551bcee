#include "core/burr_case.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/input_error.hpp"

namespace deburr {
namespace {

TEST(Grid, DefaultGridCoversTheLineAndTheTool) {
  Grid grid{Settings{}};
  EXPECT_EQ(grid.cells, 510);  // (0.05 + 0.001) / 1e-4
  EXPECT_EQ(grid.cell_under(0.0), 0);
  EXPECT_EQ(grid.cell_under(0.01005), 100);
  EXPECT_EQ(grid.cell_under(-0.003), 0);
  EXPECT_EQ(grid.cell_under(1.0), 509);
}

TEST(BuiltinCase, BurrsOfOneTwoAndThreeMillimetres) {
  Settings s;
  Grid grid(s);
  for (int k = 1; k <= 3; ++k) {
    Case c = make_builtin_case("case" + std::to_string(k), s);
    ASSERT_EQ(static_cast<int>(c.surface.size()), grid.cells);
    double highest = 0;
    for (int i = 0; i < grid.cells; ++i) {
      double h = kDesiredLine - c.surface[i];
      double x2 = grid.centre(i);
      if (x2 < 0.005 || x2 > 0.045) {
        EXPECT_EQ(h, 0) << x2;
      }
      EXPECT_GE(h, 0);
      highest = std::max(highest, h);
    }
    // H (1 + 0.2 r) with |r| <= 1: between 0.8 H and 1.2 H at its highest.
    EXPECT_GT(highest, 0.8e-3 * k);
    EXPECT_LE(highest, 1.2e-3 * k);
  }
  // In the middle of the first ramp, at x2 = 7.5 mm, the burr is half high
  // times (1 + 0.2 r(x2)).
  EXPECT_DOUBLE_EQ(builtin_burr_height(1e-3, 0.0075, s),
                   1e-3 * 0.5 *
                       (1 + 0.2 * (0.5 * std::sin(2 * std::numbers::pi * 0.0075 / 0.007) +
                                   0.3 * std::sin(2 * std::numbers::pi * 0.0075 / 0.0031 + 1.0) +
                                   0.2 * std::sin(2 * std::numbers::pi * 0.0075 / 0.0013 + 2.0))));
}

TEST(BuiltinCase, UnknownNameIsAnError) {
  EXPECT_THROW(make_builtin_case("case4", Settings{}), InputError);
}

TEST(ProfileCase, LinearInterpolationBetweenPointsAndZeroOutside) {
  Settings s;
  Grid grid(s);
  // Header, then a tent from 1 mm to 3 mm peaking at 2 mm with 1 mm height.
  Case c = parse_profile_case("x2,h\n0.001,0\n0.002,0.001\n0.003,0\n", "tent.csv", s);
  EXPECT_EQ(c.name, "tent.csv");
  for (int i = 0; i < grid.cells; ++i) {
    double x = grid.centre(i);
    double expected = 0;
    if (x >= 0.001 && x <= 0.002) expected = (x - 0.001) / 0.001 * 0.001;
    if (x > 0.002 && x <= 0.003) expected = 0.001 + (x - 0.002) / 0.001 * (0 - 0.001);
    EXPECT_NEAR(kDesiredLine - c.surface[i], expected, 1e-15) << x;
  }
  EXPECT_NEAR(kDesiredLine - c.surface[15], 0.55e-3, 1e-12);  // centre 1.55 mm
}

TEST(ProfileCase, AZeroLengthSegmentIsAStep) {
  Settings s;
  Case c = parse_profile_case("0, 0.001\n0.0100, 0.001\n0.0100, 0.002\n0.02, 0.002\n", "step", s);
  EXPECT_NEAR(kDesiredLine - c.surface[50], 0.001, 1e-15);   // 5.05 mm
  EXPECT_NEAR(kDesiredLine - c.surface[150], 0.002, 1e-15);  // 15.05 mm
  EXPECT_NEAR(kDesiredLine - c.surface[300], 0.0, 1e-15);    // past the last point
}

// A profile saved with a UTF-8 byte order mark and no header lost its first
// point: the mark made the first line unreadable, and it passed for a header.
TEST(ProfileCase, AByteOrderMarkKeepsTheFirstPoint) {
  Settings s;
  const std::string points = "0,0.002\n0.01,0.001\n0.02,0.001\n";
  const Case plain = parse_profile_case(points, "p.csv", s);
  const Case marked = parse_profile_case("\xef\xbb\xbf" + points, "p.csv", s);
  EXPECT_EQ(marked.surface, plain.surface);
  EXPECT_EQ(parse_profile_case("\xef\xbb\xbfx2,h\n" + points, "p.csv", s).surface, plain.surface);
}

TEST(ProfileCase, MalformedFilesNameTheLine) {
  Settings s;
  auto message = [&](const std::string& text) {
    try {
      parse_profile_case(text, "p.csv", s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message("0,0\n0.01,abc\n").find("p.csv:2"), std::string::npos);
  EXPECT_NE(message("0,0\n0.01,0.001,7\n").find("p.csv:2"), std::string::npos);
  EXPECT_NE(message("0,0\n0.02,0\n0.01,0\n").find("p.csv:3: x2"), std::string::npos);
  EXPECT_NE(message("0,0\n0.01,-0.001\n").find("negative"), std::string::npos);
  EXPECT_NE(message("0,0\n0.01,nan\n").find("p.csv:2"), std::string::npos);
  EXPECT_NE(message("0,0\n0.01,inf\n").find("p.csv:2"), std::string::npos);
  // Millimetres given as metres: past the instability window, no pass could cut it.
  EXPECT_NE(message("0,0\n0.01,1.5\n").find("p.csv:2: burr height h = 1.5 m is more than"),
            std::string::npos);
  EXPECT_EQ(message("0,0\n0.01,0.05\n"), "");  // at the window's edge: accepted
  EXPECT_NE(message("x2,h\n0.01,0.001\n").find("at least two"), std::string::npos);
  EXPECT_NE(message("").find("at least two"), std::string::npos);
  EXPECT_THROW(load_profile_case("/nonexistent/profile.csv", s), InputError);
}

}  // namespace
}  // namespace deburr
