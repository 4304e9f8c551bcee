#include "output.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "api/result_views.hpp"
#include "core/input_error.hpp"
#include "storage/database.hpp"

namespace deburr::cli {

namespace {

// Whether the file at `path` starts with the header of every SQLite file,
// and so of every results file.
bool is_sqlite_file(const std::string& path) {
  char start[kSqliteHeader.size()] = {};
  std::ifstream file(path, std::ios::binary);
  file.read(start, sizeof start);
  return std::string_view(start, static_cast<std::size_t>(file.gcount())) == kSqliteHeader;
}

}  // namespace

OutputFile::OutputFile(std::string path, std::string option)
    : path_(std::move(path)), option_(std::move(option)) {
  namespace fs = std::filesystem;
  std::error_code error;  // a path too long, or a loop of links, is no file
  const fs::file_status status = fs::status(path_, error);
  if (fs::is_directory(status)) {
    throw InputError(fmt::format("{} '{}' is a folder: name a file", option_, path_));
  }
  if (fs::is_regular_file(status)) {
    if (is_sqlite_file(path_)) {
      throw InputError(fmt::format(
          "{} '{}' is an SQLite file (a results database): writing would destroy it; name "
          "another file",
          option_, path_));
    }
    if (access(path_.c_str(), W_OK) != 0) throw InputError(cannot_write());
  } else if (fs::exists(status)) {
    open_pipe_or_device();
  } else {
    const std::string folder = fs::path(path_).parent_path().string();
    if (access(folder.empty() ? "." : folder.c_str(), W_OK | X_OK) != 0) {
      throw InputError(cannot_write());
    }
  }
}

OutputFile::~OutputFile() {
  if (!buffer_ && fd_ >= 0) close(fd_);
}

std::ostream& OutputFile::stream() {
  if (!buffer_) {
    if (fd_ < 0) fd_ = open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw InputError(cannot_write());
    buffer_ = std::make_unique<__gnu_cxx::stdio_filebuf<char>>(fd_, std::ios::out);
    stream_.rdbuf(buffer_.get());
  }
  return stream_;
}

void OutputFile::finish() {
  stream_.flush();
  const bool written = stream_.good() && buffer_->close() != nullptr;
  if (!written) throw InputError(fmt::format("writing '{}' failed (disk full?)", path_));
}

void OutputFile::open_pipe_or_device() {
  // Opening a named pipe for writing waits for a process to open it for
  // reading, for ever if none does: it is opened without waiting, which fails
  // at once (ENXIO) when no process reads it.
  fd_ = open(path_.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0 && errno == ENXIO) {
    throw InputError(fmt::format(
        "{} '{}' is a pipe that no process reads: start its reader first, or name a file", option_,
        path_));
  }
  // Writes then wait for the reader, as to any pipe.
  const int flags = fd_ < 0 ? -1 : fcntl(fd_, F_GETFL);
  if (flags < 0 || fcntl(fd_, F_SETFL, flags & ~O_NONBLOCK) != 0) {
    if (fd_ >= 0) close(fd_);
    throw InputError(cannot_write());
  }
}

std::string OutputFile::cannot_write() const {
  return fmt::format("{}: cannot write '{}': check the folder exists and is writable", option_,
                     path_);
}

void print_json(const nlohmann::json& value) { std::cout << json_text(value) << '\n'; }

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

std::string percent_text(double fraction) {
  return std::isnan(fraction) ? "-" : fmt::format("{:.1f}%", 100 * fraction);
}

std::string feasibility_text(const std::optional<Violation>& violation) {
  if (!violation) return "";
  if (violation->feasible()) return "; feasible";
  struct Bound {
    std::string_view name;
    const std::optional<double>& miss;
    std::string_view unit;
  };
  const Bound bounds[] = {{"burr_left", violation->burr_left, "mm"},
                          {"gouge", violation->gouge, "mm"},
                          {"max_force", violation->max_force, "N"},
                          {"removed", violation->removed, "of the burr"}};
  std::string misses;
  for (const Bound& bound : bounds) {
    if (!bound.miss || !(*bound.miss > 0)) continue;
    misses += fmt::format("{}{} {:.4g} {}", misses.empty() ? "" : ", ", bound.name, *bound.miss,
                          bound.unit);
  }
  return fmt::format("; infeasible, violation {:.6g}{}", violation->total,
                     misses.empty() ? " (a pass failed)" : "; missed by " + misses);
}

namespace {

// One row of held_out_text()'s table: `label`, then `figure` of each set as
// `format` prints it, "-" for a set not scored.
template <typename Figure>
std::string held_out_row(std::string_view label, const HeldOutSummary& s, const Figure& figure) {
  std::string row = fmt::format("  {:<20}", label);
  for (const std::optional<SetFigures>& set : {std::optional(s.training), s.validation, s.test}) {
    row += fmt::format(" {:>12}", set ? figure(*set) : "-");
  }
  return row + '\n';
}

std::string fixed(double value, int decimals) { return fmt::format("{:.{}f}", value, decimals); }

}  // namespace

std::string held_out_text(const HeldOutSummary& s) {
  std::string text = fmt::format(
      "selected rules (generation {}, individual {}) on training, validation and test:\n"
      "  {:<20} {:>12} {:>12} {:>12}\n",
      s.gen, s.idx, "", "training", "validation", "test");
  text += held_out_row("fitness", s, [](auto& f) { return fixed(f.fitness, 6); });
  text += held_out_row("case mean", s, [](auto& f) { return fixed(f.scores.mean, 6); });
  text += held_out_row("case min", s, [](auto& f) { return fixed(f.scores.min, 6); });
  text += held_out_row("case cvar", s, [](auto& f) { return fixed(f.scores.cvar, 6); });
  text += held_out_row("worst burr removed", s,
                       [](auto& f) { return percent_text(f.worst_removed_frac); });
  text +=
      held_out_row("max burr left mm", s, [](auto& f) { return fixed(f.max_burr_left * 1e3, 4); });
  text += held_out_row("max gouge mm", s, [](auto& f) { return fixed(f.max_gouge * 1e3, 4); });
  text += held_out_row("max force N", s, [](auto& f) { return fixed(f.max_force, 3); });
  text += held_out_row("workpieces", s, [](auto& f) { return std::to_string(f.workpieces); });
  if (s.training.feasible) {
    text += held_out_row("feasible", s, [](auto& f) {
      return fmt::format("{}/{}", f.feasible.value_or(0), f.workpieces);
    });
  }
  if (s.gap) {
    text += fmt::format("  training - test: fitness {:.6f}, case cvar {:.6f}\n", s.gap->fitness,
                        s.gap->cvar);
  }
  if (s.workpieces.empty()) return text;
  std::vector<std::string> labels;
  for (const HeldOutWorkpiece& w : s.workpieces) {
    labels.push_back(fmt::format("{} {}", enum_name(w.set), w.name));
  }
  const std::size_t width = first_column_width(labels);
  text += "  " + result_table_header("workpiece", width) + '\n';
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const HeldOutWorkpiece& w = s.workpieces[i];
    text +=
        "  " + result_table_row(labels[i], w.result, width) + feasibility_text(w.violation) + '\n';
  }
  return text;
}

std::string removal_text(const BurrRemoval& removal) {
  return fmt::format("burr removed {}, max burr left {:.3f} mm", percent_text(removal.removed_frac),
                     removal.max_burr_left * 1e3);
}

std::string result_summary(const EvaluationResult& r, Objective objective, double control_period) {
  std::string text;
  text += fmt::format(
      "  score          {:.6f}  ({} objective: position {:.6f} + force {:.6f} + "
      "time {:.6f}; q {:.6f})\n",
      r.score, enum_name(objective), r.position_part, r.force_part, r.time_term, r.q);
  text += fmt::format("  burr removed   {}\n", percent_text(r.removed_frac));
  text += fmt::format("  max burr left  {:.4f} mm\n", r.max_burr_left * 1e3);
  text += fmt::format("  max gouge      {:.4f} mm\n", r.max_gouge * 1e3);
  text += fmt::format("  score1, score2 {:.6f}, {:.6f}\n", r.score1, r.score2);
  text += fmt::format("  count          {} control instants ({:.2f} s)\n", r.count,
                      r.count * control_period);
  text += fmt::format("  fail reason    {}\n", enum_name(r.fail_reason));
  text += fmt::format("  max |F1|, |F2| {:.4f} N, {:.4f} N\n", r.max_abs_f1, r.max_abs_f2);
  return text;
}

std::string result_table_header(std::string_view first_column, std::size_t width) {
  return fmt::format(
      "{:<{}} {:>10} {:>8} {:>8} {:>9} {:>9} {:>11} {:>10} {:>8} {:>6} {:<12} {:>8} {:>8}",
      first_column, width, "score", "q", "removed", "left mm", "gouge mm", "score1", "score2",
      "time", "count", "fail_reason", "|F1| N", "|F2| N");
}

std::string result_table_row(std::string_view first_column, const EvaluationResult& r,
                             std::size_t width) {
  return fmt::format(
      "{:<{}} {:>10.4f} {:>8.4f} {:>8} {:>9.4f} {:>9.4f} {:>11.4f} {:>10.4f} {:>8.4f} {:>6} "
      "{:<12} {:>8.3f} {:>8.3f}",
      first_column, width, r.score, r.q, percent_text(r.removed_frac), r.max_burr_left * 1e3,
      r.max_gouge * 1e3, r.score1, r.score2, r.time_term, r.count, enum_name(r.fail_reason),
      r.max_abs_f1, r.max_abs_f2);
}

std::size_t first_column_width(std::span<const std::string> labels) {
  std::size_t width = 12;
  for (const std::string& label : labels) width = std::max(width, label.size());
  return width;
}

std::string result_table_legend() {
  return "q: the share of the possible improvement achieved (1 under the paper objective); "
         "score1,\nscore2: the raw position and force sums; time: the time term; count: the "
         "control\ninstants the pass took; fail_reason: none, or why the pass failed "
         "(docs/MODEL.md)\n";
}

void write_trace_csv(OutputFile& output, const Trace& trace) {
  std::ostream& file = output.stream();
  file.precision(17);
  file << "t,x1,x2,v1,v2,xd1,xd2,M1,M2,B1,B2,K1,K2,F1,F2,surface\n";
  for (const TraceRow& r : trace) {
    for (double value : {r.t, r.x1, r.x2, r.v1, r.v2, r.xd1, r.xd2, r.M1, r.M2, r.B1, r.B2, r.K1,
                         r.K2, r.F1, r.F2}) {
      file << value << ',';
    }
    file << r.surface << '\n';
  }
  output.finish();
}

void write_surface_csv(OutputFile& output, const Grid& grid, std::span<const double> initial,
                       std::span<const double> final_surface) {
  std::ostream& file = output.stream();
  file.precision(17);
  file << "x2,initial,final\n";
  for (int i = 0; i < grid.cells; ++i) {
    file << grid.centre(i) << ',' << initial[i] << ',' << final_surface[i] << '\n';
  }
  output.finish();
}

}  // namespace deburr::cli
