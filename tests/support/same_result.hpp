// Bit-for-bit comparison of evaluation results, for the determinism tests.
#pragma once

#include <cstring>

#include "core/evaluation_result.hpp"

namespace deburr {

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Whether every field of `a` and `b` holds the same bits.
inline bool same_result(const EvaluationResult& a, const EvaluationResult& b) {
  return same_bits(a.score, b.score) && same_bits(a.score1, b.score1) &&
         same_bits(a.score2, b.score2) && same_bits(a.position_part, b.position_part) &&
         same_bits(a.force_part, b.force_part) && same_bits(a.time_term, b.time_term) &&
         same_bits(a.q, b.q) && a.count == b.count && a.fail_reason == b.fail_reason &&
         same_bits(a.max_abs_f1, b.max_abs_f1) && same_bits(a.max_abs_f2, b.max_abs_f2) &&
         same_bits(a.max_gouge, b.max_gouge) && same_bits(a.max_burr_left, b.max_burr_left) &&
         same_bits(a.removed_frac, b.removed_frac);
}

}  // namespace deburr
