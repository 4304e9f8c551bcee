// Progress of long commands: a line redrawn in place on a terminal, and, for
// training in a log, a line now and then.
#pragma once

#include <chrono>
#include <string>

#include "optimizer/generation_record.hpp"
#include "service/refinement_service.hpp"

namespace deburr::cli {

// One line on standard error (a terminal) that each draw replaces.
class LiveLine {
 public:
  ~LiveLine() { end(); }
  void draw(const std::string& text);
  // Ends the line so that other output starts on a line of its own.
  void end();

 private:
  bool drawn_ = false;
};

// Training's progress: on a terminal a live line redrawn every generation;
// in a log (standard error elsewhere) the first generation, then one every
// kLogInterval, and the last, the one an interrupt stopped after included;
// at log level debug, every generation.
class ProgressLine : public GenerationObserver {
 public:
  static constexpr std::chrono::seconds kLogInterval{10};

  // live: draw on a terminal rather than log.
  explicit ProgressLine(bool live) : live_(live) {}
  ~ProgressLine() override;

  // The generation the run stops after at the latest, for the ETA.
  void set_last_generation(int generation) { last_generation_ = generation; }

  void on_generation(const GenerationRecord& record) override;

  // Ends a live line, or logs the last generation if the log has not.
  void end_line();

 private:
  void log(const std::string& line);

  int last_generation_ = 0;
  bool live_;
  LiveLine live_line_;
  int generations_seen_ = 0;
  long evaluated_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point logged_at_;
  std::string unlogged_;  // the last generation's line, when the log skipped it
};

// A refinement's progress on a terminal: the evaluation, the best so far, the
// rate and the time left, redrawn at most ten times a second.
class RefineProgress : public RefinementObserver {
 public:
  explicit RefineProgress(int max_evals) : max_evals_(max_evals) {}
  void on_evaluation(int n, const Genes& genes, double fitness, double best_so_far) override;
  void end_line() { line_.end(); }

 private:
  int max_evals_;
  LiveLine line_;
  std::chrono::steady_clock::time_point first_at_, drawn_at_;
};

}  // namespace deburr::cli
