#include "job.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>

#include <toml++/toml.h>

#include "core/input_error.hpp"
#include "core/numbers.hpp"
#include "core/text_file.hpp"
#include "optimizer/toml_text.hpp"

namespace deburr {

namespace {

// Each case is one more pass per chromosome: a thousand keep a generation of
// the default population within minutes.
constexpr std::size_t kMaxCases = 1000;

// One key of the job file that holds a number: its table, name, target, range
// and help. Integer targets must be written as TOML integers.
struct NumberKey {
  std::string_view table;  // "" for the top level
  std::string_view name;
  std::variant<int Job::*, double EsConfig::*, int EsConfig::*, int StopCriteria::*,
               int CmaesConfig::*, double CmaesConfig::*>
      target;
  double min;
  double max;
  std::string_view help;
};

const NumberKey kNumberKeys[] = {
    {"", "threads", &Job::threads, 0, 1024,
     "worker threads, per MPI rank; 0: OMP_NUM_THREADS, else one per core (results do not "
     "depend on it)"},
    {"es", "population", &EsConfig::population, 1, 100000,
     "individuals per generation (the first 10 from Table 1)"},
    {"es", "elite", &EsConfig::elite, 0, 100000,
     "best individuals copied unchanged (0: the paper, literally)"},
    {"es", "crossover_probability", &EsConfig::crossover_probability, 0, 1,
     "pc: chance a pair is crossed"},
    {"es", "mutation_probability", &EsConfig::mutation_probability, 0, 1,
     "chance each gene mutates"},
    {"es", "mutation_step", &EsConfig::mutation_step, 0, 1000,
     "a mutation adds U(-step, step) table units"},
    {"cmaes", "population", &CmaesConfig::lambda, 2, 100000,
     "samples per generation (lambda; 4 + floor(3 ln 34) = 14)"},
    {"cmaes", "sigma", &CmaesConfig::sigma, 1e-6, 1000, "initial step size [table units]"},
    {"stop", "max_generations", &StopCriteria::max_generations, 0, 1000000, "reproduction rounds"},
    {"stop", "stall_generations", &StopCriteria::stall_generations, 0, 1000000,
     "stop after this many rounds without a better best; 0: off"},
};

// "<name> = <value> is out of range: it must be in [<min>, <max>]", the one
// wording for a job file, a stored job and validation.
std::string out_of_range(const std::string& name, double value, double min, double max) {
  return name + " = " + format_number(value) + " is out of range: it must be in [" +
         format_number(min) + ", " + format_number(max) + "]";
}

std::string where(const std::string& source, const toml::node& node) {
  return source + ":" + std::to_string(node.source().begin.line);
}

std::string dotted(std::string_view table, std::string_view key) {
  return table.empty() ? std::string(key) : std::string(table) + "." + std::string(key);
}

// The struct of `job` that a member pointer of class C points into.
template <class C, class J>
auto& owner_of(J& job) {
  if constexpr (std::is_same_v<C, Job>) return job;
  if constexpr (std::is_same_v<C, EsConfig>) return job.es;
  if constexpr (std::is_same_v<C, StopCriteria>) return job.stop;
  if constexpr (std::is_same_v<C, CmaesConfig>) return job.cmaes;
}

// Calls `use` with the field of `job` that `key` names.
template <class J, class Use>
decltype(auto) with_field(J& job, const NumberKey& key, Use use) {
  return std::visit([&]<class T, class C>(
                        T C::*member) -> decltype(auto) { return use(owner_of<C>(job).*member); },
                    key.target);
}

void set_number(Job& job, const NumberKey& key, double value) {
  with_field(job, key, [&](auto& field) {
    field = static_cast<std::remove_reference_t<decltype(field)>>(value);
  });
}

double get_number(const Job& job, const NumberKey& key) {
  return with_field(job, key, [](const auto& field) { return static_cast<double>(field); });
}

bool is_integer_key(const NumberKey& key) {
  return !std::holds_alternative<double EsConfig::*>(key.target) &&
         !std::holds_alternative<double CmaesConfig::*>(key.target);
}

const NumberKey* find_number_key(std::string_view table, std::string_view name) {
  for (const NumberKey& key : kNumberKeys) {
    if (key.table == table && key.name == name) return &key;
  }
  return nullptr;
}

std::string key_list(std::string_view table, std::initializer_list<std::string_view> extra) {
  std::string list;
  for (std::string_view name : extra) list += (list.empty() ? "" : ", ") + std::string(name);
  for (const NumberKey& key : kNumberKeys) {
    if (key.table == table) list += (list.empty() ? "" : ", ") + std::string(key.name);
  }
  return list;
}

// A number from `node`, range-checked against [min, max].
double read_number(const toml::node& node, const std::string& name, double min, double max,
                   bool integer, const std::string& source) {
  std::optional<double> value;
  if (integer) {
    if (node.is_integer()) value = static_cast<double>(*node.value<std::int64_t>());
  } else if (node.is_integer() || node.is_floating_point()) {
    value = node.value<double>();
  }
  if (!value) {
    throw InputError(where(source, node) + ": " + name + " must be " +
                     (integer ? "a whole number" : "a number"));
  }
  if (!(*value >= min && *value <= max)) {
    throw InputError(where(source, node) + ": " + out_of_range(name, *value, min, max));
  }
  return *value;
}

std::string read_string(const toml::node& node, const std::string& name,
                        const std::string& source) {
  std::optional<std::string> value = node.value<std::string>();
  if (!value) throw InputError(where(source, node) + ": " + name + " must be a string");
  return *value;
}

void read_top_level(Job& job, const toml::table& root, const std::string& source,
                    const std::filesystem::path& base_dir, ProfileFiles profiles) {
  for (auto&& [key, node] : root) {
    const std::string name(key.str());
    if (node.is_table()) {
      if (name != "es" && name != "cmaes" && name != "stop" && name != "settings") {
        throw InputError(where(source, node) + ": unknown table [" + name +
                         "]; the tables are [es], [cmaes], [stop] and [settings]");
      }
      continue;
    }
    if (name == "name") {
      job.name = read_string(node, name, source);
    } else if (name == "seed") {
      job.seed = static_cast<std::uint64_t>(read_number(node, name, 0, kMaxSeed, true, source));
    } else if (name == "optimizer") {
      job.optimizer = read_string(node, name, source);
      if (job.optimizer != "es" && job.optimizer != "cmaes") {
        throw InputError(where(source, node) + ": optimizer '" + job.optimizer +
                         "' is not known; use \"es\" or \"cmaes\"");
      }
    } else if (name == "backend") {
      const std::string backend = read_string(node, name, source);
      if (!parse_backend(backend)) {
        throw InputError(where(source, node) + ": backend '" + backend +
                         "' is not known; use \"auto\", \"threads\" or \"mpi\"");
      }
      job.backend = *parse_backend(backend);
    } else if (name == "fitness") {
      std::string fitness = read_string(node, name, source);
      if (fitness != "mean" && fitness != "min") {
        throw InputError(where(source, node) + ": fitness must be \"mean\" or \"min\", not \"" +
                         fitness + "\"");
      }
      job.fitness = fitness == "mean" ? Aggregation::mean : Aggregation::min;
    } else if (name == "cases") {
      const toml::array* list = node.as_array();
      if (list == nullptr || list->empty()) {
        throw InputError(where(source, node) +
                         ": cases must be a non-empty list, e.g. cases = [\"case1\", \"case2\"]");
      }
      job.cases.clear();
      for (const toml::node& item : *list) {
        const std::string case_name = read_string(item, "each case", source);
        const auto builtins = builtin_case_names();
        if (profiles == ProfileFiles::refused &&
            std::find(builtins.begin(), builtins.end(), case_name) == builtins.end()) {
          throw InputError(where(source, item) + ": case '" + case_name +
                           "' is not built in, and profile files are not read for this job: use "
                           "case1, case2 or case3, or submit it with deburr submit");
        }
        job.cases.push_back(case_spec(case_name, base_dir));
      }
    } else if (const NumberKey* number = find_number_key("", name)) {
      set_number(
          job, *number,
          read_number(node, name, number->min, number->max, is_integer_key(*number), source));
    } else if (find_setting(name) != nullptr) {
      throw InputError(where(source, node) + ": '" + name +
                       "' is a model setting: put it under [settings]");
    } else {
      throw InputError(where(source, node) + ": unknown key '" + name +
                       "'; the top-level keys are " +
                       key_list("", {"name", "seed", "optimizer", "backend", "fitness", "cases"}) +
                       ", and the tables [es], [cmaes], [stop], [settings]");
    }
  }
}

void read_table(Job& job, const toml::table& table, std::string_view table_name,
                const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    if (table_name == "stop" && name == "target_score") {
      job.stop.target_score = read_number(node, "stop.target_score", -1e300, 1e300, false, source);
    } else if (const NumberKey* number = find_number_key(table_name, name)) {
      set_number(job, *number,
                 read_number(node, dotted(table_name, name), number->min, number->max,
                             is_integer_key(*number), source));
    } else {
      throw InputError(
          where(source, node) + ": unknown key '" + name + "' in [" + std::string(table_name) +
          "]; the keys are " +
          key_list(table_name, table_name == "stop"
                                   ? std::initializer_list<std::string_view>{"target_score"}
                                   : std::initializer_list<std::string_view>{}));
    }
  }
}

void read_settings(Job& job, const toml::table& table, const std::string& source) {
  for (auto&& [key, node] : table) {
    const std::string name(key.str());
    const SettingField* field = find_setting(name);
    if (field == nullptr) {
      throw InputError(where(source, node) + ": unknown setting '" + name +
                       "' in [settings]; run 'deburr settings' for the list");
    }
    const std::string value = field->is_choice()
                                  ? read_string(node, "settings." + name, source)
                                  : format_number(read_number(node, "settings." + name, -1e300,
                                                              1e300, field->is_integer(), source));
    try {
      apply_setting(job.settings, name, value);
    } catch (const InputError& e) {
      throw InputError(where(source, node) + ": " + e.what());
    }
  }
}

}  // namespace

CaseSpec case_spec(const std::string& name, const std::filesystem::path& base_dir) {
  for (std::string_view builtin : builtin_case_names()) {
    if (builtin == name) return {name, ""};
  }
  std::filesystem::path path =
      std::filesystem::path(name).is_absolute() ? std::filesystem::path(name) : base_dir / name;
  std::error_code error;  // a name too long for a path is no file either
  if (!std::filesystem::exists(path, error)) {
    throw InputError("unknown case '" + name +
                     "': use case1, case2, case3 or the path of a profile CSV file");
  }
  return {name, read_text_file(path, "profile")};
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

void Job::validate() const {
  settings.validate();
  if (optimizer != "es" && optimizer != "cmaes") {
    throw InputError("optimizer '" + optimizer + "' is not known; use \"es\" or \"cmaes\"");
  }
  if (seed > kMaxSeed) {
    throw InputError(out_of_range("seed", static_cast<double>(seed), 0, kMaxSeed));
  }
  // Stored as JSON, which holds only UTF-8 text.
  if (!is_utf8(name)) throw InputError("the run name is not UTF-8 text");
  if (cases.empty()) throw InputError("a job needs at least one case");
  if (cases.size() > kMaxCases) {
    throw InputError("a job has at most " + std::to_string(kMaxCases) + " cases, not " +
                     std::to_string(cases.size()));
  }
  for (const CaseSpec& c : cases) {
    if (!is_utf8(c.name)) throw InputError("a case name is not UTF-8 text");
    if (!is_utf8(c.profile_csv)) {
      throw InputError("profile '" + c.name + "' is not UTF-8 text: save it as UTF-8");
    }
  }
  if (es.elite > es.population) {
    throw InputError("es.elite = " + std::to_string(es.elite) +
                     " must not exceed es.population = " + std::to_string(es.population));
  }
  for (const NumberKey& key : kNumberKeys) {
    double value = get_number(*this, key);
    if (!(value >= key.min && value <= key.max)) {
      throw InputError(out_of_range(dotted(key.table, key.name), value, key.min, key.max));
    }
  }
}

toml::table parse_toml_text(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw InputError(source + ":" + std::to_string(e.source().begin.line) + ": " +
                     std::string(e.description()));
  }
}

Job parse_job_toml(std::string_view text, const std::string& source,
                   const std::filesystem::path& base_dir, ProfileFiles profiles) {
  const toml::table root = parse_toml_text(text, source);
  Job job;
  read_top_level(job, root, source, base_dir, profiles);
  if (const toml::table* es = root["es"].as_table()) read_table(job, *es, "es", source);
  if (const toml::table* cmaes = root["cmaes"].as_table()) read_table(job, *cmaes, "cmaes", source);
  if (const toml::table* stop = root["stop"].as_table()) read_table(job, *stop, "stop", source);
  if (const toml::table* settings = root["settings"].as_table())
    read_settings(job, *settings, source);
  try {
    job.validate();
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return job;
}

std::string job_toml(const Job& job) {
  std::string out;
  out += "# deburr training job. Every key is optional: a key left out takes its default.\n";
  out += "# The defaults together are the paper's job (case1, the ten Table-1 chromosomes,\n";
  out += "# 100 generations of the evolution strategy) scored by the finished line. For the\n";
  out += "# paper's own score, set objective = \"paper\" under [settings].\n\n";
  out += fmt::format("{:<24}# a label for the run\n", "name = \"" + job.name + "\"");
  out += "seed = " + std::to_string(job.seed) +
         "                 # the same seed gives the same run\n";
  out += "optimizer = \"es\"        # \"es\": the paper's evolution strategy; \"cmaes\": CMA-ES\n";
  out += fmt::format(
      "{:<24}# \"auto\": MPI under mpirun/srun with more than one rank, else \"threads\"; or "
      "\"mpi\"\n",
      "backend = \"" + std::string(backend_name(job.backend)) + "\"");
  out +=
      "cases = [\"case1\"]       # built-in case1/case2/case3 or profile CSV paths (relative to "
      "this file)\n";
  out += "fitness = \"mean\"        # over several cases: \"mean\" or \"min\" of their scores\n";
  auto number_lines = [&](std::string_view table) {
    for (const NumberKey& key : kNumberKeys) {
      if (key.table != table) continue;
      std::string line = std::string(key.name) + " = " + format_number(get_number(job, key));
      out += fmt::format("{:<32}# {}\n", line, key.help);
    }
  };
  number_lines("");
  out += "\n[es]\n";
  number_lines("es");
  out += "\n[cmaes]                         # used with optimizer = \"cmaes\"\n";
  number_lines("cmaes");
  out += "\n[stop]\n";
  number_lines("stop");
  out += fmt::format("{:<32}# stop once the best score reaches this; omit for none\n",
                     "# target_score = 25.0");
  out += "\n[settings]\n# The model, the rule base and the score (SPEC defaults).\n";
  for (const SettingField& field : setting_fields()) {
    const std::string value = setting_text(job.settings, field);
    std::string line = std::string(field.name) + " = ";
    if (field.is_choice()) {
      line += "\"" + value + "\"";
    } else if (!field.is_integer() && value.find_first_of(".e") == std::string::npos) {
      line += value + ".0";  // keep it a TOML float
    } else {
      line += value;
    }
    out += fmt::format("{:<32}# {}\n", line, field.help);
  }
  return out;
}

nlohmann::json job_to_json(const Job& job) {
  nlohmann::json json;
  json["name"] = job.name;
  json["seed"] = job.seed;
  json["threads"] = job.threads;
  json["backend"] = std::string(backend_name(job.backend));
  json["optimizer"] = job.optimizer;
  json["fitness"] = std::string(aggregation_name(job.fitness));
  for (const CaseSpec& c : job.cases) {
    nlohmann::json entry = {{"name", c.name}};
    if (!c.profile_csv.empty()) entry["profile_csv"] = c.profile_csv;
    json["cases"].push_back(entry);
  }
  for (const NumberKey& key : kNumberKeys) {
    if (key.table.empty()) continue;
    const double value = get_number(job, key);
    json[std::string(key.table)][std::string(key.name)] =
        is_integer_key(key) ? nlohmann::json(static_cast<std::int64_t>(value))
                            : nlohmann::json(value);
  }
  json["stop"]["target_score"] =
      job.stop.target_score ? nlohmann::json(*job.stop.target_score) : nlohmann::json(nullptr);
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
  return json;
}

namespace {

// The number a stored job holds under `name`, checked against [min, max]
// (and for a whole number) before any conversion, since resume trusts
// nothing it reads back.
double stored_number(const nlohmann::json& entry, const std::string& name, double min, double max,
                     bool integer) {
  if (!entry.is_number()) throw InputError(name + " is not a number");
  const double value = entry.get<double>();
  if (!(value >= min && value <= max)) {
    throw InputError(out_of_range(name, value, min, max));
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

Job read_stored_job(const nlohmann::json& json) {
  if (!json.is_object()) throw InputError("it is not a JSON object");
  // A key missing from a run stored by an older version keeps its default.
  Job job;
  if (json.contains("name")) job.name = stored_string(json["name"], "name");
  if (json.contains("seed")) {
    job.seed = static_cast<std::uint64_t>(stored_number(json["seed"], "seed", 0, kMaxSeed, true));
  }
  if (json.contains("optimizer")) job.optimizer = stored_string(json["optimizer"], "optimizer");
  if (json.contains("backend")) {
    const std::string backend = stored_string(json["backend"], "backend");
    if (!parse_backend(backend)) throw InputError("backend '" + backend + "' is not known");
    job.backend = *parse_backend(backend);
  }
  if (json.contains("fitness")) {
    const std::string fitness = stored_string(json["fitness"], "fitness");
    if (fitness != "mean" && fitness != "min") {
      throw InputError("fitness '" + fitness + "' is neither mean nor min");
    }
    job.fitness = fitness == "min" ? Aggregation::min : Aggregation::mean;
  }
  if (json.contains("cases")) {
    if (!json["cases"].is_array()) throw InputError("cases is not a list");
    job.cases.clear();
    for (const nlohmann::json& entry : json["cases"]) {
      if (!entry.is_object() || !entry.contains("name")) {
        throw InputError("a case has no name");
      }
      CaseSpec c{stored_string(entry["name"], "a case's name"), ""};
      if (entry.contains("profile_csv")) {
        c.profile_csv = stored_string(entry["profile_csv"], "case " + c.name + "'s profile");
      }
      job.cases.push_back(std::move(c));
    }
  }
  for (const NumberKey& key : kNumberKeys) {
    const std::string table(key.table), name(key.name);
    const nlohmann::json* holder = &json;  // a top-level key, or one in its table
    if (!table.empty()) holder = json.contains(table) ? &json[table] : nullptr;
    if (holder == nullptr || !holder->is_object() || !holder->contains(name)) continue;
    set_number(
        job, key,
        stored_number((*holder)[name], dotted(table, name), key.min, key.max, is_integer_key(key)));
  }
  if (json.contains("stop") && json["stop"].is_object() && json["stop"].contains("target_score") &&
      !json["stop"]["target_score"].is_null()) {
    job.stop.target_score =
        stored_number(json["stop"]["target_score"], "stop.target_score", -1e300, 1e300, false);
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
              : format_number(stored_number(entry, "settings." + name, -1e300, 1e300, false));
      apply_setting(job.settings, name, text);
    }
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

std::string_view backend_name(Backend backend) {
  switch (backend) {
    case Backend::automatic:
      return "auto";
    case Backend::threads:
      return "threads";
    case Backend::mpi:
      return "mpi";
  }
  return "?";
}

std::optional<Backend> parse_backend(std::string_view name) {
  for (Backend b : {Backend::automatic, Backend::threads, Backend::mpi}) {
    if (backend_name(b) == name) return b;
  }
  return std::nullopt;
}

Problem make_problem(const Job& job) {
  Problem problem{Model(job.settings), {}, job.fitness};
  for (const CaseSpec& c : job.cases) {
    problem.cases.push_back(c.profile_csv.empty()
                                ? make_builtin_case(c.name, job.settings)
                                : parse_profile_case(c.profile_csv, c.name, job.settings));
  }
  return problem;
}

std::unique_ptr<Optimizer> make_optimizer(const Job& job) {
  if (job.optimizer == "cmaes") {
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
