#include "optimizer/job.hpp"

#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "core/input_error.hpp"
#include "optimizer/random.hpp"
#include "optimizer/training.hpp"
#include "support/run_command.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

std::string job_file_error(const std::string& toml) {
  try {
    parse_job_toml(toml, "job.toml", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(JobFile, DefaultJobFileParsesBackToTheDefaultJob) {
  Job parsed = parse_job_toml(job_toml(), "default.toml", ".");
  EXPECT_EQ(job_to_json(parsed), job_to_json(Job{}));
}

// The TOML line `key = value` with the value changed to another that the job
// accepts, and the new value as JSON; nothing for keys that are not scalars.
std::optional<std::pair<std::string, nlohmann::json>> changed_line(const std::string& table,
                                                                   const std::string& line) {
  const std::string key = line.substr(0, line.find(' '));
  std::string value = line.substr(line.find('=') + 2);
  value = value.substr(0, value.find(' '));
  if (key == "cases") return std::nullopt;
  if (value.front() == '"') {
    const std::map<std::string, std::string> other = {{"name", "other"},
                                                      {"optimizer", "cmaes"},
                                                      {"backend", "mpi"},
                                                      {"fitness", "min"},
                                                      {"objective", "paper"}};
    return std::pair{key + " = \"" + other.at(key) + "\"", nlohmann::json(other.at(key))};
  }
  const bool integer = value.find_first_of(".e") == std::string::npos;
  const double v = std::stod(value);
  for (double candidate : {v + 1, v * 1.01, v * 0.99, v - 1, v + 1e-3, v - 1e-3}) {
    const std::string text = integer ? std::to_string(static_cast<long long>(candidate))
                                     : fmt::format("{:.17g}", candidate);
    if (candidate == v || (integer && candidate != std::floor(candidate))) continue;
    const std::string toml =
        (table.empty() ? "" : "[" + table + "]\n") + key + " = " +
        (integer || text.find_first_of(".e") != std::string::npos ? text : text + ".0");
    try {
      parse_job_toml(toml, "job.toml", ".");
      return std::pair{toml, integer ? nlohmann::json(static_cast<long long>(candidate))
                                     : nlohmann::json(candidate)};
    } catch (const InputError&) {
      // out of range or contradicting another value: try the next
    }
  }
  return std::nullopt;
}

TEST(JobFile, EveryPrintedKeyChangedShowsInTheStoredJob) {
  std::istringstream lines(job_toml());
  std::string line, table;
  int changed = 0;
  while (std::getline(lines, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      table = line.substr(1, line.find(']') - 1);
      continue;
    }
    const std::string key = line.substr(0, line.find(' '));
    const auto change = changed_line(table, line);
    if (!change) {
      // resample needs a drawn set beside it (key_tables_test.cpp gives it one).
      EXPECT_TRUE(key == "cases" || key == "resample")
          << "no other value found for " << table << "." << key;
      continue;
    }
    const auto& [toml, value] = *change;
    const std::string text =
        toml.find('\n') == std::string::npos && !table.empty() ? "[" + table + "]\n" + toml : toml;
    const nlohmann::json stored = job_to_json(parse_job_toml(text, "job.toml", "."));
    const nlohmann::json& field = table.empty() ? stored[key] : stored[table][key];
    EXPECT_EQ(field, value) << text;
    EXPECT_NE(stored, job_to_json(Job{})) << text;
    // Read back as resume reads it, the job is the same.
    EXPECT_EQ(job_to_json(job_from_json(stored)), stored) << text;
    ++changed;
  }
  EXPECT_GT(changed, 60);
}

TEST(JobFile, CmaesPopulationAndSigmaChangeTheRun) {
  const Job job = parse_job_toml(
      "optimizer = \"cmaes\"\n[cmaes]\npopulation = 6\nsigma = 0.5\n[stop]\nmax_generations = 1\n",
      "job.toml", ".");
  EXPECT_EQ(job_to_json(job)["cmaes"]["population"], 6);
  EXPECT_EQ(job_to_json(job)["cmaes"]["sigma"], 0.5);
  std::unique_ptr<Optimizer> cmaes = make_optimizer(job);
  const Problem problem = make_problem(job);
  ThreadPoolEvaluator evaluator(problem, 1);
  Trainer trainer(*cmaes, evaluator, problem, job.stop);
  struct Last : GenerationObserver {
    GenerationRecord record;
    void on_generation(const GenerationRecord& r) override { record = r; }
  } last;
  GenerationObserver* observers[] = {&last};
  std::atomic<bool> interrupt{false};
  trainer.run(observers, interrupt);
  EXPECT_EQ(last.record.generation, 1);
  EXPECT_EQ(last.record.population.size(), 6u);  // lambda = 6, not the default 14
  // sigma 0.5: the samples lie near the mean (the best Table-1 chromosome).
  double largest = 0;
  for (const Genes& g : last.record.population) {
    for (int i = 0; i < kGeneCount; ++i) {
      largest = std::max(largest, std::abs(g[i] - table1_chromosome(3)[i]));
    }
  }
  EXPECT_LT(largest, 0.5 * 6);
}

TEST(JobFile, ValuesAreRead) {
  Job job = parse_job_toml(
      "name = \"wide\"\nseed = 7\ncases = [\"case2\", \"case3\"]\nfitness = \"min\"\n"
      "threads = 2\n[es]\npopulation = 30\nelite = 2\ncrossover_probability = 0.8\n"
      "[stop]\nmax_generations = 5\ntarget_score = 31.5\nstall_generations = 3\n"
      "[settings]\nkb = 2e-4\nsoftness = 0\nmax_count = 800\n",
      "job.toml", ".");
  EXPECT_EQ(job.name, "wide");
  EXPECT_EQ(job.seed, 7u);
  ASSERT_EQ(job.cases.size(), 2u);
  EXPECT_EQ(job.cases[1].name, "case3");
  EXPECT_EQ(job.fitness, Aggregation::min);
  EXPECT_EQ(job.threads, 2);
  EXPECT_EQ(job.es.population, 30);
  EXPECT_EQ(job.es.elite, 2);
  EXPECT_EQ(job.es.crossover_probability, 0.8);
  EXPECT_EQ(job.stop.max_generations, 5);
  EXPECT_EQ(job.stop.target_score, 31.5);
  EXPECT_EQ(job.stop.stall_generations, 3);
  EXPECT_EQ(job.settings.kb, 2e-4);
  EXPECT_EQ(job.settings.softness, 0);
  EXPECT_EQ(job.settings.max_count, 800);
  EXPECT_EQ(job.settings.objective, Objective::line);  // the default
  // Stored and read back, it is the same job.
  EXPECT_EQ(job_to_json(job_from_json(job_to_json(job))), job_to_json(job));
}

TEST(JobFile, ConstraintsAreReadStoredAndCheckedAgainstTheLowestScore) {
  const Job job = parse_job_toml("[constraints]\nburr_left = 0.2\ngouge = 0\n", "job.toml", ".");
  EXPECT_EQ(job.constraints.burr_left, 0.2);
  EXPECT_EQ(job.constraints.gouge, 0.0);
  EXPECT_FALSE(job.constraints.max_force);
  const nlohmann::json stored = job_to_json(job);
  EXPECT_TRUE(stored["constraints"]["max_force"].is_null());
  EXPECT_EQ(job_to_json(job_from_json(stored)), stored);
  EXPECT_EQ(job_file_error("[constraints]\nburr = 0.2\n"),
            "job.toml:2: unknown key 'burr' in [constraints]; the keys are burr_left, gouge, "
            "max_force, removed");
  EXPECT_EQ(
      job_file_error("[constraints]\ngouge = 0.1\n[settings]\np3_gouge = 300\n"),
      "job.toml: [constraints] ranks infeasible individuals below a fitness of -1e+06, "
      "but these settings allow scores down to -81725434.31180276: lower settings.p3_gouge or "
      "settings.W1, or leave out [constraints]");
  // Without constraints the same settings are a valid job.
  EXPECT_EQ(job_file_error("[settings]\np3_gouge = 300\n"), "");
}

TEST(JobFile, TheObjectiveIsANameInTheFileAndInTheStoredJob) {
  EXPECT_NE(job_toml().find("objective = \"line\""), std::string::npos);
  Job job = parse_job_toml("[settings]\nobjective = \"paper\"\n", "job.toml", ".");
  EXPECT_EQ(job.settings.objective, Objective::paper);
  EXPECT_EQ(job_to_json(job)["settings"]["objective"], "paper");
  EXPECT_EQ(job_from_json(job_to_json(job)).settings.objective, Objective::paper);
  EXPECT_EQ(job_from_json(job_to_json(Job{})).settings.objective, Objective::line);
  EXPECT_EQ(job_file_error("[settings]\nobjective = \"fast\"\n")
                .rfind("job.toml:2: setting objective = 'fast' is not one of its choices: "
                       "line | paper",
                       0),
            0u);
  EXPECT_EQ(job_file_error("objective = \"paper\"\n")
                .rfind("job.toml:1: 'objective' is a model setting: put it under [settings]", 0),
            0u);
  EXPECT_EQ(job_file_error("[settings]\nobjective = 1\n")
                .rfind("job.toml:2: settings.objective must be a string", 0),
            0u);
}

TEST(JobFile, NewRunsNeedANameThatIsNotARunIdButStoredOnesKeepTheirs) {
  EXPECT_THROW(validate_new_run_name("2024"), InputError);
  EXPECT_THROW(validate_new_run_name(""), InputError);
  EXPECT_NO_THROW(validate_new_run_name("run 2024"));
  nlohmann::json stored = job_to_json(Job{});
  stored["name"] = "2024";  // accepted by an older version
  EXPECT_EQ(job_from_json(stored).name, "2024");
}

TEST(JobFile, AJobStoredBeforeTheObjectiveExistedIsAPaperJob) {
  nlohmann::json old = job_to_json(Job{});
  old["settings"].erase("objective");
  old["settings"].erase("p3_line");
  const Job job = job_from_json(old);
  EXPECT_EQ(job.settings.objective, Objective::paper);
  EXPECT_EQ(job.settings.p3_line, Settings{}.p3_line);
}

TEST(JobFile, AJobStoredByAnOlderVersionReadsWithDefaultsForNewKeys) {
  nlohmann::json old = job_to_json(Job{});
  old.erase("threads");
  old["es"].erase("mutation_step");
  old["settings"].erase("tol");
  old["settings"]["kb"] = 3e-4;
  old.erase("cvar_alpha");
  Job job = job_from_json(old);
  EXPECT_EQ(job.cvar_alpha, 0.2);
  EXPECT_EQ(job.es.mutation_step, EsConfig{}.mutation_step);
  EXPECT_EQ(job.settings.tol, Settings{}.tol);
  EXPECT_EQ(job.settings.kb, 3e-4);
}

// Resume trusts the stored job: each of these (found by fuzzing) once
// escaped as a JSON library error or converted an out-of-range number.
TEST(JobFile, AStoredJobOfTheWrongShapeIsAnInputError) {
  const std::map<std::string, std::string> cases = {
      {R"({"name": []})", "name is not a string"},
      {R"({"cases": [{"2ame": "case2"}]})", "a case has no name"},
      {R"({"cases": "case1"})", "cases is not a list"},
      {R"({"es": {"population": 1e10}})", "es.population = 1e+10 is out of range"},
      {R"({"es": {"population": 2.5}})", "es.population = 2.5 is not a whole number"},
      {R"({"threads": -1})", "threads = -1 is out of range"},
      {R"({"settings": {"max_count": 1e10}})", "setting max_count = 1e+10 is out of range"},
      {R"({"settings": {"kb": "x"}})", "settings.kb is not a number"},
      {R"({"settings": {"objective": 3}})", "settings.objective is not a string"},
      {R"({"seed": 1e300})", "seed = 1e+300 is out of range"},
      {R"({"seed": -1})", "seed = -1 is out of range"},
      {R"({"optimizer": "pso"})", "optimizer 'pso' is not known"},
      {R"({"fitness": "max"})",
       "fitness 'max' is not known; fitness must be \"mean\", \"min\" or \"cvar\""},
      {R"({"cvar_alpha": 0})", "cvar_alpha = 0 is out of range: it must be in (0, 1]"},
      {R"({"cvar_alpha": 1.5})", "cvar_alpha = 1.5 is out of range: it must be in (0, 1]"},
      {R"({"cvar_alpha": "x"})", "cvar_alpha is not a number"},
      {R"([1, 2])", "it is not a JSON object"},
  };
  for (const auto& [text, message] : cases) {
    try {
      job_from_json(nlohmann::json::parse(text));
      ADD_FAILURE() << text << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("the stored job is not valid: " + message),
                std::string::npos)
          << text << ": " << e.what();
    }
  }
}

// cvar_alpha is a share of the cases in (0, 1]: open at 0, where no case at
// all would be averaged, closed at 1, every case.
TEST(JobFile, CvarAlphaIsReadStoredAndGivenToTheProblem) {
  const Job job = parse_job_toml("fitness = \"cvar\"\ncvar_alpha = 0.5\n", "job.toml", ".");
  EXPECT_EQ(job.fitness, Aggregation::cvar);
  EXPECT_EQ(job.cvar_alpha, 0.5);
  EXPECT_EQ(job_to_json(job)["fitness"], "cvar");
  EXPECT_EQ(job_to_json(job)["cvar_alpha"], 0.5);
  EXPECT_EQ(job_from_json(job_to_json(job)).cvar_alpha, 0.5);
  const Problem problem = make_problem(job);
  EXPECT_EQ(problem.aggregation, Aggregation::cvar);
  EXPECT_EQ(problem.cvar_alpha, 0.5);
  EXPECT_EQ(Job{}.cvar_alpha, 0.2);
  EXPECT_NE(job_toml().find("\ncvar_alpha = 0.2 "), std::string::npos);
  // Both ends: 1 is every case, the smallest share one case.
  EXPECT_EQ(parse_job_toml("cvar_alpha = 1\n", "job.toml", ".").cvar_alpha, 1);
  EXPECT_EQ(parse_job_toml("cvar_alpha = 1e-300\n", "job.toml", ".").cvar_alpha, 1e-300);
}

TEST(JobFile, ACvarAlphaOutsideZeroToOneIsRefusedInOneLine) {
  for (const std::string value : {"0", "0.0", "-1", "1.5", "-0.0", "nan", "inf"}) {
    EXPECT_EQ(job_file_error("cvar_alpha = " + value + "\n"),
              "job.toml:1: cvar_alpha = " + format_number(std::stod(value)) +
                  " is out of range: it must be in (0, 1]")
        << value;
  }
  EXPECT_EQ(job_file_error("cvar_alpha = \"x\"\n"), "job.toml:1: cvar_alpha must be a number");
  Job job;
  job.cvar_alpha = 0;
  EXPECT_THROW(job.validate(), InputError);
}

TEST(JobFile, TextThatJsonCannotHoldIsRefused) {
  Job job;
  job.name = "caf\xe9";  // Latin-1
  EXPECT_THROW(job.validate(), InputError);
  job = Job{};
  job.cases = {{"latin1.csv", "x2,H\xf6he\n0,0\n0.05,0\n"}};
  EXPECT_THROW(job.validate(), InputError);
  job.cases = {{"utf8.csv", "x2,H\xc3\xb6he\n0,0\n0.05,0\n"}};
  EXPECT_NO_THROW(job.validate());
  EXPECT_NO_THROW(job_to_json(job).dump());
}

TEST(JobFile, ACaseNameTooLongForAPathIsAnUnknownCase) {
  EXPECT_NE(job_file_error("cases = [\"" + std::string(300, 'a') + "\"]\n").find("unknown case"),
            std::string::npos);
}

TEST(JobFile, ProfileCasesAreReadRelativeToTheJobFile) {
  std::string dir = test::temp_dir();
  test::write_file(dir + "/burr.csv", "0.005,0\n0.025,0.002\n0.045,0\n");
  Job job = parse_job_toml("cases = [\"burr.csv\", \"case1\"]\n", dir + "/job.toml", dir);
  ASSERT_EQ(job.cases.size(), 2u);
  EXPECT_EQ(job.cases[0].name, "burr.csv");
  EXPECT_NE(job.cases[0].profile_csv.find("0.025,0.002"), std::string::npos);
  Problem problem = make_problem(job);
  EXPECT_EQ(problem.case_count(), 2);
  std::filesystem::remove_all(dir);
}

TEST(JobFile, BadFilesNameTheKeyAndLine) {
  EXPECT_EQ(job_file_error("name = \"x\"\nbogus = 1\n").rfind("job.toml:2: unknown key 'bogus'", 0),
            0u);
  EXPECT_EQ(job_file_error("[es]\n\npopulaton = 5\n")
                .rfind("job.toml:3: unknown key 'populaton' in [es]", 0),
            0u);
  EXPECT_EQ(
      job_file_error("[evolution]\nx = 1\n").rfind("job.toml:1: unknown table [evolution]", 0), 0u);
  EXPECT_EQ(job_file_error("[es]\npopulation = -3\n")
                .rfind("job.toml:2: es.population = -3 is out of range", 0),
            0u);
  EXPECT_EQ(job_file_error("[es]\npopulation = 2.5\n")
                .rfind("job.toml:2: es.population must be a whole number", 0),
            0u);
  EXPECT_EQ(job_file_error("seed = \"abc\"\n").rfind("job.toml:1: seed must be a whole number", 0),
            0u);
  EXPECT_EQ(job_file_error("[settings]\nsoftness = 3\n")
                .rfind("job.toml:2: setting softness = 3 is out of range", 0),
            0u);
  EXPECT_EQ(job_file_error("\n[settings]\nkbb = 3\n").rfind("job.toml:3: unknown setting 'kbb'", 0),
            0u);
  EXPECT_EQ(job_file_error("cases = []\n").rfind("job.toml:1: cases must be a non-empty list", 0),
            0u);
  EXPECT_NE(job_file_error("cases = [\"case7\"]\n").find("unknown case 'case7'"),
            std::string::npos);
  EXPECT_EQ(job_file_error("fitness = \"max\"\n")
                .rfind("job.toml:1: fitness 'max' is not known; fitness must be", 0),
            0u);
  EXPECT_EQ(
      job_file_error("optimizer = \"pso\"\n").rfind("job.toml:1: optimizer 'pso' is not known", 0),
      0u);
  EXPECT_EQ(job_file_error("name = \n").rfind("job.toml:1: ", 0), 0u);  // TOML syntax
  EXPECT_NE(
      job_file_error("[es]\npopulation = 4\nelite = 5\n").find("es.elite = 5 must not exceed"),
      std::string::npos);
}

// A resampling job: a fixed case, a drawn set of two and a validation set.
Job resampling_job() {
  return parse_job_toml(
      "cases = [\"case1\", { generate = 2, seed = 11 }]\nvalidation = [\"case2\"]\n"
      "resample = 3\n",
      "job.toml", ".");
}

// Epoch 0 is the job's own set; a later epoch draws each drawn case afresh
// (another profile and settings, named by its epoch), keeps the fixed case
// and the held-out sets, and reads back from the stored job as it was drawn.
TEST(Resample, EachEpochDrawsTheDrawnCasesAfreshAndKeepsEveryOtherCase) {
  const Job job = resampling_job();
  EXPECT_EQ(resample_epoch(job, 2), 0);
  EXPECT_EQ(resample_epoch(job, 3), 1);
  EXPECT_EQ(resample_epoch(job, 7), 2);
  EXPECT_EQ(job_to_json(epoch_job(job, 0)), job_to_json(job));
  const Job first = epoch_job(job, 1), second = epoch_job(job, 2);
  ASSERT_EQ(first.cases.size(), 3u);
  EXPECT_EQ(first.cases[0], job.cases[0]);
  EXPECT_EQ(first.validation, job.validation);
  for (std::size_t c = 1; c < 3; ++c) {
    SCOPED_TRACE(c);
    EXPECT_TRUE(job.cases[c].name.starts_with("seed11/w000")) << job.cases[c].name;
    EXPECT_TRUE(first.cases[c].name.starts_with("seed11/e1/w000")) << first.cases[c].name;
    EXPECT_EQ(first.cases[c].drawn, job.cases[c].drawn);
    EXPECT_NE(first.cases[c].profile_csv, job.cases[c].profile_csv);
    EXPECT_NE(first.cases[c].settings, job.cases[c].settings);
    EXPECT_NE(second.cases[c].profile_csv, first.cases[c].profile_csv);
  }
  const Job stored = job_from_json(job_to_json(job));
  EXPECT_EQ(job_to_json(epoch_job(stored, 1)), job_to_json(first));
}

// Epoch e's workpiece i of seed S comes from a seed no job can give (above
// 2^53 - 1), and so is workpiece i of no other set; epoch 0's is S itself.
TEST(Resample, AnEpochsSeedIsNoSetsSeed) {
  EXPECT_EQ(Rng::epoch_seed(11, 0), 11u);
  std::set<std::uint64_t> seen;
  for (std::uint64_t seed : std::initializer_list<std::uint64_t>{0, 11, 12, kMaxSeed}) {
    for (std::uint64_t epoch = 1; epoch <= 50; ++epoch) {
      const std::uint64_t drawn = Rng::epoch_seed(seed, epoch);
      EXPECT_GT(drawn, kMaxSeed);
      EXPECT_TRUE(seen.insert(drawn).second) << seed << " " << epoch;
    }
  }
}

// The generator a drawn set was drawn with is stored with the job, so that
// a later epoch is drawn with it too; a job that draws writes it into its job
// file, which reads back as the same job.
TEST(Resample, TheGeneratorIsStoredAndWrittenWithADrawnSet) {
  const Job job = parse_job_toml(
      "cases = [{ generate = 2, seed = 4 }]\nresample = 1\n[generator]\nheight = [1e-3, 2e-3]\n",
      "job.toml", ".");
  EXPECT_EQ(job.generator.height, (Range{1e-3, 2e-3}));
  EXPECT_EQ(job_from_json(job_to_json(job)).generator, job.generator);
  EXPECT_EQ(job_to_json(parse_job_toml(job_toml(job), "job.toml", ".")), job_to_json(job));
  EXPECT_EQ(job_toml().find("[generator]"), std::string::npos);  // a job that draws none
}

// The shipped robust job (jobs/robust.toml, named in the README) parses and
// is accepted, with its bounds and its training, validation and test sets
// drawn, each at a seed below 1000, the seeds scripts/check-robust.py draws
// its unseen sets from.
TEST(JobFile, TheShippedRobustJobIsAccepted) {
  const std::filesystem::path path = test::data_path("../../jobs/robust.toml");
  const Job job = parse_job_toml(test::read_file(path.string()), path.string(), path.parent_path());
  EXPECT_TRUE(job.constraints.any());
  for (const std::vector<CaseSpec>* set : {&job.cases, &job.validation, &job.test}) {
    ASSERT_FALSE(set->empty());
    for (const CaseSpec& spec : *set) {
      ASSERT_EQ(spec.label.rfind("seed", 0), 0u) << spec.label;
      EXPECT_LT(std::stoi(spec.label.substr(4)), 1000) << spec.label;
    }
  }
  EXPECT_EQ(make_problem(job).case_count(), static_cast<int>(job.cases.size()));
}

}  // namespace
}  // namespace deburr
