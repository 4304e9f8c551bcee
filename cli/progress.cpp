#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli/output.hpp"

namespace deburr::cli {

namespace {

// "m:ss", or "h:mm:ss" from an hour on: a duration for people.
std::string clock_text(double seconds) {
  long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// "1234 evaluations/s  ETA 0:12": `done` of `total` steps (generations,
// evaluations) took `elapsed` seconds and made `evaluations`.
std::string pace_text(long evaluations, int done, int total, double elapsed) {
  const double rate = elapsed > 0 ? evaluations / elapsed : 0;
  const double eta = done > 0 ? (total - done) * elapsed / done : 0;
  return fmt::format("{:.0f} evaluations/s  ETA {}", rate, clock_text(eta));
}

// The columns of the terminal behind standard error; 0 if it does not say.
std::size_t terminal_columns() {
  winsize size{};
  return ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 ? size.ws_col : 0;
}

}  // namespace

void LiveLine::draw(const std::string& text) {
  // A line longer than the terminal wraps, and the next draw, which returns
  // to the start of the last row only, would leave the first rows behind.
  const std::size_t columns = terminal_columns();
  const std::string shown =
      columns > 1 && text.size() >= columns ? text.substr(0, columns - 1) : text;
  std::fprintf(stderr, "\r%s\033[K", shown.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void LiveLine::end() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

ProgressLine::~ProgressLine() { end_line(); }

void ProgressLine::end_line() {
  live_line_.end();
  if (!unlogged_.empty()) spdlog::info("{}", unlogged_);
  unlogged_.clear();
}

void ProgressLine::on_generation(const GenerationRecord& r) {
  ++generations_seen_;
  evaluated_ += r.evaluated;
  const std::string line = fmt::format(
      "generation {}/{}  best {:.6f} ({})  mean {:.6f}  {}", r.generation, last_generation_, r.best,
      removal_text(burr_removal(r.results_of(r.best_index))), r.mean,
      pace_text(evaluated_, generations_seen_, generations_seen_ + last_generation_ - r.generation,
                seconds_since(start_)));
  if (live_) {
    live_line_.draw(line);
  } else {
    log(line);
  }
}

void ProgressLine::log(const std::string& line) {
  if (spdlog::should_log(spdlog::level::debug)) {
    spdlog::debug("{}", line);
    return;
  }
  const auto now = std::chrono::steady_clock::now();
  if (generations_seen_ == 1 || now - logged_at_ >= kLogInterval) {
    spdlog::info("{}", line);
    logged_at_ = now;
    unlogged_.clear();
  } else {
    unlogged_ = line;
  }
}

void RefineProgress::on_evaluation(int n, const Genes&, double, double best_so_far) {
  const auto now = std::chrono::steady_clock::now();
  if (n == 1) first_at_ = now;  // the pace counts from the first evaluation, past the set-up
  if (n > 1 && n < max_evals_ && now - drawn_at_ < std::chrono::milliseconds(100)) return;
  drawn_at_ = now;
  line_.draw(fmt::format("evaluation {}/{}  best {:.6f}  {}", n, max_evals_, best_so_far,
                         pace_text(n - 1, n - 1, max_evals_ - 1, seconds_since(first_at_))));
}

}  // namespace deburr::cli
