#include "progress.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli/output.hpp"

namespace deburr::cli {

namespace {

std::string clock_text(double seconds) {
  long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressLine::~ProgressLine() { end_line(); }

void ProgressLine::end_line() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

void ProgressLine::on_generation(const GenerationRecord& r) {
  ++generations_seen_;
  evaluated_ += r.evaluated;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? evaluated_ / elapsed : 0;
  const int remaining = last_generation_ - r.generation;
  const double eta = remaining * elapsed / generations_seen_;
  std::string line = fmt::format(
      "generation {}/{}  best {:.6f} ({})  mean {:.6f}  {:.0f} evaluations/s  ETA {}", r.generation,
      last_generation_, r.best, removal_text(burr_removal(r.results_of(r.best_index))), r.mean,
      rate, clock_text(eta));
  if (live_) {
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
    std::fflush(stderr);
    drawn_ = true;
  } else {
    spdlog::info("{}", line);
  }
}

}  // namespace deburr::cli
