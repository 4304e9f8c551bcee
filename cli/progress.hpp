// Progress of a training run: a live line on a terminal, a log line per
// generation otherwise.
#pragma once

#include <chrono>

#include "optimizer/generation_record.hpp"

namespace deburr::cli {

class ProgressLine : public GenerationObserver {
 public:
  // live: redraw one line (on a terminal) rather than log a line each.
  explicit ProgressLine(bool live) : live_(live) {}
  ~ProgressLine() override;

  // The generation the run stops after at the latest, for the ETA.
  void set_last_generation(int generation) { last_generation_ = generation; }

  void on_generation(const GenerationRecord& record) override;

  // Ends a live line so that other output starts on a line of its own.
  void end_line();

 private:
  int last_generation_ = 0;
  bool live_;
  bool drawn_ = false;
  int generations_seen_ = 0;
  long evaluated_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace deburr::cli
