// Options several commands share, declared once so that their names,
// defaults and help read the same everywhere.
#pragma once

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/numbers.hpp"
#include "optimizer/job.hpp"
#include "storage/commit_interval.hpp"
#include "storage/lease.hpp"

namespace deburr::cli {

inline constexpr const char* kDefaultDatabase = "deburr.db";

// Checks that an option's value is a whole number in [min, max], saying
// which of the two it is not (CLI::Range calls both "not in range"), and
// passes it on in decimal. Use with ->transform(): ->check() would drop the
// decimal form, and CLI11 would read "010" as octal.
inline CLI::Validator whole_number(std::int64_t min, std::int64_t max) {
  const std::string range = fmt::format("{} to {}", min, max);
  return CLI::Validator(
      [min, max, range](std::string& input) -> std::string {
        std::int64_t value = 0;
        const char* end = input.data() + input.size();
        const auto [ptr, ec] = std::from_chars(input.data(), end, value);
        if (ec == std::errc::result_out_of_range ||
            (ec == std::errc() && ptr == end && (value < min || value > max))) {
          return fmt::format("{} is out of range: use {}", input, range);
        }
        if (ec != std::errc() || ptr != end || input.empty()) {
          return fmt::format("'{}' is not a whole number: use {}", input, range);
        }
        input = std::to_string(value);  // "010" is ten, not CLI11's octal eight
        return {};
      },
      "in " + range);
}

// Checks that an option's value is a finite number, in [min, max] when they
// are given: CLI11 reads "nan" and "inf" as numbers, and CLI::Range lets NaN
// through (every comparison with it is false). Use with ->check().
inline CLI::Validator finite_number(std::optional<double> min = std::nullopt,
                                    std::optional<double> max = std::nullopt) {
  const std::string range = min && max ? fmt::format("{} to {}", *min, *max) : "";
  return CLI::Validator(
      [min, max, range](const std::string& input) -> std::string {
        const std::optional<double> value = parse_finite(input);
        if (!value) {
          return fmt::format("'{}' is not a finite number{}", input,
                             range.empty() ? "" : ": use " + range);
        }
        if ((min && *value < *min) || (max && *value > *max)) {
          return fmt::format("{} is out of range: use {}", input, range);
        }
        return {};
      },
      range.empty() ? "finite" : "in " + range);
}

// Checks that an option naming a file names one: CLI11 takes --genes '' as
// given, and a command would read the empty path as the option left out (or
// as a file of its own choosing). Use with ->check() on every option that
// names a file.
inline CLI::Validator file_path() {
  return CLI::Validator(
      [](const std::string& input) -> std::string {
        return input.empty() ? "the path is empty: name a file" : "";
      },
      "FILE");
}

// Checks that an option's value is one of E's names.
template <NamedEnum E>
CLI::IsMember one_of() {
  const std::vector<std::string_view> names = enum_name_list<E>();
  return CLI::IsMember(std::vector<std::string>(names.begin(), names.end()));
}

// A whole-number option that sets job key `key`: its range is the key's
// (from the whole number above min when the range is open there).
inline CLI::Validator whole_number(const JobKey& key) {
  return whole_number(static_cast<std::int64_t>(key.min) + (key.min_exclusive ? 1 : 0),
                      static_cast<std::int64_t>(key.max));
}

// Checks a generation number of a run: 0 to the most a job runs.
inline CLI::Validator generation_number() { return whole_number(0, kMaxGenerations); }

// --db FILE (default deburr.db).
inline void add_db_option(CLI::App* cmd, std::string& db,
                          const std::string& help = "Results database") {
  cmd->add_option("--db", db, help)->capture_default_str()->check(file_path());
}

// --threads N: 0 for OpenMP's default.
inline void add_threads_option(CLI::App* cmd, int& threads) {
  cmd->add_option("--threads", threads,
                  "Worker threads, per rank under MPI (0: OMP_NUM_THREADS, else one per core the "
                  "process may use)")
      ->transform(whole_number(job_key("", "threads")));
}

// --backend NAME: auto, threads or mpi, kept as text and checked here;
// `default_text` says what applies without it.
inline void add_backend_option(CLI::App* cmd, std::optional<std::string>& backend,
                               const std::string& default_text = "auto") {
  cmd->add_option("--backend", backend,
                  "Where evaluations run: auto (MPI under mpirun/srun with more than one rank, "
                  "else threads), threads, or mpi (on a world of one rank: threads, with a "
                  "warning); results do not depend on it (default: " +
                      default_text + ")")
      ->check(one_of<Backend>());
}

// The backend --backend names (automatic without it).
inline Backend backend_option(const std::optional<std::string>& backend) {
  return backend ? *parse_enum<Backend>(*backend) : Backend::automatic;
}

// --optimizer NAME: es or cmaes, over the job file's `optimizer`.
inline void add_optimizer_option(CLI::App* cmd, std::optional<OptimizerKind>& optimizer) {
  cmd->add_option_function<std::string>(
         "--optimizer",
         [&optimizer](const std::string& name) { optimizer = parse_enum<OptimizerKind>(name); },
         "es (the paper's evolution strategy, [es] in a job file) or cmaes (CMA-ES, "
         "[cmaes]) (default: the job's, es)")
      ->check(one_of<OptimizerKind>());
}

// --heartbeat S and --lease-timeout S: how a process holds the lease on the
// run it trains (storage/lease.hpp; LeaseTerms::validate checks the pair).
inline void add_lease_options(CLI::App* cmd, LeaseTerms& terms) {
  cmd->add_option("--heartbeat", terms.heartbeat_seconds,
                  "Seconds between renewals of the lease on the run being trained")
      ->capture_default_str()
      ->check(finite_number(kMinLeaseSeconds, kMaxLeaseSeconds));
  cmd->add_option("--lease-timeout", terms.timeout_seconds,
                  "Seconds a renewal holds: a process silent this long (killed, paused, cut off) "
                  "loses the run, which another process may then take over")
      ->capture_default_str()
      ->check(finite_number(kMinLeaseSeconds, kMaxLeaseSeconds));
}

// --commit-interval S: how long the writer gathers generations before it
// commits them together (storage/run_recorder.hpp).
inline void add_commit_interval_option(CLI::App* cmd, double& seconds) {
  cmd->add_option("--commit-interval", seconds,
                  "Seconds the writer gathers generations into one commit (0: commit each as "
                  "soon as the writer is free); a kill -9 loses at most about this much "
                  "training, SIGINT/SIGTERM nothing (docs/SCHEMA.md)")
      ->capture_default_str()
      ->check(finite_number(0.0, kMaxCommitInterval));
}

}  // namespace deburr::cli
