// The schema of a deburr results file, one entry per version: migration N
// takes a file from version N - 1 to N. docs/SCHEMA.md describes every column.
// A new file is made by replaying every one of them, as an older file is
// brought up to date.
#pragma once

#include <array>
#include <string_view>

namespace deburr {

inline constexpr std::array<std::string_view, 11> kMigrations = {
    // Version 1.
    R"sql(
CREATE TABLE runs (
  id              INTEGER PRIMARY KEY,
  name            TEXT    NOT NULL,
  optimizer       TEXT    NOT NULL,
  seed            INTEGER NOT NULL,
  job_given       TEXT    NOT NULL,
  job_resolved    TEXT    NOT NULL,
  case_names      TEXT    NOT NULL,
  status          TEXT    NOT NULL
                  CHECK (status IN ('running', 'interrupted', 'finished', 'failed')),
  stop_reason     TEXT,
  program_version TEXT    NOT NULL,
  threads         INTEGER NOT NULL,
  pid             INTEGER,
  started_at      TEXT    NOT NULL,
  updated_at      TEXT    NOT NULL,
  ended_at        TEXT
);
CREATE TABLE generations (
  run_id          INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  gen             INTEGER NOT NULL,
  best            REAL    NOT NULL,
  mean            REAL    NOT NULL,
  stddev          REAL    NOT NULL,
  best_index      INTEGER NOT NULL,
  evaluated       INTEGER NOT NULL,
  evaluations     INTEGER NOT NULL,
  wall_seconds    REAL    NOT NULL,
  store_seconds   REAL,
  optimizer_state TEXT    NOT NULL,
  committed_at    TEXT    NOT NULL,
  PRIMARY KEY (run_id, gen)
) WITHOUT ROWID;
CREATE TABLE individuals (
  run_id       INTEGER NOT NULL,
  gen          INTEGER NOT NULL,
  idx          INTEGER NOT NULL,
  fitness      REAL    NOT NULL,
  carried_from INTEGER,
  g1 REAL NOT NULL,
  g2 REAL NOT NULL,
  g3 REAL NOT NULL,
  g4 REAL NOT NULL,
  g5 REAL NOT NULL,
  g6 REAL NOT NULL,
  g7 REAL NOT NULL,
  g8 REAL NOT NULL,
  g9 REAL NOT NULL,
  g10 REAL NOT NULL,
  g11 REAL NOT NULL,
  g12 REAL NOT NULL,
  g13 REAL NOT NULL,
  g14 REAL NOT NULL,
  g15 REAL NOT NULL,
  g16 REAL NOT NULL,
  g17 REAL NOT NULL,
  g18 REAL NOT NULL,
  g19 REAL NOT NULL,
  g20 REAL NOT NULL,
  g21 REAL NOT NULL,
  g22 REAL NOT NULL,
  g23 REAL NOT NULL,
  g24 REAL NOT NULL,
  g25 REAL NOT NULL,
  g26 REAL NOT NULL,
  g27 REAL NOT NULL,
  g28 REAL NOT NULL,
  g29 REAL NOT NULL,
  g30 REAL NOT NULL,
  g31 REAL NOT NULL,
  g32 REAL NOT NULL,
  g33 REAL NOT NULL,
  g34 REAL NOT NULL,
  PRIMARY KEY (run_id, gen, idx),
  FOREIGN KEY (run_id, gen) REFERENCES generations (run_id, gen) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE TABLE results (
  run_id        INTEGER NOT NULL,
  gen           INTEGER NOT NULL,
  idx           INTEGER NOT NULL,
  case_index    INTEGER NOT NULL,
  score         REAL    NOT NULL,
  score1        REAL    NOT NULL,
  score2        REAL    NOT NULL,
  position_part REAL    NOT NULL,
  force_part    REAL    NOT NULL,
  time_term     REAL    NOT NULL,
  count         INTEGER NOT NULL,
  fail_reason   TEXT    NOT NULL
                CHECK (fail_reason IN ('none', 'too_slow', 'force_limit', 'unstable')),
  max_abs_f1    REAL    NOT NULL,
  max_abs_f2    REAL    NOT NULL,
  max_gouge     REAL    NOT NULL,
  max_burr_left REAL    NOT NULL,
  PRIMARY KEY (run_id, gen, idx, case_index),
  FOREIGN KEY (run_id, gen, idx) REFERENCES individuals (run_id, gen, idx) ON DELETE CASCADE
) WITHOUT ROWID;
CREATE VIEW generation_best AS
  SELECT i.*
  FROM individuals i JOIN generations g
    ON g.run_id = i.run_id AND g.gen = i.gen AND g.best_index = i.idx;
)sql",
    // Version 2: NLopt refinements of a run's chromosomes, and their
    // best-so-far after every evaluation.
    R"sql(
CREATE TABLE refinements (
  id            INTEGER PRIMARY KEY,
  run_id        INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  algorithm     TEXT    NOT NULL,
  start         TEXT    NOT NULL,
  start_genes   TEXT    NOT NULL,
  max_evals     INTEGER NOT NULL,
  step          REAL    NOT NULL,
  seed          INTEGER NOT NULL,
  status        TEXT    NOT NULL CHECK (status IN ('running', 'finished', 'failed')),
  return_code   TEXT,
  start_fitness REAL,
  best_fitness  REAL,
  evaluations   INTEGER NOT NULL DEFAULT 0,
  started_at    TEXT    NOT NULL,
  ended_at      TEXT,
  g1 REAL,
  g2 REAL,
  g3 REAL,
  g4 REAL,
  g5 REAL,
  g6 REAL,
  g7 REAL,
  g8 REAL,
  g9 REAL,
  g10 REAL,
  g11 REAL,
  g12 REAL,
  g13 REAL,
  g14 REAL,
  g15 REAL,
  g16 REAL,
  g17 REAL,
  g18 REAL,
  g19 REAL,
  g20 REAL,
  g21 REAL,
  g22 REAL,
  g23 REAL,
  g24 REAL,
  g25 REAL,
  g26 REAL,
  g27 REAL,
  g28 REAL,
  g29 REAL,
  g30 REAL,
  g31 REAL,
  g32 REAL,
  g33 REAL,
  g34 REAL
);
CREATE TABLE refinement_evaluations (
  refinement_id INTEGER NOT NULL REFERENCES refinements (id) ON DELETE CASCADE,
  evaluation    INTEGER NOT NULL,
  fitness       REAL    NOT NULL,
  best_so_far   REAL    NOT NULL,
  PRIMARY KEY (refinement_id, evaluation)
) WITHOUT ROWID;
)sql",
    // Version 3: the objective a run is scored by, and each result's q and
    // share of burr removed. Earlier runs were scored by the paper's score
    // (q = 1 for a pass, 0 for a failure); their removed_frac is unknown.
    R"sql(
ALTER TABLE runs ADD COLUMN objective TEXT NOT NULL DEFAULT 'paper'
  CHECK (objective IN ('line', 'paper'));
ALTER TABLE results ADD COLUMN q REAL NOT NULL DEFAULT 1;
ALTER TABLE results ADD COLUMN removed_frac REAL;
UPDATE results SET q = 0 WHERE fail_reason <> 'none';
)sql",
    // Version 4: a running run's owner named beyond its PID, which the system
    // reuses; and the failure reason non_finite, which needs the results
    // table rebuilt, since SQLite cannot change a CHECK in place. Nothing
    // refers to results, so it can be dropped and replaced.
    R"sql(
ALTER TABLE runs ADD COLUMN owner TEXT;
CREATE TABLE results_v4 (
  run_id        INTEGER NOT NULL,
  gen           INTEGER NOT NULL,
  idx           INTEGER NOT NULL,
  case_index    INTEGER NOT NULL,
  score         REAL    NOT NULL,
  score1        REAL    NOT NULL,
  score2        REAL    NOT NULL,
  position_part REAL    NOT NULL,
  force_part    REAL    NOT NULL,
  time_term     REAL    NOT NULL,
  count         INTEGER NOT NULL,
  fail_reason   TEXT    NOT NULL CHECK (fail_reason IN ('none', 'too_slow', 'force_limit',
                                                        'unstable', 'non_finite')),
  max_abs_f1    REAL    NOT NULL,
  max_abs_f2    REAL    NOT NULL,
  max_gouge     REAL    NOT NULL,
  max_burr_left REAL    NOT NULL,
  q             REAL    NOT NULL DEFAULT 1,
  removed_frac  REAL,
  PRIMARY KEY (run_id, gen, idx, case_index),
  FOREIGN KEY (run_id, gen, idx) REFERENCES individuals (run_id, gen, idx) ON DELETE CASCADE
) WITHOUT ROWID;
INSERT INTO results_v4 SELECT * FROM results;
DROP TABLE results;
ALTER TABLE results_v4 RENAME TO results;
)sql",
    // Version 5: leases instead of process checks (a running run's owner is
    // now its lease holder's token, held until lease_expires), and the job
    // queue that batch workers take jobs from. An owner of an earlier schema
    // holds no lease: its run can be taken over at once.
    R"sql(
ALTER TABLE runs ADD COLUMN lease_expires REAL;
ALTER TABLE runs ADD COLUMN heartbeat_at REAL;
CREATE TABLE jobs (
  id               INTEGER PRIMARY KEY,
  name             TEXT    NOT NULL,
  priority         INTEGER NOT NULL DEFAULT 0,
  job_given        TEXT    NOT NULL,
  job_resolved     TEXT    NOT NULL,
  state            TEXT    NOT NULL
                   CHECK (state IN ('queued', 'running', 'finished', 'failed', 'cancelled')),
  reason           TEXT,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  run_id           INTEGER REFERENCES runs (id) ON DELETE SET NULL,
  attempts         INTEGER NOT NULL DEFAULT 0,
  submitted_at     TEXT    NOT NULL,
  started_at       TEXT,
  ended_at         TEXT
);
CREATE INDEX jobs_by_turn ON jobs (state, priority DESC, id);
CREATE INDEX jobs_by_run ON jobs (run_id);
)sql",
    // Version 6: each session of a run (its train, then every resume or
    // worker's turn) with the backend, ranks and threads that evaluated it,
    // since a resumed run may use another count. Earlier sessions were not
    // recorded.
    R"sql(
CREATE TABLE sessions (
  id         INTEGER PRIMARY KEY,
  run_id     INTEGER NOT NULL REFERENCES runs (id) ON DELETE CASCADE,
  first_gen  INTEGER NOT NULL,
  backend    TEXT    NOT NULL CHECK (backend IN ('threads', 'mpi')),
  ranks      INTEGER NOT NULL,
  threads    INTEGER NOT NULL,
  started_at TEXT    NOT NULL
);
CREATE INDEX sessions_by_run ON sessions (run_id);
)sql",
    // Version 7: no process ID of a running run: its lease's owner token
    // names the holder, and nothing read the PID.
    R"sql(
ALTER TABLE runs DROP COLUMN pid;
)sql",
    // Version 8: the case scores of each generation's best individual in
    // three figures, their mean, min and CVaR at the job's cvar_alpha, which
    // its fitness is one of. Unknown (NULL) for generations stored before.
    R"sql(
ALTER TABLE generations ADD COLUMN best_mean_score REAL;
ALTER TABLE generations ADD COLUMN best_min_score REAL;
ALTER TABLE generations ADD COLUMN best_cvar_score REAL;
)sql",
    // Version 9: held-out sets. Each generation's validation best (its
    // fitness there and index; NULL without a validation set and before), and
    // the results on the held-out cases: of each generation's individuals
    // scored on the validation set, and of the run's selected rules on the
    // test set (one row set per run, replaced when scored again). An
    // individual's fitness on the set is on each of its rows.
    R"sql(
ALTER TABLE generations ADD COLUMN validation_best REAL;
ALTER TABLE generations ADD COLUMN validation_best_index INTEGER;
CREATE TABLE held_out_results (
  run_id        INTEGER NOT NULL,
  held_out_set  TEXT    NOT NULL CHECK (held_out_set IN ('validation', 'test')),
  gen           INTEGER NOT NULL,
  idx           INTEGER NOT NULL,
  case_index    INTEGER NOT NULL,
  fitness       REAL    NOT NULL,
  score         REAL    NOT NULL,
  score1        REAL    NOT NULL,
  score2        REAL    NOT NULL,
  position_part REAL    NOT NULL,
  force_part    REAL    NOT NULL,
  time_term     REAL    NOT NULL,
  count         INTEGER NOT NULL,
  fail_reason   TEXT    NOT NULL CHECK (fail_reason IN ('none', 'too_slow', 'force_limit',
                                                        'unstable', 'non_finite')),
  max_abs_f1    REAL    NOT NULL,
  max_abs_f2    REAL    NOT NULL,
  max_gouge     REAL    NOT NULL,
  max_burr_left REAL    NOT NULL,
  q             REAL    NOT NULL,
  removed_frac  REAL,
  PRIMARY KEY (run_id, held_out_set, gen, idx, case_index),
  FOREIGN KEY (run_id, gen) REFERENCES generations (run_id, gen) ON DELETE CASCADE
) WITHOUT ROWID;
)sql",
    // Version 10: each individual's standing against the job's
    // [constraints]: feasible (0 or 1), its total violation and, per bound,
    // the most any workpiece exceeds it (negative: the margin). NULL for a
    // run without constraints, a bound it does not set, and rows stored
    // before.
    R"sql(
ALTER TABLE individuals ADD COLUMN feasible INTEGER;
ALTER TABLE individuals ADD COLUMN violation REAL;
ALTER TABLE individuals ADD COLUMN burr_left_miss REAL;
ALTER TABLE individuals ADD COLUMN gouge_miss REAL;
ALTER TABLE individuals ADD COLUMN max_force_miss REAL;
)sql",
    // Version 11: the miss of the [constraints] bound on the share of burr
    // removed, a lower bound: the bound less the least share any workpiece
    // had removed (negative: the margin). NULL as the other misses are.
    R"sql(
ALTER TABLE individuals ADD COLUMN removed_miss REAL;
)sql",
};

// The schema version of a file this program writes.
inline constexpr int kSchemaVersion = static_cast<int>(kMigrations.size());

}  // namespace deburr
