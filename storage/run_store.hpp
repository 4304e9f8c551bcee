// RunStore: runs, their generations and every individual with its results,
// in a results database (schema: docs/SCHEMA.md). Generations are stored in
// groups, each group in one transaction, so a run stopped at any moment keeps
// every group it committed and nothing of a group cut short.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/enum_names.hpp"
#include "core/evaluation_result.hpp"
#include "core/rule_layout.hpp"
#include "storage/batch_insert.hpp"
#include "storage/clock.hpp"
#include "storage/database.hpp"
#include "storage/lease.hpp"

namespace deburr {

enum class RunStatus { running, interrupted, finished, failed };

constexpr std::array<EnumName<RunStatus>, 4> enum_names(RunStatus) {
  return {{{RunStatus::running, "running"},
           {RunStatus::interrupted, "interrupted"},
           {RunStatus::finished, "finished"},
           {RunStatus::failed, "failed"}}};
}

// The held-out sets a run's rules are scored on besides training.
enum class HeldOutSet { validation, test };

constexpr std::array<EnumName<HeldOutSet>, 2> enum_names(HeldOutSet) {
  return {{{HeldOutSet::validation, "validation"}, {HeldOutSet::test, "test"}}};
}

// The rules of individual `score.index` of generation `gen`, scored on a
// held-out set.
struct StoredHeldOut {
  int gen = 0;
  HeldOutScore score;
};

struct NewRun {
  std::string name;
  std::string optimizer;
  std::string objective;  // "line" or "paper"
  std::uint64_t seed = 0;
  std::string job_given;     // the job file's text and the overriding flags
  std::string job_resolved;  // JSON, every value filled in
  std::vector<std::string> case_names;
  std::string program_version;
  int threads = 0;
};

// One session of a run: its train, or a resume or a worker's turn, from
// generation `first_gen` (the first it evaluates) on `ranks` MPI ranks (1
// with the thread backend) of `threads` threads each (rank 0's count).
struct RunSession {
  int first_gen = 0;
  std::string backend;  // "threads" or "mpi"
  int ranks = 1;
  int threads = 1;
  std::string started_at;  // set when read back
};

struct RunInfo {
  std::int64_t id = 0;
  std::string name, optimizer, objective, stop_reason, program_version;
  RunStatus status = RunStatus::running;
  std::string started_at, updated_at, ended_at;
  std::string job_given, job_resolved;
  std::vector<std::string> case_names;
  std::uint64_t seed = 0;
  int threads = 0;
  // The lease on a running run: its holder's token, the seconds until it
  // expires (negative once expired; none when no lease was ever given, as in
  // files of schema < 5) and since the holder's last heartbeat.
  std::string lease_owner;
  std::optional<double> lease_left, heartbeat_age;
  int generations = 0;         // stored generations
  std::optional<double> best;  // best fitness over them
  // The best individual's burr removed (mean over cases; NaN where a file of
  // schema < 3 does not know it) and max burr left [m], once there is one.
  std::optional<double> best_removed_frac, best_max_burr_left;
  long evaluations = 0;
  // Oldest first; none for a run trained before schema 6 recorded them.
  std::vector<RunSession> sessions;

  // Whether a live lease holds the run: only its holder may write to it.
  bool lease_held() const { return status == RunStatus::running && lease_left && *lease_left > 0; }
};

struct GenerationSummary {
  int gen = 0;
  double best = 0, mean = 0, stddev = 0;
  // The best individual's burr removed (mean over cases; NaN where a file of
  // schema < 3 does not know it) and max burr left (max over cases) [m].
  double best_removed_frac = 0, best_max_burr_left = 0;
  // The best individual's case scores: mean, min and CVaR at the run's
  // cvar_alpha; none for a generation stored before schema 8 kept them.
  std::optional<CaseScoreSummary> best_scores;
  int best_index = 0;
  int evaluated = 0;
  long evaluations = 0;
  double wall_seconds = 0;
  std::optional<double> store_seconds;
  // Of a run with a validation set: the highest validation fitness of the
  // generation's individuals scored there, and the first of them with it.
  std::optional<double> validation_best;
  std::optional<int> validation_best_index;
};

struct StoredIndividual {
  int gen = 0;
  int idx = 0;
  double fitness = 0;
  std::optional<int> carried_from;  // the individual of the generation before it was copied from
  Genes genes{};
  std::vector<EvaluationResult> results;  // one per case
  // Against the job's [constraints]; none for a run without them.
  std::optional<Violation> violation;
};

// A generation in full, as a run's writer stores it and a resume reads it
// back: its summary, every individual and the optimizer's state after it.
struct StoredGeneration {
  int gen = 0;
  double best = 0, mean = 0, stddev = 0;        // of fitness over the individuals
  int best_index = 0;                           // the first individual with the best fitness
  std::optional<CaseScoreSummary> best_scores;  // as GenerationSummary has them
  int evaluated = 0;                            // chromosomes evaluated in this generation
  long evaluations = 0;                         // chromosomes evaluated so far in the run
  double wall_seconds = 0;                      // to make and evaluate it
  // In order, each with its results on every case of the run: the i-th is
  // stored as individual i of generation `gen` (the gen and idx of each are
  // what a read fills in).
  std::vector<StoredIndividual> individuals;
  nlohmann::json optimizer_state;  // to resume from
  // The individuals scored on the validation set, if the run has one; the
  // generation row keeps the best of them (GenerationSummary).
  std::vector<HeldOutScore> validation;
};

// How long one commit of generations `first` .. `last` of a run took; each of
// them is credited an equal share of it.
struct CommitTime {
  int first = 0, last = 0;
  double seconds = 0;
};

struct NewRefinement {
  std::int64_t run = 0;
  std::string algorithm;
  std::string start;  // "best", "initial" or the genes file
  Genes start_genes{};
  int max_evals = 0;
  double step = 0;
  std::uint64_t seed = 0;
};

struct RefinementInfo {
  std::int64_t id = 0;
  std::int64_t run = 0;
  std::string algorithm, start, status, return_code, started_at, ended_at;
  int max_evals = 0;
  double step = 0;
  std::uint64_t seed = 0;
  std::optional<double> start_fitness, best_fitness;
  int evaluations = 0;
  Genes start_genes{};
  std::optional<Genes> best;
};

// One evaluation of a refinement: its fitness and the best so far.
struct RefinementPoint {
  int evaluation = 0;
  double fitness = 0;
  double best_so_far = 0;
};

class RunStore {
 public:
  // The times it stores and the leases it checks are by `clock`.
  explicit RunStore(Database& db, const Clock& clock = system_clock()) : db_(db), clock_(clock) {}

  const std::string& path() const { return db_.path(); }

  // Adds a run with status running, held by `lease`; returns its id.
  std::int64_t create_run(const NewRun& run, const Lease& lease);

  // Marks a run running again, held by `lease`, with `threads` (if given; it
  // keeps its own otherwise), in one write
  // transaction that first reads the run and passes it to `check`, which
  // throws to refuse; so two processes cannot both claim a run. A run whose
  // lease another holder still holds is refused (InputError) before `check`.
  void claim(std::int64_t run, std::optional<int> threads, const Lease& lease,
             const std::function<void(const RunInfo&)>& check);

  // Renews the lease its holder has on a run for another timeout. Not held
  // (expired, or taken over): the holder must stop. The answer also tells
  // whether the run's queued job was asked to be cancelled.
  struct Renewal {
    bool held = false;
    bool cancel_requested = false;
  };
  Renewal renew(std::int64_t run, const Lease& lease);

  // Sets the status of a run `lease` holds (and, unless running, the end
  // time and stop reason, and releases the lease). Throws LeaseLost when
  // the lease is not held any more, changing nothing.
  void set_status(std::int64_t run, RunStatus status, std::string_view stop_reason,
                  const Lease& lease);

  // Records the start of a session of a run `lease` holds (LeaseLost, with
  // nothing written, when it does not hold it any more).
  void add_session(std::int64_t run, const RunSession& session, const Lease& lease);

  // Ends a running run whose lease expired (its holder is gone) as
  // interrupted with `stop_reason`; a run a live lease holds stays as it is.
  void stop_abandoned(std::int64_t run, std::string_view stop_reason);

  // Stores generations of a run `lease` holds, in order, in one transaction,
  // together with how long the commit before took (`previous`). Throws
  // LeaseLost, storing nothing, when the lease is not held any more.
  void write_generations(std::int64_t run, std::span<const StoredGeneration> generations,
                         const std::optional<CommitTime>& previous, const Lease& lease);

  // Records how long the commit of `time`'s generations of a run `lease`
  // holds took (nothing once the lease is lost).
  void set_store_seconds(std::int64_t run, const CommitTime& time, const Lease& lease);

  std::vector<RunInfo> runs();

  // The run with this id or, failing that, the newest run with this name;
  // InputError when there is none.
  RunInfo find_run(const std::string& id_or_name);

  std::vector<GenerationSummary> generations(std::int64_t run);

  // Every individual of generation `gen`, or of every generation.
  std::vector<StoredIndividual> individuals(std::int64_t run, std::optional<int> gen,
                                            int case_count);

  // The run's selected rules: with a validation set, the individual with the
  // best validation fitness over all generations (the earliest generation's,
  // then the lowest index); without one the best by training fitness (the
  // first of the best).
  std::optional<StoredIndividual> best_individual(std::int64_t run, int case_count);

  // The individuals of generation `gen` scored on the validation set, in
  // index order (none without a validation set, or in a file of schema < 9).
  std::vector<HeldOutScore> validation_scores(std::int64_t run, int gen);

  // The run's selected rules as last scored on its test set, if they were.
  std::optional<StoredHeldOut> test_scores(std::int64_t run);

  // Stores `test` as the run's test scores, replacing any it had, in one
  // transaction; with `lease` (the run's holder's), LeaseLost, storing
  // nothing, when it is not held any more.
  void store_test(std::int64_t run, const StoredHeldOut& test, const Lease* lease);

  // The best individual of generation `gen` (the first of the best), if stored.
  std::optional<StoredIndividual> best_of_generation(std::int64_t run, int gen, int case_count);

  // Adds a refinement of a run with status running; returns its id.
  std::int64_t create_refinement(const NewRefinement& refinement);

  // Stores evaluations of a refinement (one transaction).
  void add_refinement_points(std::int64_t refinement, std::span<const RefinementPoint> points);

  // Ends a refinement with NLopt's return code and its best chromosome.
  void finish_refinement(std::int64_t refinement, bool failed, const std::string& return_code,
                         std::optional<double> start_fitness, std::optional<double> best_fitness,
                         int evaluations, const std::optional<Genes>& best);

  // The refinements of a run, oldest first (none in a file of schema 1).
  std::vector<RefinementInfo> refinements(std::int64_t run);

  std::vector<RefinementPoint> refinement_points(std::int64_t refinement);

  // Generation `gen` in full.
  StoredGeneration load_generation(std::int64_t run, int gen, int case_count);

 private:
  // The runs `where` selects, a condition on r with parameters from ?2 on.
  Statement select_runs(std::string_view where);
  RunInfo read_run(Statement& row);
  std::vector<RunSession> sessions_of(std::int64_t run);
  // Throws LeaseLost unless `lease` holds `run`; called first in a transaction.
  void check_held(std::int64_t run, const Lease& lease);
  void update_store_seconds(std::int64_t run, const CommitTime& time);
  // A statement prepared once and reused: storing generations runs the same
  // few statements every time.
  Statement& cached(std::optional<Statement>& slot, std::string_view sql);

  // The file's schema version, asked for by every read: older files are read
  // with defaults, and a writer's first transaction migrates the file.
  int version() { return db_.schema_version(); }

  Database& db_;
  const Clock& clock_;
  BatchInsert& generations_batch();
  BatchInsert& individuals_batch();
  BatchInsert& results_batch();
  BatchInsert& held_out_batch();
  // Whether a generation of the run stores a validation best (schema 9 on).
  bool has_validation(std::int64_t run);
  // Adds the rows of `score`, of individual score.index of generation `gen`,
  // on the held-out set `set` to the held-out batch.
  void add_held_out(std::int64_t run, HeldOutSet set, int gen, const HeldOutScore& score);
  std::vector<HeldOutScore> held_out_scores(std::int64_t run, HeldOutSet set,
                                            std::optional<int> gen);

  std::optional<Statement> update_store_seconds_, check_held_;
  std::optional<BatchInsert> generations_batch_, individuals_batch_, results_batch_,
      held_out_batch_;
};

}  // namespace deburr
