// A training job: what to optimise (cases, settings, fitness), how (the
// optimizer and its settings), when to stop, and the seed. Read from a TOML
// job file, stored with its run as JSON with every default filled in.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "core/numbers.hpp"
#include "core/settings.hpp"
#include "optimizer/case_spec.hpp"
#include "optimizer/cma_es.hpp"
#include "optimizer/constraints.hpp"
#include "optimizer/evolution_strategy.hpp"
#include "optimizer/population_evaluator.hpp"
#include "optimizer/workpiece_generator.hpp"

namespace deburr {

struct StopCriteria {
  int max_generations = 100;           // reproduction rounds
  std::optional<double> target_score;  // stop once the best reaches it
  int stall_generations = 0;           // rounds without a strictly better best; 0: off
  // Rounds without a strictly better validation best (of a job with a
  // validation set); 0: off.
  int validation_stall = 0;
  // Evaluations after which no further generation starts (the last may
  // pass it by less than a population); 0: off. A budget that optimizers of
  // different populations share.
  int max_evaluations = 0;
};

// Where a job's evaluations run. Results do not depend on it.
enum class Backend {
  automatic,  // MPI when started by mpirun or srun on more than one rank, else threads
  threads,    // this process's OpenMP threads
  mpi,        // every rank of the MPI world, each with its threads
};

constexpr std::array<EnumName<Backend>, 3> enum_names(Backend) {
  return {{{Backend::automatic, "auto"}, {Backend::threads, "threads"}, {Backend::mpi, "mpi"}}};
}

// The optimizer a job trains with.
enum class OptimizerKind {
  es,     // the paper's evolution strategy, [es]
  cmaes,  // CMA-ES, [cmaes]
};

constexpr std::array<EnumName<OptimizerKind>, 2> enum_names(OptimizerKind) {
  return {{{OptimizerKind::es, "es"}, {OptimizerKind::cmaes, "cmaes"}}};
}

// The most reproduction rounds a job runs (stop.max_generations), and so the
// highest generation number a run stores.
inline constexpr int kMaxGenerations = 1000000;

// The largest evaluation budget a job may set (stop.max_evaluations).
inline constexpr int kMaxEvaluations = 1000000000;

// The largest seed, 2^53 - 1: exact in JSON and SQLite.
inline constexpr std::uint64_t kMaxSeed = 9007199254740991;

struct Job {
  std::string name = "default";
  std::uint64_t seed = 1;
  int threads = 0;  // 0: one per core (per rank under MPI); results do not depend on it
  Backend backend = Backend::automatic;
  std::vector<CaseSpec> cases = {{"case1", ""}};
  // Cases held out of training, disjoint from it and from each other (empty:
  // none): each generation's validation_top_k best individuals by training
  // fitness are scored on `validation`, and the run's selected rules once
  // on `test` at its end.
  std::vector<CaseSpec> validation = {};
  std::vector<CaseSpec> test = {};
  int validation_top_k = 3;
  // Generations per epoch of domain randomisation (0: off): every drawn
  // training case is drawn afresh for each epoch (epoch_job()).
  int resample = 0;
  Aggregation fitness = Aggregation::mean;
  double cvar_alpha = kDefaultCvarAlpha;  // of fitness = "cvar": the share of worst cases
  OptimizerKind optimizer = OptimizerKind::es;
  EsConfig es;  // gene bounds come from settings
  CmaesConfig cmaes;
  StopCriteria stop;
  Constraints constraints;  // [constraints]: none by default
  Settings settings;
  GeneratorConfig generator;  // [generator]: what drawn cases were, and are resampled, drawn with

  // Throws InputError naming the first bad field.
  void validate() const;
};

// A number of struct C that may be left out (stop.target_score, the bounds
// of [constraints]), and the value the job file shows for it, commented
// out, when it is.
template <class C>
struct OptionalNumber {
  using Owner = C;
  std::optional<double> C::*member;
  double example;
};

// What a job key fills: a text, a number (int or double) of any of the job's
// structs, the case list, a choice (a named enum) or a number that may be
// left out.
using JobKeyTarget =
    std::variant<std::string Job::*, std::uint64_t Job::*, int Job::*, double Job::*,
                 std::vector<CaseSpec> Job::*, ChoiceMember<Job>, int EsConfig::*,
                 double EsConfig::*, int CmaesConfig::*, double CmaesConfig::*, int StopCriteria::*,
                 double StopCriteria::*, OptionalNumber<StopCriteria>, OptionalNumber<Constraints>>;

// One key of a job: in the job file (TOML), the stored job (JSON), the job
// file --print-default-job writes, validation and the command-line options
// that set it. The one table of them (job_keys()) drives all of these; a
// new key is a field of its struct and one row there.
struct JobKey {
  std::string_view table;  // "" for the top level, else "es", "cmaes", "stop" or "constraints"
  std::string_view name;
  JobKeyTarget target;
  double min;  // a number's range, [min, max], or (min, max] if min_exclusive
  double max;
  std::string_view help;
  int help_column;             // where the job file's comment starts
  bool min_exclusive = false;  // last, so that the rows of closed ranges leave it out

  std::string dotted_name() const;  // "seed", "es.population"
  bool is_integer() const;          // a whole number
  NumberRange range() const { return {min, max, min_exclusive}; }
};

// "<name> = <value> is out of range: it must be in <range>", the one wording
// for a job file, a stored job, validation and the Python module's job keys.
std::string out_of_range(std::string_view name, double value, const NumberRange& range);

// Every job key, in the job file's order.
std::span<const JobKey> job_keys();

// The key called `name` in `table`; std::logic_error if there is none.
const JobKey& job_key(std::string_view table, std::string_view name);

// Throws InputError for a name a new run cannot have: empty, or all digits
// (query commands take a run's id or its name). Runs stored before this rule
// keep their names.
void validate_new_run_name(const std::string& name);

// Whether a job file's cases may name profile files, which are then read:
// not for a job file from elsewhere (an HTTP request), which could name any
// file of the host.
enum class ProfileFiles { read, refused };

// Parses a TOML job file's text. Profile paths are read relative to
// `base_dir`. Throws InputError naming the key and its line.
Job parse_job_toml(std::string_view text, const std::string& source,
                   const std::filesystem::path& base_dir,
                   ProfileFiles profiles = ProfileFiles::read);

// A complete job file for `job` (by default the default job: the paper's
// job under the line objective), every key commented.
std::string job_toml(const Job& job = Job{});

// The job with every value, as stored with a run, and back.
nlohmann::json job_to_json(const Job& job);
Job job_from_json(const nlohmann::json& json);

// The model and cases a job optimises over.
Problem make_problem(const Job& job);

// The job whose training cases are `cases` (the job's validation or test
// set) and which has no held-out sets and does not resample: what its rules
// are scored on there, and what MPI workers build that problem from.
Job held_out_job(const Job& job, const std::vector<CaseSpec>& cases);

// The epoch generation `generation` (0-based) of a run of `job` belongs to:
// generation / resample, or 0 for a job that does not resample.
int resample_epoch(const Job& job, int generation);

// The job whose training cases are those of epoch `epoch`: each drawn case
// (CaseSpec::drawn) drawn afresh, workpiece i of seed S from
// Rng::epoch_seed(S, epoch) under the job's generator and settings; epoch 0
// is the job itself. Fixed cases and the held-out sets stay as they are.
Job epoch_job(const Job& job, int epoch);

// The job's optimizer, seeded from Table 1.
std::unique_ptr<Optimizer> make_optimizer(const Job& job);

}  // namespace deburr
