// SIGINT and SIGTERM as a request to stop after the work in flight: while a
// StopSignals lives, the first signal sets stop_requested(); a second one
// stops the program at once.
#pragma once

#include <atomic>

namespace deburr::cli {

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
};

}  // namespace deburr::cli
