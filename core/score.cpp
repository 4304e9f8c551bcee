#include "score.hpp"

#include <cmath>

namespace deburr {

double position_term(double d, const Settings& settings) {
  if (std::abs(d) < settings.tol) return 1;
  if (d > 0) return std::exp(-settings.p3_burr * d);
  return -std::exp(settings.p3_gouge * std::abs(d));
}

double force_term(double f1, double f2, const Settings& settings) {
  double e1 = f1 - settings.Flmt;
  double e2 = f2 - settings.Flmt;
  return std::exp(-settings.p1 * (e1 * e1)) * std::exp(-settings.p1 * (e2 * e2));
}

void score_pass(std::span<const double> sample_x2, std::span<const double> sample_f1,
                std::span<const double> sample_f2, std::span<const double> final_surface,
                const Grid& grid, const Settings& settings, EvaluationResult& result) {
  const std::size_t count = sample_x2.size();
  double score1 = 0;
  double score2 = 0;
  for (std::size_t i = 0; i < count; ++i) {
    double x01 = final_surface[grid.cell_under(sample_x2[i])];
    score1 += position_term(kDesiredLine - x01, settings);
    score2 += force_term(sample_f1[i], sample_f2[i], settings);
  }
  const double n = static_cast<double>(count);
  result.score1 = score1;
  result.score2 = score2;
  result.position_part = settings.W1 * score1 / (2 * n);
  result.force_part = settings.W2 * score2 / (2 * n);
  result.time_term = (100 - settings.W1 - settings.W2) * std::exp(-settings.p2 * n);
  result.score = result.position_part + result.force_part + result.time_term;
}

void measure_surface(std::span<const double> surface, const Grid& grid, EvaluationResult& result) {
  double gouge = 0;
  double burr = 0;
  for (int i = 0; i < grid.cells && grid.centre(i) <= grid.L; ++i) {
    double d = kDesiredLine - surface[i];
    if (d > burr) burr = d;
    if (-d > gouge) gouge = -d;
  }
  result.max_gouge = gouge;
  result.max_burr_left = burr;
}

}  // namespace deburr
