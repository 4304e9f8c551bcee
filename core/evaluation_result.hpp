// EvaluationResult: everything one simulated deburring pass reports (SPEC 6).
#pragma once

#include <optional>
#include <string_view>

namespace deburr {

enum class FailReason { none, too_slow, force_limit, unstable };

std::string_view fail_reason_name(FailReason reason);

// The reason called `name` ("none", "too_slow", ...), or nothing.
std::optional<FailReason> parse_fail_reason(std::string_view name);

struct EvaluationResult {
  double score = 0;          // total: position_part + force_part + time_term
  double score1 = 0;         // raw position sum
  double score2 = 0;         // raw force sum
  double position_part = 0;  // W1 score1 / (2 count)
  double force_part = 0;     // W2 score2 / (2 count)
  double time_term = 0;      // (100 - W1 - W2) exp(-p2 count)
  int count = 0;             // control instants used (see SPEC 4 for failures)
  FailReason fail_reason = FailReason::none;
  double max_abs_f1 = 0;     // over all physics steps [N]
  double max_abs_f2 = 0;     // over all physics steps [N]
  double max_gouge = 0;      // deepest cut below the line, cells in [0, L] [m]
  double max_burr_left = 0;  // highest material left above the line [m]

  bool failed() const { return fail_reason != FailReason::none; }
};

}  // namespace deburr
