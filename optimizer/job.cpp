#include "job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <toml++/toml.h>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/text_file.hpp"
#include "optimizer/case_list.hpp"
#include "optimizer/random.hpp"
#include "optimizer/toml_text.hpp"
#include "optimizer/workpiece_set.hpp"

namespace deburr {

namespace {

// Each case is one more pass per chromosome: a thousand keep a generation of
// the default population within minutes.
constexpr std::size_t kMaxCases = 1000;

// Any finite score (target_score).
constexpr double kMaxScore = 1e300;

// Any finite condition number (cmaes.restart_condition): the largest never
// restarts.
constexpr double kMaxConditionNumber = 1e300;
// The largest bound of [constraints], in its unit (mm or N): far beyond any
// pass that does not fail.
constexpr double kMaxBound = 1e6;

const JobKey kJobKeys[] = {
    {"", "name", &Job::name, 0, 0, "a label for the run", 24},
    {"", "seed", &Job::seed, 0, kMaxSeed, "the same seed gives the same run", 25},
    {"", "optimizer", choice_member<&Job::optimizer>(), 0, 0,
     "\"es\": the paper's evolution strategy; \"cmaes\": CMA-ES", 24},
    {"", "backend", choice_member<&Job::backend>(), 0, 0,
     "\"auto\": MPI under mpirun/srun with more than one rank, else \"threads\"; or \"mpi\"", 24},
    {"", "cases", &Job::cases, 1, kMaxCases,
     "built-in case1/case2/case3, profile CSV paths or workpiece sets (a workpieces.toml), "
     "relative to this file; { case = \"case1\", settings = { Ke1 = 8000 } } gives a case "
     "settings of its own",
     24},
    {"", "validation", &Job::validation, 0, kMaxCases,
     "held-out cases, as cases lists them: each generation's best are scored on them, and "
     "the run's best is the best there; leave it out for none",
     24},
    {"", "test", &Job::test, 0, kMaxCases,
     "held-out cases the run's selected rules are scored on once, at its end; leave it out "
     "for none",
     24},
    {"", "validation_top_k", &Job::validation_top_k, 1, 100000,
     "how many of each generation's best by training fitness are scored on validation", 24},
    {"", "resample", &Job::resample, 0, kMaxGenerations,
     "draw the drawn training cases ({ generate = N, seed = S }) afresh every this many "
     "generations; 0: never",
     24},
    {"", "fitness", choice_member<&Job::fitness>(), 0, 0,
     "over several cases: \"mean\", \"min\" or \"cvar\" of their scores", 24},
    {"", "cvar_alpha", &Job::cvar_alpha, 0, 1,
     "fitness = \"cvar\": the mean of the worst ceil(cvar_alpha * cases) scores", 24,
     true},  // open at 0: no case at all is no fitness
    {"", "threads", &Job::threads, 0, 1024,
     "worker threads, per MPI rank; 0: OMP_NUM_THREADS, else one per core (results do not "
     "depend on it)",
     32},
    {"es", "population", &EsConfig::population, 1, 100000,
     "individuals per generation (the first 10 from Table 1)", 32},
    {"es", "elite", &EsConfig::elite, 0, 100000,
     "best individuals copied unchanged (0: the paper, literally)", 32},
    {"es", "crossover_probability", &EsConfig::crossover_probability, 0, 1,
     "pc: chance a pair is crossed", 32},
    {"es", "mutation_probability", &EsConfig::mutation_probability, 0, 1,
     "chance each gene mutates", 32},
    {"es", "mutation_step", &EsConfig::mutation_step, 0, 1000,
     "a mutation adds U(-step, step) table units", 32},
    {"cmaes", "population", &CmaesConfig::lambda, 2, kMaxCmaesPopulation,
     "samples per generation (lambda; 4 + floor(3 ln 34) = 14)", 32},
    {"cmaes", "sigma", &CmaesConfig::sigma, 1e-6, 1000, "initial step size [table units]", 32},
    {"cmaes", "restarts", &CmaesConfig::restarts, 0, 100,
     "IPOP: restart from the best so far at most this many times; 0: none", 32},
    {"cmaes", "population_factor", &CmaesConfig::population_factor, 1, 10,
     "each restart's population: the last one's times this, rounded down", 32},
    {"cmaes", "restart_stall", &CmaesConfig::restart_stall, 0, kMaxGenerations,
     "restart after this many rounds without a better best; 0: 10 + ceil(1020 / population)", 32},
    {"cmaes", "restart_tolx", &CmaesConfig::restart_tolx, 0, 1,
     "restart once sigma * max sqrt(diag C) < this * the initial sigma; 0: never", 32},
    {"cmaes", "restart_condition", &CmaesConfig::restart_condition, 1, kMaxConditionNumber,
     "restart once the condition number of C exceeds this", 32},
    {"stop", "max_generations", &StopCriteria::max_generations, 0, kMaxGenerations,
     "reproduction rounds", 32},
    {"stop", "max_evaluations", &StopCriteria::max_evaluations, 0, kMaxEvaluations,
     "stop once this many evaluations are done; 0: off", 32},
    {"stop", "stall_generations", &StopCriteria::stall_generations, 0, kMaxGenerations,
     "stop after this many rounds without a better best; 0: off", 32},
    {"stop", "validation_stall", &StopCriteria::validation_stall, 0, kMaxGenerations,
     "stop after this many rounds without a better validation best; 0: off", 32},
    {"stop", "target_score", OptionalNumber<StopCriteria>{&StopCriteria::target_score, 25.0},
     -kMaxScore, kMaxScore, "stop once the best score reaches this; omit for none", 32},
    {"constraints", "burr_left", OptionalNumber<Constraints>{&Constraints::burr_left, 0.1}, 0,
     kMaxBound, "highest burr a workpiece may be left with [mm]; omit for none", 32,
     true},  // open at 0: the violation divides by the bound
    {"constraints", "gouge", OptionalNumber<Constraints>{&Constraints::gouge, 0.05}, 0, kMaxBound,
     "deepest gouge a workpiece may get [mm]; 0: none at all; omit for no bound", 32},
    {"constraints", "max_force", OptionalNumber<Constraints>{&Constraints::max_force, 50}, 0,
     kMaxBound, "largest |F1| and |F2| of a pass [N]; omit for none", 32, true},
    {"constraints", "removed", OptionalNumber<Constraints>{&Constraints::removed, 0.975}, 0, 1,
     "least share of a workpiece's burr a pass must remove; omit for none", 32},
};

// The tables of a job file beside [settings], in its order, with the
// comment on the line of each.
struct JobTable {
  std::string_view name;
  std::string_view comment;
};

constexpr JobTable kJobTables[] = {{"es", ""},
                                   {"cmaes", "used with optimizer = \"cmaes\""},
                                   {"stop", ""},
                                   {"constraints", "bounds every training workpiece must meet"}};

// Sets `choice` in `job` to the value called `name`; false, changing
// nothing, when it has none of that name.
bool set_choice(const ChoiceMember<Job>& choice, Job& job, std::string_view name) {
  const auto names = choice.names();
  const auto found = std::find(names.begin(), names.end(), name);
  if (found == names.end()) return false;
  choice.set(job, static_cast<std::size_t>(found - names.begin()));
  return true;
}

// The struct of `job` that a member pointer of class C points into.
template <class C, class J>
auto& owner_of(J& job) {
  if constexpr (std::is_same_v<C, Job>) return job;
  if constexpr (std::is_same_v<C, EsConfig>) return job.es;
  if constexpr (std::is_same_v<C, StopCriteria>) return job.stop;
  if constexpr (std::is_same_v<C, CmaesConfig>) return job.cmaes;
  if constexpr (std::is_same_v<C, Constraints>) return job.constraints;
}

// The type of the field a member pointer points to.
template <class T, class C>
T member_type(T C::*);

// Whether a field is a number: an int, a double or the seed.
template <class T>
constexpr bool kIsNumber = std::is_arithmetic_v<T>;

// Whether a key's target is a number that may be left out.
template <class T>
constexpr bool kIsOptionalNumber = false;
template <class C>
constexpr bool kIsOptionalNumber<OptionalNumber<C>> = true;

// Calls one of `use`'s overloads with what `key` names in `job`: the field
// (a number, the name, the cases), an optional number's field with its
// example, or the ChoiceMember with the job.
template <class J, class... Use>
decltype(auto) with_key(J& job, const JobKey& key, Use... use) {
  struct : Use... {
    using Use::operator()...;
  } overloads{use...};
  return std::visit(
      [&]<class Target>(const Target& target) -> decltype(auto) {
        if constexpr (std::is_member_object_pointer_v<Target>) {
          return overloads(owner_of<decltype(detail::owner_of_member(target))>(job).*target);
        } else if constexpr (kIsOptionalNumber<Target>) {
          return overloads(owner_of<typename Target::Owner>(job).*target.member, target.example);
        } else {
          return overloads(target, job);
        }
      },
      key.target);
}

const JobKey* find_key(std::string_view table, std::string_view name) {
  for (const JobKey& key : kJobKeys) {
    if (key.table == table && key.name == name) return &key;
  }
  return nullptr;
}

bool is_table(std::string_view name) {
  return std::any_of(std::begin(kJobTables), std::end(kJobTables),
                     [&](const JobTable& table) { return table.name == name; });
}

// The keys of `table`, as an error lists them: "population, elite, ...".
std::string key_list(std::string_view table) {
  std::string list;
  for (const JobKey& key : kJobKeys) {
    if (key.table == table) list += (list.empty() ? "" : ", ") + std::string(key.name);
  }
  return list;
}

// The tables as an error lists them: "[es], [cmaes], [stop], [constraints], [generator]",
// then `last_separator` and "[settings]".
std::string table_list(std::string_view separator, std::string_view last_separator) {
  std::string list;
  for (const JobTable& table : kJobTables) {
    list += (list.empty() ? "" : std::string(separator)) + "[" + std::string(table.name) + "]";
  }
  return list + std::string(separator) + "[generator]" + std::string(last_separator) + "[settings]";
}

// Throws InputError for a held-out set (a case list that may be left out)
// given as an empty list: leaving it out is how a job has none.
void refuse_empty_held_out(const JobKey& key, const toml::node& node, const std::string& source) {
  const toml::array* list = node.as_array();
  if (key.min == 0 && list != nullptr && list->empty()) {
    throw InputError(source_line(source, node) + ": " + key.dotted_name() +
                     " is empty: leave it out for none");
  }
}

// Reads `node` into what `key` names in `job`.
void read_key(Job& job, const JobKey& key, const toml::node& node, const std::string& source,
              const CaseSources& sources) {
  const std::string name = key.dotted_name();
  with_key(
      job, key,
      [&]<class T>(T & field) requires kIsNumber<T> {
        field = static_cast<T>(read_number(node, name, key.range(), key.is_integer(), source));
      },
      [&](std::string& field) { field = read_string(node, name, source); },
      [&](std::vector<CaseSpec>& cases) {
        refuse_empty_held_out(key, node, source);
        cases = read_case_list(node, source, sources);
      },
      [&](const ChoiceMember<Job>& choice, Job& owner) {
        const std::string value = read_string(node, name, source);
        if (!set_choice(choice, owner, value)) {
          throw InputError(source_line(source, node) + ": " +
                           unknown_name(name, value, choice.names()));
        }
      },
      [&](std::optional<double>& field, double) {
        field = read_number(node, name, key.range(), false, source);
      });
}

void read_top_level(Job& job, const toml::table& root, const std::string& source,
                    const CaseSources& sources) {
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    if (node.is_table()) {
      if (!is_table(name) && name != "settings" && name != "generator") {
        throw InputError(source_line(source, node) + ": unknown table [" + name +
                         "]; the tables are " + table_list(", ", " and "));
      }
      continue;
    }
    if (const JobKey* job_key = find_key("", name)) {
      read_key(job, *job_key, node, source, sources);
    } else if (find_setting(name) != nullptr) {
      throw InputError(source_line(source, node) + ": '" + name +
                       "' is a model setting: put it under [settings]");
    } else {
      throw InputError(source_line(source, node) + ": unknown key '" + name +
                       "'; the top-level keys are " + key_list("") + ", and the tables " +
                       table_list(", ", ", "));
    }
  }
}

void read_table(Job& job, const toml::table& table, std::string_view table_name,
                const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const JobKey* job_key = find_key(table_name, name);
    if (job_key == nullptr) {
      throw InputError(source_line(source, node) + ": unknown key '" + name + "' in [" +
                       std::string(table_name) + "]; the keys are " + key_list(table_name));
    }
    read_key(job, *job_key, node, source, CaseSources{});
  }
}

void read_settings(Job& job, const toml::table& table, const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const SettingField* field = find_setting(name);
    if (field == nullptr) {
      throw InputError(source_line(source, node) + ": unknown setting '" + name +
                       "' in [settings]; run 'deburr settings' for the list");
    }
    const std::string value =
        field->is_choice() ? read_string(node, "settings." + name, source)
                           : format_number(read_number(node, "settings." + name, kSettingNumbers,
                                                       field->is_integer(), source));
    try {
      apply_setting(job.settings, name, value);
    } catch (const InputError& e) {
      throw InputError(source_line(source, node) + ": " + e.what());
    }
  }
}

}  // namespace

std::string out_of_range(std::string_view name, double value, const NumberRange& range) {
  return std::string(name) + " = " + format_number(value) + " is out of range: it must be in " +
         range.text();
}

std::string JobKey::dotted_name() const {
  return table.empty() ? std::string(name) : std::string(table) + "." + std::string(name);
}

bool JobKey::is_integer() const {
  return std::visit(
      []<class Target>(const Target&) {
        if constexpr (std::is_member_object_pointer_v<Target>) {
          return std::is_integral_v<decltype(member_type(Target{}))>;
        } else {
          return false;
        }
      },
      target);
}

std::span<const JobKey> job_keys() { return kJobKeys; }

const JobKey& job_key(std::string_view table, std::string_view name) {
  if (const JobKey* key = find_key(table, name)) return *key;
  throw std::logic_error("no job key " + std::string(table) + "." + std::string(name));
}

void validate_new_run_name(const std::string& name) {
  if (name.empty()) throw InputError("the run name is empty: give the run a name");
  if (std::any_of(name.begin(), name.end(),
                  [](unsigned char c) { return c < 0x20 || c == 0x7f; })) {
    throw InputError(
        "the run name holds a control character (a newline, tab or escape): give "
        "a name of printable characters");
  }
  if (std::all_of(name.begin(), name.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
    throw InputError("the run name '" + name +
                     "' cannot be told from a run id: give a name that is not all digits");
  }
}

namespace {

// Throws InputError unless what `key` names in `job` is valid.
void check_key(const Job& job, const JobKey& key) {
  const std::string name = key.dotted_name();
  auto check_range = [&](double value) {
    if (!key.range().contains(value)) {
      throw InputError(out_of_range(name, value, key.range()));
    }
  };
  with_key(
      job, key,
      [&]<class T>(const T& field) requires kIsNumber<T> {
        check_range(static_cast<double>(field));
      },
      // Stored as JSON, which holds only UTF-8 text.
      [&](const std::string& field) {
        if (!is_utf8(field)) throw InputError("the run name is not UTF-8 text");
      },
      [&](const std::vector<CaseSpec>& cases) {
        if (static_cast<double>(cases.size()) < key.min)
          throw InputError("a job needs at least one case");
        if (static_cast<double>(cases.size()) > key.max) {
          throw InputError("a job has at most " + format_number(key.max) + " cases, not " +
                           std::to_string(cases.size()));
        }
        for (const CaseSpec& c : cases) {
          if (!is_utf8(c.name)) throw InputError("a case name is not UTF-8 text");
          if (!is_utf8(c.profile_csv)) {
            throw InputError("profile '" + c.name + "' is not UTF-8 text: save it as UTF-8");
          }
          if (c.settings.empty()) continue;
          try {
            case_settings(job.settings, c).validate();
          } catch (const InputError& e) {
            throw InputError("case '" + case_label(c) + "': " + e.what());
          }
        }
      },
      [&](const ChoiceMember<Job>& choice, const Job& owner) {
        const std::size_t index = choice.get(owner);
        if (index >= choice.names().size()) {
          throw InputError(unknown_name(name, std::to_string(index), choice.names()));
        }
      },
      [&](const std::optional<double>& field, double) {
        if (field) check_range(*field);
      });
}

// Throws InputError for a case of `set` that is also one of `other`: the
// same surface (built-in name or profile text, under any name) with the same
// own settings.
void check_disjoint(std::span<const CaseSpec> set, std::string_view set_name,
                    std::span<const CaseSpec> other, std::string_view other_name) {
  for (const CaseSpec& c : set) {
    const auto same = [&](const CaseSpec& o) {
      // A profile by its text, whatever it is named; a built-in case by its name.
      const bool same_surface = c.profile_csv.empty() ? o.profile_csv.empty() && o.name == c.name
                                                      : o.profile_csv == c.profile_csv;
      return same_surface && o.settings == c.settings;
    };
    if (std::any_of(other.begin(), other.end(), same)) {
      throw InputError(fmt::format("{} case '{}' is also a {} case: the sets must be disjoint",
                                   set_name, case_label(c), other_name));
    }
  }
}

// Throws InputError when the job has constraints and its settings allow a
// score below kInfeasibleFitness, so that an infeasible individual might not
// rank below every feasible one.
void check_infeasible_rank(const Job& job) {
  if (!job.constraints.any() || lowest_score(job.settings) >= kInfeasibleFitness) return;
  throw InputError("[constraints] ranks infeasible individuals below a fitness of " +
                   format_number(kInfeasibleFitness) +
                   ", but these settings allow scores down to " +
                   format_number(lowest_score(job.settings)) +
                   ": lower settings.p3_gouge or settings.W1, or leave out [constraints]");
}

// Throws InputError for a job that resamples with no drawn training case:
// there would be nothing to draw afresh.
void check_resample_drawn(const Job& job) {
  if (job.resample == 0 ||
      std::any_of(job.cases.begin(), job.cases.end(), [](const CaseSpec& c) { return c.drawn; })) {
    return;
  }
  throw InputError(
      fmt::format("resample = {} needs a drawn training set to draw afresh: add one such as "
                  "{{ generate = 16, seed = 11 }} to cases, or set resample = 0",
                  job.resample));
}

}  // namespace

void Job::validate() const {
  settings.validate();
  for (const JobKey& key : kJobKeys) check_key(*this, key);
  if (es.elite > es.population) {
    throw InputError("es.elite = " + std::to_string(es.elite) +
                     " must not exceed es.population = " + std::to_string(es.population));
  }
  const int population = optimizer == OptimizerKind::cmaes ? cmaes.lambda : es.population;
  if (!validation.empty() && validation_top_k > population) {
    throw InputError(
        fmt::format("validation_top_k = {} must not exceed the population, {}: lower it",
                    validation_top_k, population));
  }
  check_resample_drawn(*this);
  check_disjoint(validation, "validation", cases, "training");
  check_disjoint(test, "test", cases, "training");
  check_disjoint(test, "test", validation, "validation");
  check_infeasible_rank(*this);
}

Job parse_job_toml(std::string_view text, const std::string& source,
                   const std::filesystem::path& base_dir, ProfileFiles profiles) {
  const toml::table root = parse_toml_text(text, source);
  Job job;
  // The settings and the generator first: a drawn set of cases is made with them.
  if (const toml::table* settings = root["settings"].as_table())
    read_settings(job, *settings, source);
  CaseSources sources{base_dir, profiles, {}, job.settings};
  if (const toml::table* generator = root["generator"].as_table()) {
    sources.generator = generator_config_from_toml(*generator, source);
  }
  job.generator = sources.generator;
  read_top_level(job, root, source, sources);
  for (const JobTable& table : kJobTables) {
    if (const toml::table* keys = root[table.name].as_table()) {
      read_table(job, *keys, table.name, source);
    }
  }
  try {
    job.validate();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return job;
}

namespace {

// A case as the job file lists it: "case1", or with settings of its own
// { case = "case1", settings = { Ke1 = 5000 } }.
std::string case_toml(const CaseSpec& spec) {
  if (spec.settings.empty()) return toml_string(spec.name);
  std::string own;
  for (const SettingValue& setting : spec.settings) {
    own += (own.empty() ? "" : ", ") + setting.name + " = " + format_number(setting.value);
  }
  return "{ case = " + toml_string(spec.name) + ", settings = { " + own + " } }";
}

// How many cases from `first` on are a drawn set's workpieces 0, 1, ...
// of one seed: what { generate = N, seed = S } lists (0 if `first` is not
// workpiece 0 of a set).
std::size_t drawn_run(std::span<const CaseSpec> cases, std::size_t first) {
  const std::optional<DrawnFrom>& start = cases[first].drawn;
  if (!start || start->index != 0) return 0;
  std::size_t n = 1;
  while (first + n < cases.size() && cases[first + n].drawn == DrawnFrom{start->seed, n}) ++n;
  return n;
}

// The entries of a case list, a drawn set as the { generate = N, seed = S }
// it was drawn from.
std::string case_list_toml(std::span<const CaseSpec> cases) {
  std::string list;
  for (std::size_t i = 0; i < cases.size();) {
    list += list.empty() ? "" : ", ";
    if (const std::size_t drawn = drawn_run(cases, i); drawn > 0) {
      list += fmt::format("{{ generate = {}, seed = {} }}", drawn, cases[i].drawn->seed);
      i += drawn;
    } else {
      list += case_toml(cases[i++]);
    }
  }
  return list;
}

// Whether any case of the job was drawn by the generator: its file then
// needs the [generator] table they were drawn with.
bool has_drawn_cases(const Job& job) {
  const auto drawn = [](const CaseSpec& c) { return c.drawn.has_value(); };
  return std::any_of(job.cases.begin(), job.cases.end(), drawn) ||
         std::any_of(job.validation.begin(), job.validation.end(), drawn) ||
         std::any_of(job.test.begin(), job.test.end(), drawn);
}

// A number's text as a TOML float: "25" as "25.0", "0.5" and "1e-05" as they are.
std::string toml_float(const std::string& text) {
  return text.find_first_of(".e") == std::string::npos ? text + ".0" : text;
}

// The job file's line for `key` without its comment: "seed = 1", or for a
// number left out its example, commented out.
std::string toml_assignment(const Job& job, const JobKey& key) {
  const std::string name(key.name);
  return with_key(
      job, key,
      [&]<class T>(const T& field) requires kIsNumber<T> {
        return name + " = " + format_number(static_cast<double>(field));
      },
      [&](const std::string& field) { return name + " = " + toml_string(field); },
      [&](const std::vector<CaseSpec>& cases) {
        // A held-out set left out: an example, commented out (an empty list is refused).
        if (cases.empty()) return "# " + name + " = [\"case2\"]";
        return name + " = [" + case_list_toml(cases) + "]";
      },
      [&](const ChoiceMember<Job>& choice, const Job& owner) {
        return name + " = " + toml_string(choice.names()[choice.get(owner)]);
      },
      [&](const std::optional<double>& field, double example) {
        return field ? name + " = " + format_number(*field)
                     : "# " + name + " = " + toml_float(format_number(example));
      });
}

// The job file's lines for the keys of `table`, each with its comment.
std::string toml_lines(const Job& job, std::string_view table) {
  std::string out;
  for (const JobKey& key : kJobKeys) {
    if (key.table != table) continue;
    out += fmt::format("{:<{}}# {}\n", toml_assignment(job, key), key.help_column, key.help);
  }
  return out;
}

}  // namespace

std::string job_toml(const Job& job) {
  std::string out;
  out += "# deburr training job. Every key is optional: a key left out takes its default.\n";
  out += "# The defaults together are the paper's job (case1, the ten Table-1 chromosomes,\n";
  out += "# 100 generations of the evolution strategy) scored by the finished line. For the\n";
  out += "# paper's own score, set objective = \"paper\" under [settings].\n\n";
  out += toml_lines(job, "");
  for (const JobTable& table : kJobTables) {
    const std::string header = fmt::format("[{}]", table.name);
    out += table.comment.empty() ? fmt::format("\n{}\n", header)
                                 : fmt::format("\n{:<32}# {}\n", header, table.comment);
    out += toml_lines(job, table.name);
  }
  if (has_drawn_cases(job)) out += "\n" + generator_toml(job.generator);
  out += "\n[settings]\n# The model, the rule base and the score (SPEC defaults).\n";
  for (const SettingField& field : setting_fields()) {
    const std::string value = setting_text(job.settings, field);
    std::string line = std::string(field.name) + " = ";
    if (field.is_choice()) {
      line += toml_string(value);
    } else if (!field.is_integer()) {
      line += toml_float(value);
    } else {
      line += value;
    }
    out += fmt::format("{:<32}# {}\n", line, field.help);
  }
  return out;
}

namespace {

// What `key` names in `job`, as the stored job holds it.
nlohmann::json json_value(const Job& job, const JobKey& key) {
  return with_key(
      job,
      key, [&]<class T>(const T& field) requires kIsNumber<T> { return nlohmann::json(field); },
      [&](const std::string& field) { return nlohmann::json(field); },
      [&](const std::vector<CaseSpec>& cases) {
        nlohmann::json list = nlohmann::json::array();
        for (const CaseSpec& c : cases) list.push_back(case_to_json(c));
        return list;
      },
      [&](const ChoiceMember<Job>& choice, const Job& owner) {
        return nlohmann::json(std::string(choice.names()[choice.get(owner)]));
      },
      [&](const std::optional<double>& field, double) {
        return field ? nlohmann::json(*field) : nlohmann::json(nullptr);
      });
}

}  // namespace

nlohmann::json job_to_json(const Job& job) {
  nlohmann::json json;
  for (const JobKey& key : kJobKeys) {
    nlohmann::json& holder = key.table.empty() ? json : json[std::string(key.table)];
    holder[std::string(key.name)] = json_value(job, key);
  }
  for (const SettingField& field : setting_fields()) {
    const double value = setting_value(job.settings, field);
    nlohmann::json& entry = json["settings"][std::string(field.name)];
    if (field.is_choice()) {
      entry = setting_text(job.settings, field);
    } else if (field.is_integer()) {
      entry = static_cast<std::int64_t>(value);
    } else {
      entry = value;
    }
  }
  json["generator"] = generator_toml(job.generator);
  return json;
}

namespace {

// The number a stored job holds under `name`, checked against its range
// (and for a whole number) before any conversion, since resume trusts
// nothing it reads back.
double stored_number(const nlohmann::json& entry, const std::string& name, const NumberRange& range,
                     bool integer) {
  if (!entry.is_number()) throw InputError(name + " is not a number");
  const double value = entry.get<double>();
  if (!range.contains(value)) {
    throw InputError(out_of_range(name, value, range));
  }
  if (integer && value != std::floor(value)) {
    throw InputError(name + " = " + format_number(value) + " is not a whole number");
  }
  return value;
}

std::string stored_string(const nlohmann::json& entry, const std::string& name) {
  if (!entry.is_string()) throw InputError(name + " is not a string");
  return entry.get<std::string>();
}

// The list of cases a stored job holds under "cases".
std::vector<CaseSpec> stored_cases(const nlohmann::json& list) {
  if (!list.is_array()) throw InputError("cases is not a list");
  std::vector<CaseSpec> cases;
  for (const nlohmann::json& entry : list) cases.push_back(case_from_json(entry));
  return cases;
}

// Reads `entry`, as a stored job holds it, into what `key` names in `job`.
void read_stored_key(Job& job, const JobKey& key, const nlohmann::json& entry) {
  const std::string name = key.dotted_name();
  with_key(
      job, key,
      [&]<class T>(T & field) requires kIsNumber<T> {
        field = static_cast<T>(stored_number(entry, name, key.range(), key.is_integer()));
      },
      [&](std::string& field) { field = stored_string(entry, name); },
      [&](std::vector<CaseSpec>& cases) { cases = stored_cases(entry); },
      [&](const ChoiceMember<Job>& choice, Job& owner) {
        const std::string value = stored_string(entry, name);
        if (!set_choice(choice, owner, value)) {
          throw InputError(unknown_name(name, value, choice.names()));
        }
      },
      [&](std::optional<double>& field, double) {
        if (entry.is_null()) return;  // none
        field = stored_number(entry, name, key.range(), false);
      });
}

Job read_stored_job(const nlohmann::json& json) {
  if (!json.is_object()) throw InputError("it is not a JSON object");
  // A key missing from a run stored by an older version keeps its default.
  Job job;
  for (const JobKey& key : kJobKeys) {
    const std::string table(key.table), name(key.name);
    const nlohmann::json* holder = &json;  // a top-level key, or one in its table
    if (!table.empty()) holder = json.contains(table) ? &json[table] : nullptr;
    if (holder == nullptr || !holder->is_object() || !holder->contains(name)) continue;
    read_stored_key(job, key, (*holder)[name]);
  }
  // Runs stored before the objective existed were scored by the paper's score.
  job.settings.objective = Objective::paper;
  if (json.contains("settings")) {
    const nlohmann::json& settings = json["settings"];
    if (!settings.is_object()) throw InputError("settings is not an object");
    for (const SettingField& field : setting_fields()) {
      const std::string name(field.name);
      if (!settings.contains(name)) continue;
      const nlohmann::json& entry = settings[name];
      // Through the settings' own parser, so that their ranges apply; a
      // number's shortest text reads back as exactly the same double.
      const std::string text =
          field.is_choice()
              ? stored_string(entry, "settings." + name)
              : format_number(stored_number(entry, "settings." + name, kSettingNumbers, false));
      apply_setting(job.settings, name, text);
    }
  }
  // The [generator] table as a job file writes it; a run stored before it was kept drew with the
  // defaults.
  if (json.contains("generator")) {
    job.generator = parse_generator_config(stored_string(json["generator"], "generator"),
                                           "the stored generator");
  }
  job.validate();
  return job;
}

}  // namespace

Job job_from_json(const nlohmann::json& json) {
  try {
    return read_stored_job(json);
  } catch (const InputError& e) {
    throw InputError(std::string("the stored job is not valid: ") + e.what());
  }
}

Problem make_problem(const Job& job) {
  Problem problem{Model(job.settings), {}, job.fitness, job.cvar_alpha};
  problem.constraints = job.constraints;
  for (const CaseSpec& c : job.cases) {
    problem.cases.push_back(make_case(c, job.settings));
    problem.case_models.push_back(
        c.settings.empty() ? std::nullopt : std::optional<Model>(case_settings(job.settings, c)));
  }
  return problem;
}

Job held_out_job(const Job& job, const std::vector<CaseSpec>& cases) {
  Job held_out = job;
  held_out.cases = cases;
  held_out.validation.clear();
  held_out.test.clear();
  held_out.resample = 0;  // held-out sets never resample
  return held_out;
}

int resample_epoch(const Job& job, int generation) {
  return job.resample == 0 ? 0 : generation / job.resample;
}

Job epoch_job(const Job& job, int epoch) {
  Job resampled = job;
  if (epoch == 0) return resampled;
  const auto word = static_cast<std::uint64_t>(epoch);
  for (CaseSpec& c : resampled.cases) {
    if (!c.drawn) continue;
    c = drawn_case(generate_workpiece(job.generator, Rng::epoch_seed(c.drawn->seed, word),
                                      c.drawn->index, job.settings),
                   *c.drawn, epoch);
  }
  return resampled;
}

std::unique_ptr<Optimizer> make_optimizer(const Job& job) {
  if (job.optimizer == OptimizerKind::cmaes) {
    CmaesConfig config = job.cmaes;
    config.gene_min = job.settings.gene_min;
    config.gene_max = job.settings.gene_max;
    return std::make_unique<CmaEs>(config, job.seed, table1_chromosomes());
  }
  EsConfig config = job.es;
  config.gene_min = job.settings.gene_min;
  config.gene_max = job.settings.gene_max;
  return std::make_unique<EvolutionStrategy>(config, job.seed, table1_chromosomes());
}

}  // namespace deburr
