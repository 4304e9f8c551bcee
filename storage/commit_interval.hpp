// The commit interval: how long a run's writer (RunRecorder) gathers
// generations before it commits them together, which front ends set with
// --commit-interval. docs/SCHEMA.md: what a kill can lose.
#pragma once

#include <string>

#include "core/input_error.hpp"

namespace deburr {

// Ten commits a second cost a run of short generations well under 1% of its
// time, and a kill -9 loses about this much training at most [s].
inline constexpr double kDefaultCommitInterval = 0.1;
inline constexpr double kMaxCommitInterval = 3600;

// Throws InputError, one line, unless 0 <= seconds <= kMaxCommitInterval.
inline void check_commit_interval(double seconds) {
  if (!(seconds >= 0 && seconds <= kMaxCommitInterval)) {
    throw InputError("the commit interval must be 0 to " +
                     std::to_string(static_cast<int>(kMaxCommitInterval)) + " s");
  }
}

}  // namespace deburr
