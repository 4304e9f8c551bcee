#include "run_store.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

namespace deburr {

namespace {

// The columns of a run that stops: its lease released, its end time set to
// the parameter `now`.
std::string ended_columns(std::string_view now) {
  return fmt::format(
      "owner = NULL, lease_expires = NULL, heartbeat_at = NULL, updated_at = {0}, ended_at = {0}",
      now);
}

// The gene columns g1 .. g34 of the individuals table, comma separated.
std::string gene_columns() {
  std::string columns;
  for (int g = 1; g <= kGeneCount; ++g) columns += (g > 1 ? ", g" : "g") + std::to_string(g);
  return columns;
}

constexpr std::string_view kResultColumns =
    "score, score1, score2, position_part, force_part, time_term, count, fail_reason, "
    "max_abs_f1, max_abs_f2, max_gouge, max_burr_left, q, removed_frac";
constexpr int kResultColumnCount = 14;

// An individual's standing against the constraints (schema 10): feasible,
// the violation and each bound's worst miss.
constexpr std::array<std::string_view, 6> kViolationColumns = {
    "feasible", "violation", "burr_left_miss", "gouge_miss", "max_force_miss", "removed_miss"};
constexpr int kViolationColumnCount = static_cast<int>(kViolationColumns.size());

// The bounds' worst misses of a Violation, in kViolationColumns' order.
constexpr std::optional<double> Violation::*kMisses[] = {
    &Violation::burr_left, &Violation::gouge, &Violation::max_force, &Violation::removed};

// The kViolationColumns comma separated, each as `column_text` gives it.
template <class ColumnText>
std::string violation_columns(ColumnText column_text) {
  std::string columns;
  for (std::string_view column : kViolationColumns) {
    columns += (columns.empty() ? "" : ", ") + column_text(std::string(column));
  }
  return columns;
}

// The individual's kViolationColumns as a file of schema `version` gives
// them: NULL before schema 10, and removed_miss before 11.
std::string violation_select(int version) {
  return violation_columns([&](const std::string& column) {
    const int since = column == "removed_miss" ? 11 : 10;
    return version >= since ? "i." + column : std::string("NULL");
  });
}

// Reads the kViolationColumns starting at column `first`: none when the
// violation is NULL.
std::optional<Violation> read_violation(const Statement& row, int first) {
  if (row.column_is_null(first + 1)) return std::nullopt;
  Violation v;
  v.total = row.column_double(first + 1);
  for (int k = 0; k < static_cast<int>(std::size(kMisses)); ++k) {
    if (!row.column_is_null(first + 2 + k)) v.*kMisses[k] = row.column_double(first + 2 + k);
  }
  return v;
}

// Rows per insert statement of a generation's rows. Preparing a statement
// costs about as much per row as running two rows through it, and running
// one costs no less per row beyond 8 rows: at 16, the few statements a run
// prepares (of 16, 8, 4, 2 and 1 rows per table) cost little beside its rows.
constexpr int kRowsPerInsert = 16;

// The kResultColumns as a file of schema `version` can give them: before
// version 3 every run was a paper run (q = 1 for a pass, 0 for a failure)
// and removed_frac was not kept.
std::string result_select(int version) {
  if (version >= 3) return std::string(kResultColumns);
  const std::string_view stored = kResultColumns.substr(0, kResultColumns.find(", q,"));
  return std::string(stored) + ", CASE WHEN fail_reason = 'none' THEN 1.0 ELSE 0.0 END, NULL";
}

// Reads the kResultColumns starting at column `first`; an unknown
// removed_frac reads as NaN.
EvaluationResult read_result(const Statement& row, int first) {
  EvaluationResult r;
  r.score = row.column_double(first);
  r.score1 = row.column_double(first + 1);
  r.score2 = row.column_double(first + 2);
  r.position_part = row.column_double(first + 3);
  r.force_part = row.column_double(first + 4);
  r.time_term = row.column_double(first + 5);
  r.count = static_cast<int>(row.column_int(first + 6));
  r.fail_reason = parse_enum<FailReason>(row.column_text(first + 7)).value_or(FailReason::none);
  r.max_abs_f1 = row.column_double(first + 8);
  r.max_abs_f2 = row.column_double(first + 9);
  r.max_gouge = row.column_double(first + 10);
  r.max_burr_left = row.column_double(first + 11);
  r.q = row.column_double(first + 12);
  r.removed_frac = row.column_is_null(first + 13) ? std::nan("") : row.column_double(first + 13);
  return r;
}

// The columns of a generation's best scores (schema 8 on), and the figures
// of a CaseScoreSummary they hold, in the same order.
constexpr std::string_view kBestScoreColumns = "best_mean_score, best_min_score, best_cvar_score";
constexpr std::array kBestScoreFigures = {&CaseScoreSummary::mean, &CaseScoreSummary::min,
                                          &CaseScoreSummary::cvar};

// The columns of generations g, then its best individual's burr removed
// (mean over cases; NULL in a file of schema < 3) and max burr left (max over
// cases), looked up by primary key, then from column kFirstBestScore its
// kBestScoreColumns (NULL in a file of schema < 8): kGenerationColumns in all.
std::string generation_select(int version) {
  const std::string best_results =
      " FROM results r WHERE r.run_id = g.run_id AND r.gen = g.gen AND r.idx = g.best_index)";
  return "g.gen, g.best, g.mean, g.stddev, g.best_index, g.evaluated, g.evaluations, "
         "g.wall_seconds, g.store_seconds, " +
         (version >= 3 ? "(SELECT avg(r.removed_frac)" + best_results : std::string("NULL")) +
         ", (SELECT max(r.max_burr_left)" + best_results + ", " +
         (version >= 8 ? std::string(kBestScoreColumns) : std::string("NULL, NULL, NULL")) +
         (version >= 9 ? ", g.validation_best, g.validation_best_index" : ", NULL, NULL");
}
constexpr int kFirstBestScore = 11;
constexpr int kValidationBest = kFirstBestScore + static_cast<int>(kBestScoreFigures.size());
constexpr int kGenerationColumns = kValidationBest + 2;

// Reads the columns of generation_select().
GenerationSummary read_generation(const Statement& row) {
  GenerationSummary g;
  g.gen = static_cast<int>(row.column_int(0));
  g.best = row.column_double(1);
  g.mean = row.column_double(2);
  g.stddev = row.column_double(3);
  g.best_index = static_cast<int>(row.column_int(4));
  g.evaluated = static_cast<int>(row.column_int(5));
  g.evaluations = static_cast<long>(row.column_int(6));
  g.wall_seconds = row.column_double(7);
  if (!row.column_is_null(8)) g.store_seconds = row.column_double(8);
  g.best_removed_frac = row.column_is_null(9) ? std::nan("") : row.column_double(9);
  g.best_max_burr_left = row.column_double(10);
  if (!row.column_is_null(kFirstBestScore)) {
    CaseScoreSummary& scores = g.best_scores.emplace();
    int column = kFirstBestScore;
    for (double CaseScoreSummary::*figure : kBestScoreFigures) {
      scores.*figure = row.column_double(column++);
    }
  }
  if (!row.column_is_null(kValidationBest)) {
    g.validation_best = row.column_double(kValidationBest);
    g.validation_best_index = static_cast<int>(row.column_int(kValidationBest + 1));
  }
  return g;
}

// Appends the kResultColumns of `r` to the current row of `rows`.
void add_result(BatchInsert& rows, const EvaluationResult& r) {
  rows.add(r.score).add(r.score1).add(r.score2);
  rows.add(r.position_part).add(r.force_part).add(r.time_term);
  rows.add(r.count).add(enum_name(r.fail_reason));
  rows.add(r.max_abs_f1).add(r.max_abs_f2).add(r.max_gouge).add(r.max_burr_left);
  rows.add(r.q).add(r.removed_frac);
}

constexpr std::string_view kRunColumns =
    "r.id, r.name, r.optimizer, r.status, coalesce(r.stop_reason, ''), r.program_version, "
    "r.started_at, r.updated_at, coalesce(r.ended_at, ''), r.job_given, r.job_resolved, "
    "r.case_names, r.seed, r.threads, "
    "(SELECT count(*) FROM generations g WHERE g.run_id = r.id), "
    "(SELECT max(best) FROM generations g WHERE g.run_id = r.id), "
    "(SELECT coalesce(max(evaluations), 0) FROM generations g WHERE g.run_id = r.id)";

// The kRunColumns, the objective (every run of a file of schema < 3 is a
// paper run), the burr removed (mean over cases; unknown before schema 3)
// and max burr left (max over cases) of the run's best individual (the first
// best of the generation with the highest best), and the lease: its owner
// and the seconds until it expires and since its heartbeat, from ?1, the
// time now (none before schema 5).
std::string run_select(int version) {
  const std::string of_best =
      " FROM results x WHERE x.run_id = r.id AND (x.gen, x.idx) = (SELECT g.gen, g.best_index "
      "FROM generations g WHERE g.run_id = r.id ORDER BY g.best DESC, g.gen LIMIT 1))";
  return std::string(kRunColumns) + (version >= 3 ? ", r.objective" : ", 'paper'") +
         (version >= 3 ? ", (SELECT avg(x.removed_frac)" + of_best : std::string(", NULL")) +
         ", (SELECT max(x.max_burr_left)" + of_best +
         (version >= 5 ? std::string(", r.owner, r.lease_expires - ?1, ?1 - r.heartbeat_at")
                       : std::string(", NULL, NULL, NULL"));
}

// Every row of `select`, each as `read` makes it.
template <typename Read>
auto all_rows(Statement& select, const Read& read) {
  std::vector<decltype(read(select))> rows;
  while (select.step()) rows.push_back(read(select));
  return rows;
}

}  // namespace

std::int64_t RunStore::create_run(const NewRun& run, const Lease& lease) {
  std::int64_t id = 0;
  db_.transaction([&] {
    const Clock::TimePoint now = clock_.now();
    Statement insert = db_.prepare(
        "INSERT INTO runs (name, optimizer, seed, job_given, job_resolved, case_names, status, "
        "program_version, threads, owner, objective, started_at, updated_at, "
        "lease_expires, heartbeat_at) "
        "VALUES (?, ?, ?, ?, ?, ?, 'running', ?, ?, ?, ?, ?11, ?11, ?12, ?13) RETURNING id");
    insert.bind(1, run.name)
        .bind(2, run.optimizer)
        .bind(3, static_cast<std::int64_t>(run.seed))
        .bind(4, run.job_given)
        .bind(5, run.job_resolved)
        .bind(6, nlohmann::json(run.case_names).dump())
        .bind(7, run.program_version)
        .bind(8, run.threads)
        .bind(9, lease.owner)
        .bind(10, run.objective)
        .bind(11, stored_time(now))
        .bind(12, epoch_seconds(now) + lease.terms.timeout_seconds)
        .bind(13, epoch_seconds(now));
    insert.step();
    id = insert.column_int(0);
    insert.step();
    // SQLite reuses the id of a deleted last run; a delete made with foreign
    // keys off (the sqlite3 shell's default) leaves that run's rows behind,
    // and the new run would take them for its own.
    Statement orphans = db_.prepare(
        "SELECT (SELECT count(*) FROM generations WHERE run_id = ?1) + "
        "(SELECT count(*) FROM refinements WHERE run_id = ?1) + "
        "(SELECT count(*) FROM sessions WHERE run_id = ?1)");
    orphans.bind(1, id);
    if (orphans.step() && orphans.column_int(0) > 0) {
      throw StorageError(
          "results database '" + db_.path() + "' still holds rows of a deleted run " +
          std::to_string(id) + ": remove them with sqlite3 '" + db_.path() +
          "' 'PRAGMA foreign_keys = ON; DELETE FROM generations WHERE run_id = " +
          std::to_string(id) + "; DELETE FROM refinements WHERE run_id = " + std::to_string(id) +
          "; DELETE FROM sessions WHERE run_id = " + std::to_string(id) + "'");
    }
  });
  return id;
}

void RunStore::claim(std::int64_t run, std::optional<int> threads, const Lease& lease,
                     const std::function<void(const RunInfo&)>& check) {
  db_.transaction([&] {
    const RunInfo info = find_run(std::to_string(run));
    if (info.lease_held() && info.lease_owner != lease.owner) {
      throw InputError(fmt::format(
          "run {} is being trained by {} (its last heartbeat {:.0f} s ago; the lease expires in "
          "{:.0f} s unless renewed)",
          run, info.lease_owner, info.heartbeat_age.value_or(0), *info.lease_left));
    }
    check(info);
    const Clock::TimePoint now = clock_.now();
    db_.prepare(
           "UPDATE runs SET status = 'running', stop_reason = NULL, ended_at = NULL, "
           "threads = ?, owner = ?, lease_expires = ?, heartbeat_at = ?, updated_at = ? "
           "WHERE id = ?")
        .bind(1, threads.value_or(info.threads))
        .bind(2, lease.owner)
        .bind(3, epoch_seconds(now) + lease.terms.timeout_seconds)
        .bind(4, epoch_seconds(now))
        .bind(5, stored_time(now))
        .bind(6, run)
        .run();
  });
}

RunStore::Renewal RunStore::renew(std::int64_t run, const Lease& lease) {
  Renewal renewal;
  db_.transaction([&] {
    const double now = epoch_seconds(clock_.now());
    Statement update = db_.prepare(
        "UPDATE runs SET lease_expires = ?1, heartbeat_at = ?2 "
        "WHERE id = ?3 AND owner = ?4 AND status = 'running' AND lease_expires > ?2 "
        "RETURNING (SELECT coalesce(max(cancel_requested), 0) FROM jobs "
        "WHERE run_id = runs.id AND state = 'running')");
    update.bind(1, now + lease.terms.timeout_seconds)
        .bind(2, now)
        .bind(3, run)
        .bind(4, lease.owner);
    if (update.step()) renewal = {true, update.column_int(0) != 0};
    while (update.step()) {
    }
  });
  return renewal;
}

void RunStore::check_held(std::int64_t run, const Lease& lease) {
  Statement& held = cached(check_held_,
                           "SELECT count(*) FROM runs WHERE id = ? AND owner = ? AND "
                           "status = 'running' AND lease_expires > ?");
  held.bind(1, run).bind(2, lease.owner).bind(3, epoch_seconds(clock_.now()));
  held.step();
  const bool holds = held.column_int(0) > 0;
  held.reset();
  if (!holds) {
    throw LeaseLost(fmt::format(
        "run {} in '{}': this process lost its lease on the run (it was not renewed within {} s: "
        "the process was paused or cut off), and another process may be training it now, so "
        "this one stops and writes nothing more",
        run, db_.path(), lease.terms.timeout_seconds));
  }
}

void RunStore::set_status(std::int64_t run, RunStatus status, std::string_view stop_reason,
                          const Lease& lease) {
  db_.transaction([&] {
    check_held(run, lease);
    Statement update = db_.prepare(
        "UPDATE runs SET status = ?1, stop_reason = ?2, " +
        (status == RunStatus::running ? std::string("updated_at = ?3") : ended_columns("?3")) +
        " WHERE id = ?4");
    update.bind(1, enum_name(status));
    if (stop_reason.empty()) {
      update.bind(2, std::nullopt);
    } else {
      update.bind(2, stop_reason);
    }
    update.bind(3, stored_time(clock_.now())).bind(4, run).run();
  });
}

void RunStore::add_session(std::int64_t run, const RunSession& session, const Lease& lease) {
  db_.transaction([&] {
    check_held(run, lease);
    db_.prepare(
           "INSERT INTO sessions (run_id, first_gen, backend, ranks, threads, started_at) "
           "VALUES (?, ?, ?, ?, ?, ?)")
        .bind(1, run)
        .bind(2, session.first_gen)
        .bind(3, session.backend)
        .bind(4, session.ranks)
        .bind(5, session.threads)
        .bind(6, stored_time(clock_.now()))
        .run();
  });
}

void RunStore::stop_abandoned(std::int64_t run, std::string_view stop_reason) {
  db_.transaction([&] {
    const Clock::TimePoint now = clock_.now();
    db_.prepare("UPDATE runs SET status = 'interrupted', stop_reason = ?1, " + ended_columns("?3") +
                " WHERE id = ?2 AND status = 'running' AND "
                "(lease_expires IS NULL OR lease_expires <= ?4)")
        .bind(1, stop_reason)
        .bind(2, run)
        .bind(3, stored_time(now))
        .bind(4, epoch_seconds(now))
        .run();
  });
}

Statement& RunStore::cached(std::optional<Statement>& slot, std::string_view sql) {
  if (!slot) slot.emplace(db_.prepare(sql));
  return *slot;
}

void RunStore::write_generations(std::int64_t run, std::span<const StoredGeneration> generations,
                                 const std::optional<CommitTime>& previous, const Lease& lease) {
  db_.transaction([&] {
    check_held(run, lease);
    if (previous) update_store_seconds(run, *previous);
    // Parents before their children, which refer to them: every generation,
    // then every individual, then every result, each batch flushed before
    // the next begins (a full batch is inserted as soon as it fills).
    const std::string committed_at = stored_time(clock_.now());
    std::vector<std::string> states;
    states.reserve(generations.size());
    BatchInsert& generation_rows = generations_batch();
    for (const StoredGeneration& g : generations) {
      states.push_back(g.optimizer_state.dump());
      generation_rows.add(run).add(g.gen).add(g.best).add(g.mean);
      generation_rows.add(g.stddev).add(g.best_index).add(g.evaluated);
      generation_rows.add(static_cast<std::int64_t>(g.evaluations)).add(g.wall_seconds);
      generation_rows.add(std::string_view(states.back())).add(std::string_view(committed_at));
      for (double CaseScoreSummary::*figure : kBestScoreFigures) {
        generation_rows.add(g.best_scores ? std::optional((*g.best_scores).*figure) : std::nullopt);
      }
      const HeldOutScore* validation_best_of = validation_best(g.validation);
      generation_rows.add(validation_best_of ? std::optional(validation_best_of->fitness)
                                             : std::nullopt);
      generation_rows.add(validation_best_of ? std::optional(validation_best_of->index)
                                             : std::nullopt);
      generation_rows.end_row();
    }
    generation_rows.flush();
    BatchInsert& individuals = individuals_batch();
    for (const StoredGeneration& g : generations) {
      for (std::size_t i = 0; i < g.individuals.size(); ++i) {
        const StoredIndividual& individual = g.individuals[i];
        individuals.add(run).add(g.gen).add(static_cast<int>(i)).add(individual.fitness);
        individuals.add(individual.carried_from);
        for (double gene : individual.genes) individuals.add(gene);
        const std::optional<Violation>& v = individual.violation;
        individuals.add(v ? std::optional<int>(v->feasible() ? 1 : 0) : std::nullopt);
        individuals.add(v ? std::optional(v->total) : std::nullopt);
        for (std::optional<double> Violation::*miss : kMisses) {
          individuals.add(v ? (*v).*miss : std::nullopt);
        }
        individuals.end_row();
      }
    }
    individuals.flush();
    BatchInsert& results = results_batch();
    for (const StoredGeneration& g : generations) {
      for (std::size_t i = 0; i < g.individuals.size(); ++i) {
        const std::vector<EvaluationResult>& of_individual = g.individuals[i].results;
        for (std::size_t c = 0; c < of_individual.size(); ++c) {
          results.add(run).add(g.gen).add(static_cast<int>(i));
          results.add(static_cast<int>(c));
          add_result(results, of_individual[c]);
          results.end_row();
        }
      }
    }
    results.flush();
    for (const StoredGeneration& g : generations) {
      for (const HeldOutScore& score : g.validation) {
        add_held_out(run, HeldOutSet::validation, g.gen, score);
      }
    }
    held_out_batch().flush();
  });
}

void RunStore::add_held_out(std::int64_t run, HeldOutSet set, int gen, const HeldOutScore& score) {
  BatchInsert& rows = held_out_batch();
  for (std::size_t c = 0; c < score.results.size(); ++c) {
    rows.add(run).add(enum_name(set)).add(gen).add(score.index).add(static_cast<int>(c));
    rows.add(score.fitness);
    add_result(rows, score.results[c]);
    rows.end_row();
  }
}

BatchInsert& RunStore::held_out_batch() {
  if (!held_out_batch_) {
    held_out_batch_.emplace(db_,
                            "held_out_results (run_id, held_out_set, gen, idx, case_index, "
                            "fitness, " +
                                std::string(kResultColumns) + ")",
                            6 + kResultColumnCount, kRowsPerInsert);
  }
  return *held_out_batch_;
}

std::vector<HeldOutScore> RunStore::held_out_scores(std::int64_t run, HeldOutSet set,
                                                    std::optional<int> gen) {
  if (version() < 9) return {};
  Statement select = db_.prepare(
      "SELECT gen, idx, fitness, " + std::string(kResultColumns) +
      " FROM held_out_results WHERE run_id = ? AND held_out_set = ? AND (? IS NULL OR gen = ?)"
      " ORDER BY gen, idx, case_index");
  select.bind(1, run).bind(2, enum_name(set));
  if (gen) {
    select.bind(3, *gen).bind(4, *gen);
  } else {
    select.bind(3, std::nullopt).bind(4, std::nullopt);
  }
  std::vector<HeldOutScore> all;
  while (select.step()) {
    const int idx = static_cast<int>(select.column_int(1));
    if (all.empty() || all.back().index != idx) {
      all.push_back({idx, select.column_double(2), {}});
    }
    all.back().results.push_back(read_result(select, 3));
  }
  return all;
}

bool RunStore::has_validation(std::int64_t run) {
  Statement select = db_.prepare(
      "SELECT EXISTS (SELECT 1 FROM generations WHERE run_id = ? AND validation_best IS NOT NULL)");
  select.bind(1, run);
  return select.step() && select.column_int(0) != 0;
}

std::vector<HeldOutScore> RunStore::validation_scores(std::int64_t run, int gen) {
  return held_out_scores(run, HeldOutSet::validation, gen);
}

std::optional<StoredHeldOut> RunStore::test_scores(std::int64_t run) {
  if (version() < 9) return std::nullopt;
  Statement select = db_.prepare(
      "SELECT gen FROM held_out_results WHERE run_id = ? AND held_out_set = 'test' "
      "LIMIT 1");
  select.bind(1, run);
  if (!select.step()) return std::nullopt;
  const int gen = static_cast<int>(select.column_int(0));
  std::vector<HeldOutScore> scores = held_out_scores(run, HeldOutSet::test, gen);
  return StoredHeldOut{gen, std::move(scores.at(0))};
}

void RunStore::store_test(std::int64_t run, const StoredHeldOut& test, const Lease* lease) {
  db_.transaction([&] {
    if (lease) check_held(run, *lease);
    db_.prepare("DELETE FROM held_out_results WHERE run_id = ? AND held_out_set = 'test'")
        .bind(1, run)
        .run();
    add_held_out(run, HeldOutSet::test, test.gen, test.score);
    held_out_batch().flush();
  });
}

BatchInsert& RunStore::generations_batch() {
  if (!generations_batch_) {
    generations_batch_.emplace(db_,
                               "generations (run_id, gen, best, mean, stddev, best_index, "
                               "evaluated, evaluations, wall_seconds, optimizer_state, "
                               "committed_at, " +
                                   std::string(kBestScoreColumns) +
                                   ", validation_best, validation_best_index)",
                               13 + static_cast<int>(kBestScoreFigures.size()), kRowsPerInsert);
  }
  return *generations_batch_;
}

BatchInsert& RunStore::individuals_batch() {
  if (!individuals_batch_) {
    individuals_batch_.emplace(
        db_,
        "individuals (run_id, gen, idx, fitness, carried_from, " + gene_columns() + ", " +
            violation_columns([](const std::string& column) { return column; }) + ")",
        5 + kGeneCount + kViolationColumnCount, kRowsPerInsert);
  }
  return *individuals_batch_;
}

BatchInsert& RunStore::results_batch() {
  if (!results_batch_) {
    results_batch_.emplace(
        db_, "results (run_id, gen, idx, case_index, " + std::string(kResultColumns) + ")",
        4 + kResultColumnCount, kRowsPerInsert);
  }
  return *results_batch_;
}

void RunStore::update_store_seconds(std::int64_t run, const CommitTime& time) {
  cached(update_store_seconds_,
         "UPDATE generations SET store_seconds = ? WHERE run_id = ? AND gen BETWEEN ? AND ?")
      .bind(1, time.seconds / (time.last - time.first + 1))
      .bind(2, run)
      .bind(3, time.first)
      .bind(4, time.last)
      .run();
}

void RunStore::set_store_seconds(std::int64_t run, const CommitTime& time, const Lease& lease) {
  db_.transaction([&] {
    check_held(run, lease);
    update_store_seconds(run, time);
  });
}

RunInfo RunStore::read_run(Statement& row) {
  RunInfo info;
  info.id = row.column_int(0);
  info.name = row.column_text(1);
  info.optimizer = row.column_text(2);
  info.status = row.column_enum<RunStatus>(3);
  info.stop_reason = row.column_text(4);
  info.program_version = row.column_text(5);
  info.started_at = row.column_text(6);
  info.updated_at = row.column_text(7);
  info.ended_at = row.column_text(8);
  info.job_given = row.column_text(9);
  info.job_resolved = row.column_text(10);
  const nlohmann::json names = nlohmann::json::parse(row.column_text(11), nullptr, false);
  const bool all_names =
      names.is_array() && !names.empty() &&
      std::all_of(names.begin(), names.end(), [](const auto& n) { return n.is_string(); });
  if (!all_names) {
    throw StorageError("results database '" + db_.path() + "' is damaged: run " +
                       std::to_string(info.id) + "'s case_names is not a list of case names");
  }
  info.case_names = names.get<std::vector<std::string>>();
  info.seed = static_cast<std::uint64_t>(row.column_int(12));
  info.threads = static_cast<int>(row.column_int(13));
  info.generations = static_cast<int>(row.column_int(14));
  if (!row.column_is_null(15)) info.best = row.column_double(15);
  info.evaluations = static_cast<long>(row.column_int(16));
  info.objective = row.column_text(17);
  if (!row.column_is_null(19)) {
    info.best_removed_frac = row.column_is_null(18) ? std::nan("") : row.column_double(18);
    info.best_max_burr_left = row.column_double(19);
  }
  if (!row.column_is_null(20)) info.lease_owner = row.column_text(20);
  if (!row.column_is_null(21)) info.lease_left = row.column_double(21);
  if (!row.column_is_null(22)) info.heartbeat_age = row.column_double(22);
  if (version() >= 6) info.sessions = sessions_of(info.id);
  return info;
}

std::vector<RunSession> RunStore::sessions_of(std::int64_t run) {
  Statement select = db_.prepare(
      "SELECT first_gen, backend, ranks, threads, started_at FROM sessions WHERE run_id = ? "
      "ORDER BY id");
  select.bind(1, run);
  return all_rows(select, [](const Statement& row) {
    return RunSession{static_cast<int>(row.column_int(0)), row.column_text(1),
                      static_cast<int>(row.column_int(2)), static_cast<int>(row.column_int(3)),
                      row.column_text(4)};
  });
}

Statement RunStore::select_runs(std::string_view where) {
  const int schema = version();
  Statement select =
      db_.prepare("SELECT " + run_select(schema) + " FROM runs r " + std::string(where));
  if (schema >= 5) select.bind(1, epoch_seconds(clock_.now()));
  return select;
}

std::vector<RunInfo> RunStore::runs() {
  Statement select = select_runs("ORDER BY r.id");
  std::vector<RunInfo> all;
  while (select.step()) all.push_back(read_run(select));
  return all;
}

RunInfo RunStore::find_run(const std::string& id_or_name) {
  const bool numeric = !id_or_name.empty() &&
                       std::all_of(id_or_name.begin(), id_or_name.end(), ::isdigit) &&
                       id_or_name.size() < 19;
  Statement select =
      select_runs("WHERE r.id = ?2 OR r.name = ?3 ORDER BY (r.id = ?2) DESC, r.id DESC LIMIT 1");
  const std::int64_t id = numeric ? std::stoll(id_or_name) : -1;
  select.bind(2, id).bind(3, id_or_name);
  if (!select.step()) {
    throw InputError("no run '" + id_or_name + "' in '" + db_.path() +
                     "': 'deburr runs' lists the runs");
  }
  return read_run(select);
}

std::vector<GenerationSummary> RunStore::generations(std::int64_t run) {
  Statement select = db_.prepare("SELECT " + generation_select(version()) +
                                 " FROM generations g WHERE g.run_id = ? ORDER BY g.gen");
  select.bind(1, run);
  std::vector<GenerationSummary> all;
  while (select.step()) all.push_back(read_generation(select));
  return all;
}

std::vector<StoredIndividual> RunStore::individuals(std::int64_t run, std::optional<int> gen,
                                                    int case_count) {
  Statement select = db_.prepare(
      "SELECT i.gen, i.idx, i.fitness, i.carried_from, r.case_index, " + result_select(version()) +
      ", " + gene_columns() + ", " + violation_select(version()) +
      " FROM individuals i JOIN results r USING (run_id, gen, idx)"
      " WHERE i.run_id = ? AND (? IS NULL OR i.gen = ?) ORDER BY i.gen, i.idx, r.case_index");
  select.bind(1, run);
  if (gen) {
    select.bind(2, *gen).bind(3, *gen);
  } else {
    select.bind(2, std::nullopt).bind(3, std::nullopt);
  }
  std::vector<StoredIndividual> all;
  while (select.step()) {
    const int generation = static_cast<int>(select.column_int(0));
    const int idx = static_cast<int>(select.column_int(1));
    if (all.empty() || all.back().gen != generation || all.back().idx != idx) {
      StoredIndividual ind;
      ind.gen = generation;
      ind.idx = idx;
      ind.fitness = select.column_double(2);
      if (!select.column_is_null(3)) ind.carried_from = static_cast<int>(select.column_int(3));
      for (int g = 0; g < kGeneCount; ++g) {
        ind.genes[g] = select.column_double(5 + kResultColumnCount + g);
      }
      ind.violation = read_violation(select, 5 + kResultColumnCount + kGeneCount);
      ind.results.reserve(case_count);
      all.push_back(std::move(ind));
    }
    all.back().results.push_back(read_result(select, 5));
  }
  return all;
}

std::optional<StoredIndividual> RunStore::best_individual(std::int64_t run, int case_count) {
  // A generation's validation best is the first of its best there.
  Statement select = db_.prepare(
      version() >= 9 && has_validation(run)
          ? "SELECT gen, validation_best_index FROM generations WHERE run_id = ? AND "
            "validation_best IS NOT NULL ORDER BY validation_best DESC, gen LIMIT 1"
          : "SELECT gen, idx FROM individuals WHERE run_id = ? ORDER BY fitness DESC, gen, idx "
            "LIMIT 1");
  select.bind(1, run);
  if (!select.step()) return std::nullopt;
  const int gen = static_cast<int>(select.column_int(0));
  const int idx = static_cast<int>(select.column_int(1));
  for (StoredIndividual& ind : individuals(run, gen, case_count)) {
    if (ind.idx == idx) return ind;
  }
  return std::nullopt;
}

std::int64_t RunStore::create_refinement(const NewRefinement& r) {
  std::int64_t id = 0;
  db_.transaction([&] {
    Statement insert = db_.prepare(
        "INSERT INTO refinements (run_id, algorithm, start, start_genes, max_evals, step, seed, "
        "status, started_at) VALUES (?, ?, ?, ?, ?, ?, ?, 'running', ?) RETURNING id");
    insert.bind(1, r.run).bind(2, r.algorithm).bind(3, r.start);
    insert.bind(4, nlohmann::json(r.start_genes).dump()).bind(5, r.max_evals);
    insert.bind(6, r.step).bind(7, static_cast<std::int64_t>(r.seed));
    insert.bind(8, stored_time(clock_.now()));
    insert.step();
    id = insert.column_int(0);
    insert.step();
  });
  return id;
}

void RunStore::add_refinement_points(std::int64_t refinement,
                                     std::span<const RefinementPoint> points) {
  db_.transaction([&] {
    BatchInsert insert(
        db_, "refinement_evaluations (refinement_id, evaluation, fitness, best_so_far)", 4, 200);
    for (const RefinementPoint& p : points) {
      insert.add(refinement).add(p.evaluation).add(p.fitness).add(p.best_so_far);
      insert.end_row();
    }
    insert.flush();
    db_.prepare("UPDATE refinements SET evaluations = ?, best_fitness = ? WHERE id = ?")
        .bind(1, points.empty() ? 0 : points.back().evaluation)
        .bind(2, points.empty() ? 0.0 : points.back().best_so_far)
        .bind(3, refinement)
        .run();
  });
}

void RunStore::finish_refinement(std::int64_t refinement, bool failed,
                                 const std::string& return_code,
                                 std::optional<double> start_fitness,
                                 std::optional<double> best_fitness, int evaluations,
                                 const std::optional<Genes>& best) {
  db_.transaction([&] {
    std::string sql =
        "UPDATE refinements SET status = ?, return_code = ?, start_fitness = ?, best_fitness = ?, "
        "evaluations = ?, ended_at = ?";
    for (int g = 1; g <= kGeneCount; ++g) sql += ", g" + std::to_string(g) + " = ?";
    Statement update = db_.prepare(sql + " WHERE id = ?");
    update.bind(1, enum_name(failed ? RunStatus::failed : RunStatus::finished))
        .bind(2, return_code);
    auto bind_optional = [&](int index, std::optional<double> value) {
      if (value) {
        update.bind(index, *value);
      } else {
        update.bind(index, std::nullopt);
      }
    };
    bind_optional(3, start_fitness);
    bind_optional(4, best_fitness);
    update.bind(5, evaluations).bind(6, stored_time(clock_.now()));
    for (int g = 0; g < kGeneCount; ++g) {
      bind_optional(7 + g, best ? std::optional<double>((*best)[g]) : std::nullopt);
    }
    update.bind(7 + kGeneCount, refinement).run();
  });
}

std::vector<RefinementInfo> RunStore::refinements(std::int64_t run) {
  std::vector<RefinementInfo> all;
  if (version() < 2) return all;
  Statement select = db_.prepare(
      "SELECT id, run_id, algorithm, start, status, coalesce(return_code, ''), started_at, "
      "coalesce(ended_at, ''), max_evals, step, seed, start_fitness, best_fitness, evaluations, "
      "start_genes, " +
      gene_columns() + " FROM refinements WHERE run_id = ? ORDER BY id");
  select.bind(1, run);
  while (select.step()) {
    RefinementInfo r;
    r.id = select.column_int(0);
    r.run = select.column_int(1);
    r.algorithm = select.column_text(2);
    r.start = select.column_text(3);
    r.status = select.column_text(4);
    r.return_code = select.column_text(5);
    r.started_at = select.column_text(6);
    r.ended_at = select.column_text(7);
    r.max_evals = static_cast<int>(select.column_int(8));
    r.step = select.column_double(9);
    r.seed = static_cast<std::uint64_t>(select.column_int(10));
    if (!select.column_is_null(11)) r.start_fitness = select.column_double(11);
    if (!select.column_is_null(12)) r.best_fitness = select.column_double(12);
    r.evaluations = static_cast<int>(select.column_int(13));
    const std::vector<double> start =
        nlohmann::json::parse(select.column_text(14)).get<std::vector<double>>();
    std::copy_n(start.begin(), std::min<std::size_t>(start.size(), kGeneCount),
                r.start_genes.begin());
    if (!select.column_is_null(15)) {
      Genes genes{};
      for (int g = 0; g < kGeneCount; ++g) genes[g] = select.column_double(15 + g);
      r.best = genes;
    }
    all.push_back(std::move(r));
  }
  return all;
}

std::vector<RefinementPoint> RunStore::refinement_points(std::int64_t refinement) {
  Statement select = db_.prepare(
      "SELECT evaluation, fitness, best_so_far FROM refinement_evaluations "
      "WHERE refinement_id = ? ORDER BY evaluation");
  select.bind(1, refinement);
  return all_rows(select, [](const Statement& row) {
    return RefinementPoint{static_cast<int>(row.column_int(0)), row.column_double(1),
                           row.column_double(2)};
  });
}

std::optional<StoredIndividual> RunStore::best_of_generation(std::int64_t run, int gen,
                                                             int case_count) {
  std::vector<StoredIndividual> generation = individuals(run, gen, case_count);
  if (generation.empty()) return std::nullopt;
  return *std::max_element(generation.begin(), generation.end(),
                           [](const auto& a, const auto& b) { return a.fitness < b.fitness; });
}

StoredGeneration RunStore::load_generation(std::int64_t run, int gen, int case_count) {
  Statement select =
      db_.prepare("SELECT " + generation_select(version()) +
                  ", g.optimizer_state FROM generations g WHERE g.run_id = ? AND g.gen = ?");
  select.bind(1, run).bind(2, gen);
  if (!select.step()) {
    throw StorageError("run " + std::to_string(run) + " has no generation " + std::to_string(gen));
  }
  const GenerationSummary summary = read_generation(select);
  StoredGeneration stored;
  stored.gen = gen;
  stored.best = summary.best;
  stored.mean = summary.mean;
  stored.stddev = summary.stddev;
  stored.best_index = summary.best_index;
  stored.best_scores = summary.best_scores;
  stored.evaluated = summary.evaluated;
  stored.evaluations = summary.evaluations;
  stored.wall_seconds = summary.wall_seconds;
  stored.validation = validation_scores(run, gen);
  stored.optimizer_state =
      nlohmann::json::parse(select.column_text(kGenerationColumns), nullptr, false);
  if (stored.optimizer_state.is_discarded()) {
    throw StorageError("results database '" + db_.path() + "' is damaged: generation " +
                       std::to_string(gen) + " of run " + std::to_string(run) +
                       " has an optimizer_state that is not JSON");
  }
  stored.individuals = individuals(run, gen, case_count);
  return stored;
}

}  // namespace deburr
