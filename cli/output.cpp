#include "output.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>

#include "api/result_views.hpp"
#include "core/input_error.hpp"

namespace deburr::cli {

namespace {

std::ofstream open_for_writing(const std::string& path) {
  std::ofstream file(path);
  if (!file)
    throw InputError("cannot write '" + path + "': check the folder exists and is writable");
  file.precision(17);
  return file;
}

void finish_writing(std::ofstream& file, const std::string& path) {
  file.close();
  if (!file) throw InputError("writing '" + path + "' failed (disk full?)");
}

}  // namespace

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

std::string removal_text(const BurrRemoval& removal) {
  return fmt::format("burr removed {}, max burr left {:.3f} mm", percent_text(removal.removed_frac),
                     removal.max_burr_left * 1e3);
}

std::string result_summary(const EvaluationResult& r, Objective objective, double control_period) {
  std::string text;
  text += fmt::format(
      "  score          {:.6f}  ({} objective: position {:.6f} + force {:.6f} + "
      "time {:.6f}; q {:.6f})\n",
      r.score, objective_name(objective), r.position_part, r.force_part, r.time_term, r.q);
  text += fmt::format("  burr removed   {}\n", percent_text(r.removed_frac));
  text += fmt::format("  max burr left  {:.4f} mm\n", r.max_burr_left * 1e3);
  text += fmt::format("  max gouge      {:.4f} mm\n", r.max_gouge * 1e3);
  text += fmt::format("  score1, score2 {:.6f}, {:.6f}\n", r.score1, r.score2);
  text += fmt::format("  count          {} control instants ({:.2f} s)\n", r.count,
                      r.count * control_period);
  text += fmt::format("  fail reason    {}\n", fail_reason_name(r.fail_reason));
  text += fmt::format("  max |F1|, |F2| {:.4f} N, {:.4f} N\n", r.max_abs_f1, r.max_abs_f2);
  return text;
}

std::string result_table_header(std::string_view first_column) {
  return fmt::format(
      "{:<12} {:>10} {:>8} {:>8} {:>9} {:>9} {:>11} {:>10} {:>8} {:>6} {:<12} {:>8} {:>8}",
      first_column, "score", "q", "removed", "left mm", "gouge mm", "score1", "score2", "time",
      "count", "fail_reason", "|F1| N", "|F2| N");
}

std::string result_table_row(std::string_view first_column, const EvaluationResult& r) {
  return fmt::format(
      "{:<12} {:>10.4f} {:>8.4f} {:>8} {:>9.4f} {:>9.4f} {:>11.4f} {:>10.4f} {:>8.4f} {:>6} "
      "{:<12} {:>8.3f} {:>8.3f}",
      first_column, r.score, r.q, percent_text(r.removed_frac), r.max_burr_left * 1e3,
      r.max_gouge * 1e3, r.score1, r.score2, r.time_term, r.count, fail_reason_name(r.fail_reason),
      r.max_abs_f1, r.max_abs_f2);
}

std::string result_table_legend() {
  return "q: the share of the possible improvement achieved (1 under the paper objective); "
         "score1,\nscore2: the raw position and force sums; time: the time term; count: the "
         "control\ninstants the pass took; fail_reason: none, or why the pass failed "
         "(docs/MODEL.md)\n";
}

void write_trace_csv(const std::string& path, const Trace& trace) {
  std::ofstream file = open_for_writing(path);
  file << "t,x1,x2,v1,v2,xd1,xd2,M1,M2,B1,B2,K1,K2,F1,F2,surface\n";
  for (const TraceRow& r : trace) {
    for (double value : {r.t, r.x1, r.x2, r.v1, r.v2, r.xd1, r.xd2, r.M1, r.M2, r.B1, r.B2, r.K1,
                         r.K2, r.F1, r.F2}) {
      file << value << ',';
    }
    file << r.surface << '\n';
  }
  finish_writing(file, path);
}

void write_surface_csv(const std::string& path, const Grid& grid, std::span<const double> initial,
                       std::span<const double> final_surface) {
  std::ofstream file = open_for_writing(path);
  file << "x2,initial,final\n";
  for (int i = 0; i < grid.cells; ++i) {
    file << grid.centre(i) << ',' << initial[i] << ',' << final_surface[i] << '\n';
  }
  finish_writing(file, path);
}

}  // namespace deburr::cli
