// Progress of a training run: a live line on a terminal, a log line per
// generation otherwise.
#pragma once

#include <chrono>

#include "optimizer/generation_record.hpp"

namespace deburr::cli {

class ProgressLine : public GenerationObserver {
 public:
  // `last_generation`: the generation the run stops after at the latest.
  ProgressLine(int last_generation, bool live);
  ~ProgressLine() override;

  void on_generation(const GenerationRecord& record) override;

  // Ends a live line so that other output starts on a line of its own.
  void end_line();

 private:
  int last_generation_;
  bool live_;
  bool drawn_ = false;
  int generations_seen_ = 0;
  long evaluated_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace deburr::cli
