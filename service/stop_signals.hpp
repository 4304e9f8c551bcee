// SIGINT, SIGTERM and SIGHUP as a request to stop: while a StopSignals lives, the
// first signal sets stop_requested(), which training and refinement check
// between evaluations; a second one stops the program at once (the run then
// shows as killed, and resumes as after kill -9).
#pragma once

#include <atomic>

namespace deburr {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  static const std::atomic<bool>& stop_requested();

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
  void (*previous_hup_)(int);
};

}  // namespace deburr
