// Workpieces: cases with settings of their own. Each is scored under the
// job's settings with its own applied, exactly as a job of those settings
// scores it, and as the independent implementation of SPEC does, on any
// threads; a job file, the stored job and the written job file keep them;
// what a workpiece may not set is refused naming the setting.
#include "optimizer/case_spec.hpp"

#include <gtest/gtest.h>

#include "core/input_error.hpp"
#include "core/rule_layout.hpp"
#include "optimizer/job.hpp"
#include "optimizer/workpiece_generator.hpp"
#include "optimizer/workpiece_set.hpp"
#include "support/golden.hpp"
#include "support/same_result.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

// The golden single evaluations on built-in cases under the line objective
// whose changed settings a workpiece may have of its own.
std::vector<nlohmann::json> golden_workpieces() {
  std::vector<nlohmann::json> entries;
  const nlohmann::json golden = test::golden_results();
  for (const nlohmann::json& entry : golden["simulate"]) {
    if (!entry.contains("case") || entry["set"].empty()) continue;
    bool own = true;
    for (const nlohmann::json& assignment : entry["set"]) {
      const std::string text = assignment.get<std::string>();
      const SettingField* field = find_setting(text.substr(0, text.find('=')));
      own = own && field != nullptr && field->per_workpiece;
    }
    if (own) entries.push_back(entry);
  }
  return entries;
}

CaseSpec workpiece_of(const nlohmann::json& entry) {
  CaseSpec spec{entry["case"].get<std::string>(), ""};
  for (const nlohmann::json& assignment : entry["set"]) {
    const std::string text = assignment.get<std::string>();
    const std::size_t equals = text.find('=');
    set_case_setting(spec, text.substr(0, equals), std::stod(text.substr(equals + 1)));
  }
  return spec;
}

TEST(CaseWorkpieces, EachIsScoredAsTheIndependentImplementationScoresItsSettings) {
  const std::vector<nlohmann::json> entries = golden_workpieces();
  ASSERT_GE(entries.size(), 2u);  // Ke1 = 1e5 on case3; C_fri = 0.6, kb = 1e-3 on case1
  Job job;
  job.cases = {{"case2", ""}};  // one under the job's own settings among them
  for (const nlohmann::json& entry : entries) job.cases.push_back(workpiece_of(entry));
  job.validate();
  const Problem problem = make_problem(job);
  const std::vector<Genes> table1 = table1_chromosomes();
  for (int threads : {1, 2}) {
    ThreadPoolEvaluator evaluator(problem, threads);
    std::vector<EvaluationResult> results(table1.size() * job.cases.size());
    evaluator.evaluate(table1, results);
    for (std::size_t e = 0; e < entries.size(); ++e) {
      const int chromosome = entries[e]["table1"].get<int>() - 1;
      const EvaluationResult& r = results[chromosome * job.cases.size() + e + 1];
      const nlohmann::json& expected = entries[e]["result"];
      const std::string what = entries[e]["set"].dump() + " at " + std::to_string(threads);
      EXPECT_EQ(r.count, expected["count"].get<int>()) << what;
      test::expect_printed(r.score, expected["score"].get<double>(), 10, what);
      test::expect_printed(r.removed_frac, expected["removed_frac"].get<double>(), 6, what);
      // Bit for bit what a job of those settings gives.
      Workspace ws;
      const Settings own = case_settings(job.settings, job.cases[e + 1]);
      EXPECT_TRUE(same_result(r, evaluate(Model(own), table1[chromosome],
                                          make_builtin_case(job.cases[e + 1].name, own), ws)))
          << what;
    }
    // The case with none of its own is scored under the job's.
    Workspace ws;
    EXPECT_TRUE(same_result(results[0], evaluate(problem.model, table1[0], problem.cases[0], ws)));
  }
}

TEST(CaseWorkpieces, TheJobFileTheStoredJobAndTheWrittenJobFileKeepThem) {
  const Job job = parse_job_toml(
      "cases = [\"case1\", { case = \"case2\", settings = { x1_init = 0.3985, Ke1 = 8000 } }]\n",
      "job.toml", ".");
  ASSERT_EQ(job.cases.size(), 2u);
  // Kept in the settings table's order, whatever the order given.
  const std::vector<SettingValue> own = {{"Ke1", 8000}, {"x1_init", 0.3985}};
  EXPECT_EQ(job.cases[1].settings, own);
  EXPECT_EQ(case_label(job.cases[1]), "case2 (Ke1=8000, x1_init=0.3985)");
  EXPECT_EQ(job_from_json(job_to_json(job)).cases, job.cases);
  EXPECT_EQ(parse_job_toml(job_toml(job), "written.toml", ".").cases, job.cases);
  EXPECT_EQ(make_problem(job).cases[1].name, "case2 (Ke1=8000, x1_init=0.3985)");
  EXPECT_EQ(make_problem(job).model_of(1).settings().x1_init, 0.3985);
  EXPECT_EQ(make_problem(job).model_of(0).settings().x1_init, Settings{}.x1_init);
}

TEST(CaseWorkpieces, AWorkpieceSetsOnlyProcessSettingsOnceAndInRange) {
  CaseSpec spec{"case1", ""};
  auto refusal = [&](const std::string& name, double value) {
    try {
      set_case_setting(spec, name, value);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("taken");
  };
  EXPECT_NE(refusal("dt", 5e-5).find("setting 'dt' cannot differ per workpiece"),
            std::string::npos);
  EXPECT_NE(refusal("Kee1", 1).find("unknown setting 'Kee1'"), std::string::npos);
  EXPECT_NE(refusal("C_fri", -0.1).find("out of range"), std::string::npos);
  EXPECT_EQ(refusal("C_fri", 0.25), "taken");
  EXPECT_NE(refusal("C_fri", 0.25).find("given twice"), std::string::npos);
  // A stored job's workpiece is read through the same checks.
  EXPECT_THROW(case_from_json({{"name", "case1"}, {"settings", {{"dt", 1e-5}}}}), InputError);
  EXPECT_THROW(case_from_json({{"name", "case1"}, {"settings", {{"Ke1", "x"}}}}), InputError);
}

TEST(CaseWorkpieces, ADrawnSetIsTheGeneratorsUnderTheJobsGeneratorAndSettings) {
  const std::string table = "[generator]\nweights = { spike = 1, step = 2 }\n";
  const Job job = parse_job_toml(
      "cases = [\"case1\", { generate = 5, seed = 11 }]\n" + table + "[settings]\nL = 0.04\n",
      "job.toml", ".", ProfileFiles::refused);  // drawn sets read no file
  Settings settings;
  settings.L = 0.04;
  const std::vector<WorkpieceSpec> drawn =
      generate_workpieces(parse_generator_config(table, "g"), 11, 5, settings);
  ASSERT_EQ(job.cases.size(), 6u);
  for (std::size_t i = 0; i < drawn.size(); ++i) {
    const CaseSpec& c = job.cases[i + 1];
    EXPECT_EQ(c.name, "seed11/" + drawn[i].name);
    EXPECT_EQ(case_label(c), c.name);
    EXPECT_EQ(c.profile_csv, drawn[i].profile_csv);
    EXPECT_EQ(c.settings, drawn[i].settings);
    EXPECT_TRUE(drawn[i].family == "spike" || drawn[i].family == "step") << drawn[i].family;
  }
  // The stored job holds the drawn workpieces themselves.
  EXPECT_EQ(job_from_json(job_to_json(job)).cases, job.cases);
}

class CaseWorkpieceSets : public test::TempDirTest {};

TEST_F(CaseWorkpieceSets, ANamedSetStandsForEachOfItsWorkpieces) {
  const GeneratorConfig config;
  const Settings settings;
  const std::vector<WorkpieceSpec> specs = generate_workpieces(config, 4, 3, settings);
  write_workpiece_set(dir + "/train", specs, {4, config, settings});
  const Job job =
      parse_job_toml("cases = [\"train/workpieces.toml\", \"case2\"]\n", "job.toml", dir);
  ASSERT_EQ(job.cases.size(), 4u);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    EXPECT_EQ(job.cases[i].name, "train/" + specs[i].name);
    EXPECT_EQ(job.cases[i].profile_csv, specs[i].profile_csv);
    EXPECT_EQ(job.cases[i].settings, specs[i].settings);
  }
  EXPECT_EQ(job.cases[3].name, "case2");
  // A job from elsewhere reads no set.
  EXPECT_THROW(parse_job_toml("cases = [\"train/workpieces.toml\"]\n", "job.toml", dir,
                              ProfileFiles::refused),
               InputError);
}

}  // namespace
}  // namespace deburr
