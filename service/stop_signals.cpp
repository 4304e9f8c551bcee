#include "stop_signals.hpp"

#include <csignal>

namespace deburr {

namespace {

std::atomic<bool> requested{false};

extern "C" void on_stop_signal(int signal) {
  requested.store(true);
  std::signal(signal, SIG_DFL);  // a second signal stops at once
}

}  // namespace

StopSignals::StopSignals() {
  requested.store(false);
  previous_int_ = std::signal(SIGINT, on_stop_signal);
  previous_term_ = std::signal(SIGTERM, on_stop_signal);
  previous_hup_ = std::signal(SIGHUP, on_stop_signal);  // the terminal closed
}

StopSignals::~StopSignals() {
  std::signal(SIGINT, previous_int_);
  std::signal(SIGTERM, previous_term_);
  std::signal(SIGHUP, previous_hup_);
}

const std::atomic<bool>& StopSignals::stop_requested() { return requested; }

}  // namespace deburr
