// Printing and writing results: JSON objects, readable summaries, CSV files.
#pragma once

#include <fmt/format.h>

#include <ext/stdio_filebuf.h>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "api/held_out_summary.hpp"
#include "core/burr_case.hpp"
#include "core/evaluation_result.hpp"
#include "core/settings.hpp"
#include "core/simulator.hpp"

namespace deburr::cli {

// Prints one row of a table: `row` is a format string made at run time (with
// columns as wide as their longest entry, say), `columns` its values.
template <typename... Columns>
void print_row(std::string_view row, const Columns&... columns) {
  std::cout << fmt::vformat(row, fmt::make_format_args(columns...));
}

// Prints `value` as one line of JSON on standard output (json_text(): a
// stored text that is not UTF-8 shows its invalid bytes as U+FFFD).
void print_json(const nlohmann::json& value);

// `text` as one CSV field (RFC 4180): quoted, with quotes doubled, when it
// holds a comma, a quote or a line break.
std::string csv_field(std::string_view text);

// A share as a percentage with one decimal, e.g. "95.3%"; "-" for NaN (unknown).
std::string percent_text(double fraction);

// "burr removed 95.3%, max burr left 0.012 mm": what to print beside a score.
std::string removal_text(const BurrRemoval& removal);

// "; feasible", or "; infeasible, violation 0.75; missed by burr_left
// 0.05 mm, max_force 10 N" (the bounds some workpiece exceeds, by the most
// any does): what to print beside an individual of a run with constraints;
// "" for one without.
std::string feasibility_text(const std::optional<Violation>& violation);

// The selected rules on training, validation and test side by side ("-" for
// a set not scored), the training - test gap, and each validation and test
// workpiece's pass with its feasibility_text(); lines ending in a line break.
std::string held_out_text(const HeldOutSummary& summary);

// A multi-line readable summary of one evaluation under `objective`.
std::string result_summary(const EvaluationResult& result, Objective objective,
                           double control_period);

// The header and the row of a one-line-per-result table, and the legend of
// its terse columns (lines ending in a line break) to print below it. The
// first column is `width` wide (first_column_width() of its labels).
std::string result_table_header(std::string_view first_column, std::size_t width = 12);
std::string result_table_row(std::string_view first_column, const EvaluationResult& result,
                             std::size_t width = 12);

// The width of a first column that holds `labels` and its heading: at least 12.
std::size_t first_column_width(std::span<const std::string> labels);
std::string result_table_legend();

// A file the user named for a command to write (simulate --trace and
// --surface). A command makes each of its outputs before it writes any, so
// that a refusal leaves every file as it was and creates none.
class OutputFile {
 public:
  // Checks `path`, which `option` names in errors, and creates nothing.
  // Throws InputError for a folder, a file or folder that cannot be written,
  // a results file (any SQLite file: writing would destroy its runs), and a
  // named pipe that no process reads (writing would wait for ever). A pipe
  // with a reader (a process substitution, >(gzip > t.gz)) or a device is
  // opened here.
  OutputFile(std::string path, std::string option);
  ~OutputFile();
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  // The stream to write to; the first call creates or empties the file.
  std::ostream& stream();

  // Writes out what the stream holds and closes the file. Throws InputError
  // if writing failed (a full disk).
  void finish();

 private:
  void open_pipe_or_device();
  std::string cannot_write() const;

  std::string path_;
  std::string option_;
  int fd_ = -1;
  std::unique_ptr<__gnu_cxx::stdio_filebuf<char>> buffer_;  // owns fd_ once made
  std::ostream stream_{nullptr};
};

// CSV of a trace (one row per control instant). Throws InputError if the
// file cannot be written.
void write_trace_csv(OutputFile& file, const Trace& trace);

// CSV of the surface: cell centre, initial and final height.
void write_surface_csv(OutputFile& file, const Grid& grid, std::span<const double> initial,
                       std::span<const double> final_surface);

}  // namespace deburr::cli
