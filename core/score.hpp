// The paper's evaluation score (SPEC 6) of one finished pass.
#pragma once

#include <span>

#include "burr_case.hpp"
#include "evaluation_result.hpp"
#include "settings.hpp"

namespace deburr {

// The position term of one sample, for d = 0.4 - X01: +1 on the line
// (|d| < tol), exp(-p3_burr d) where burr is left, -exp(p3_gouge |d|) where gouged.
double position_term(double d, const Settings& settings);

// The force term of one sample: exp(-p1 (F1 - Flmt)^2) exp(-p1 (F2 - Flmt)^2).
double force_term(double f1, double f2, const Settings& settings);

// Fills score, score1, score2, the weighted parts and the time term of
// `result` from the samples of a successful pass (sample i: the tool's x2 and
// the forces at control instant i) and the final surface.
void score_pass(std::span<const double> sample_x2, std::span<const double> sample_f1,
                std::span<const double> sample_f2, std::span<const double> final_surface,
                const Grid& grid, const Settings& settings, EvaluationResult& result);

// Sets max_gouge and max_burr_left of `result` from `surface`, over the cells
// with centres in [0, L].
void measure_surface(std::span<const double> surface, const Grid& grid, EvaluationResult& result);

}  // namespace deburr
