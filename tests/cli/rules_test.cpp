// deburr rules and simulate --rules as a user runs them: a trained run's
// rules written as FLL, loaded by fuzzylite's own command-line tool, give
// deburr's outputs; every format reads back into the same pass.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/run_command.hpp"

namespace deburr {
namespace {

using test::run_deburr;

class Rules : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = test::temp_dir();
    db = dir + "/r.db";
    ASSERT_EQ(run_deburr({"train", "--db", db, "--generations", "6", "--quiet"}).status, 0);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }

  // Runs deburr and writes its standard output to `path`.
  void deburr_to_file(const std::vector<std::string>& args, const std::string& path) {
    test::CommandResult r = run_deburr(args);
    ASSERT_EQ(r.status, 0) << r.err;
    test::write_file(path, r.out);
  }

  std::string dir, db;
};

// The rows of an FLD table after its header line, as numbers.
std::vector<std::vector<double>> fld_rows(const std::string& text, std::string* header) {
  std::istringstream in(text);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    std::vector<double> row;
    for (std::string f; fields >> f;) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// Rows of e1 (mm), v2 (mm/s) and e2 (mm) over and beyond every input's
// regions, each column on its own prime count of steps.
std::string grid_text() {
  std::string text = "# e1 v2 e2\n";
  for (int i = 0; i <= 4001; ++i) {
    text += std::to_string(-3 + i * (10.0 / 4001)) + " " + std::to_string(-10 + i * (55.0 / 4001)) +
            " " + std::to_string(-5 + i * (50.0 / 4001)) + "\n";
  }
  return text;
}

TEST_F(Rules, FuzzylitesToolOnATrainedRunsFllGivesDeburrsOutputs) {
  const std::string fll = dir + "/best.fll", grid = dir + "/grid.fld";
  deburr_to_file({"rules", "1", "--db", db, "--format", "fll"}, fll);
  test::write_file(grid, grid_text());
  test::Background tool =
      test::start_program("/usr/bin/fuzzylite", {"-i", fll, "-of", "fld", "-d", grid, "-dheader",
                                                 "true", "-dinputs", "true", "-decimals", "17"});
  const test::CommandResult theirs = test::wait_deburr(tool);
  ASSERT_EQ(theirs.status, 0) << theirs.err;
  const test::CommandResult ours = run_deburr({"rules", "1", "--db", db, "--outputs-at", grid});
  ASSERT_EQ(ours.status, 0) << ours.err;

  std::string their_header, our_header;
  const auto their_rows = fld_rows(theirs.out, &their_header);
  const auto our_rows = fld_rows(ours.out, &our_header);
  EXPECT_EQ(our_header, their_header);
  EXPECT_EQ(our_header, "e1 v2 e2 M1 M2 B1 B2 K1 K2 X1d X2d");
  ASSERT_EQ(our_rows.size(), 4002u);
  ASSERT_EQ(their_rows.size(), our_rows.size());
  double worst = 0;
  for (std::size_t i = 0; i < our_rows.size(); ++i) {
    ASSERT_EQ(our_rows[i].size(), 11u);
    ASSERT_EQ(their_rows[i].size(), 11u);
    for (int c = 0; c < 11; ++c)
      worst = std::max(worst, std::abs(our_rows[i][c] - their_rows[i][c]));
  }
  EXPECT_LE(worst, 1e-12);
}

TEST_F(Rules, EveryFormatReadsBackIntoTheSamePass) {
  test::CommandResult best = run_deburr({"best", "1", "--db", db, "--json"});
  ASSERT_EQ(best.status, 0) << best.err;
  const nlohmann::json best_json = nlohmann::json::parse(best.out);
  std::string genes;
  for (const nlohmann::json& g : best_json["genes"]) genes += g.dump() + " ";
  test::write_file(dir + "/best.genes", genes);
  test::CommandResult direct = run_deburr({"simulate", "--genes", dir + "/best.genes", "--json"});
  ASSERT_EQ(direct.status, 0) << direct.err;
  nlohmann::json want = nlohmann::json::parse(direct.out);
  want.erase("rules");

  for (const char* format : {"fll", "fis", "fcl"}) {
    const std::string file = dir + "/best." + format;
    deburr_to_file({"rules", "1", "--db", db, "--format", format}, file);
    test::CommandResult back = run_deburr({"simulate", "--rules", file, "--json"});
    ASSERT_EQ(back.status, 0) << back.err;
    nlohmann::json got = nlohmann::json::parse(back.out);
    EXPECT_EQ(got["rules"], file);
    got.erase("rules");
    EXPECT_EQ(got, want) << format;
  }
  // The genes file's rules, written and read again, are those of the run.
  deburr_to_file({"rules", "--genes", dir + "/best.genes"}, dir + "/from-genes.fll");
  deburr_to_file({"rules", "1", "--db", db}, dir + "/from-run.fll");
  const std::string from_genes = test::read_file(dir + "/from-genes.fll");
  const std::string from_run = test::read_file(dir + "/from-run.fll");
  EXPECT_EQ(from_genes.substr(from_genes.find('\n')), from_run.substr(from_run.find('\n')));
  EXPECT_EQ(from_run.substr(0, from_run.find('\n')), "Engine: deburr_run_1_default");
}

TEST_F(Rules, CrispRulesCarryTheirSoftnessIntoTheSimulation) {
  const std::string crisp = dir + "/crisp.fll";
  deburr_to_file({"rules", "--table1", "4", "--set", "softness=0"}, crisp);
  EXPECT_NE(test::read_file(crisp).find("term: K1_r3 Trapezoid 0 0 0.1 0.1\n"), std::string::npos);
  test::CommandResult back = run_deburr({"simulate", "--rules", crisp, "--json"});
  test::CommandResult direct =
      run_deburr({"simulate", "--table1", "4", "--set", "softness=0", "--json"});
  ASSERT_EQ(back.status, 0) << back.err;
  ASSERT_EQ(direct.status, 0) << direct.err;
  nlohmann::json got = nlohmann::json::parse(back.out), want = nlohmann::json::parse(direct.out);
  got.erase("rules");
  want.erase("rules");
  EXPECT_EQ(got, want);
  test::CommandResult soft = run_deburr({"simulate", "--table1", "4", "--json"});
  EXPECT_NE(nlohmann::json::parse(soft.out)["score"], got["score"]);
}

TEST_F(Rules, AnFllCarriesItsSoftnessAndScalesExactly) {
  const std::vector<std::string> settings = {"--set", "softness=0.123456789012345", "--set",
                                             "scale_K1=60"};
  std::vector<std::string> write = {"rules", "--table1", "2"};
  write.insert(write.end(), settings.begin(), settings.end());
  deburr_to_file(write, dir + "/t2.fll");
  std::vector<std::string> direct = {"simulate", "--table1", "2", "--json"};
  direct.insert(direct.end(), settings.begin(), settings.end());
  test::CommandResult want = run_deburr(direct);
  test::CommandResult got = run_deburr({"simulate", "--rules", dir + "/t2.fll", "--json"});
  ASSERT_EQ(want.status, 0) << want.err;
  ASSERT_EQ(got.status, 0) << got.err;
  nlohmann::json a = nlohmann::json::parse(got.out), b = nlohmann::json::parse(want.out);
  a.erase("rules");
  b.erase("rules");
  EXPECT_EQ(a, b);
  test::CommandResult same = run_deburr(
      {"simulate", "--rules", dir + "/t2.fll", "--set", "softness=0.123456789012345", "--json"});
  EXPECT_EQ(same.status, 0) << same.err;
}

// A run trained with a scale other than the default: its rules in every
// format simulate to the run's own best fitness (a FIS or FCL once scored
// under the default scales without a word).
TEST_F(Rules, RulesTrainedWithOtherScalesSimulateAsTheRunInEveryFormat) {
  const std::string scaled = dir + "/scaled.db";
  ASSERT_EQ(
      run_deburr({"train", "--db", scaled, "--generations", "2", "--set", "scale_K1=60", "--quiet"})
          .status,
      0);
  test::CommandResult best = run_deburr({"best", "1", "--db", scaled, "--json"});
  ASSERT_EQ(best.status, 0) << best.err;
  const double fitness = nlohmann::json::parse(best.out)["fitness"];
  for (const char* format : {"fll", "fis", "fcl"}) {
    const std::string file = dir + "/scaled." + format;
    deburr_to_file({"rules", "1", "--db", scaled, "--format", format}, file);
    test::CommandResult back = run_deburr({"simulate", "--rules", file, "--json"});
    ASSERT_EQ(back.status, 0) << back.err;
    EXPECT_EQ(back.err, "") << format;
    EXPECT_EQ(nlohmann::json::parse(back.out)["score"].get<double>(), fitness) << format;
  }
}

// A FIS that does not state its scales (one another tool wrote, without
// deburr's statement line) is simulated under the settings' scales with a
// one-line warning saying so.
TEST_F(Rules, AFisThatStatesNoScalesIsSimulatedWithAOneLineWarning) {
  std::string fis = run_deburr({"rules", "1", "--db", db, "--format", "fis"}).out;
  const std::size_t line = fis.find("#deburr rule base:");
  if (line != std::string::npos) fis.erase(line, fis.find('\n', line) + 1 - line);
  test::write_file(dir + "/other-tool.fis", fis);
  test::CommandResult warned = run_deburr({"simulate", "--rules", dir + "/other-tool.fis"});
  EXPECT_EQ(warned.status, 0) << warned.err;
  EXPECT_EQ(warned.err.find("deburr: warning: rules file '" + dir +
                            "/other-tool.fis' does not state scale_M1, scale_M2"),
            0u)
      << warned.err;
  EXPECT_EQ(std::count(warned.err.begin(), warned.err.end(), '\n'), 1) << warned.err;
}

TEST_F(Rules, AGenerationsBestAndJson) {
  test::CommandResult gen =
      run_deburr({"rules", "1", "--gen", "0", "--db", db, "--format", "json"});
  ASSERT_EQ(gen.status, 0) << gen.err;
  const nlohmann::json j = nlohmann::json::parse(gen.out);
  EXPECT_EQ(j["engine"], "deburr_run_1_default_gen_0");
  EXPECT_EQ(j["rules"].size(), 34u);
  test::CommandResult best = run_deburr({"best", "1", "--db", db, "--json"});
  test::CommandResult all = run_deburr({"rules", "1", "--db", db, "--format", "json"});
  const nlohmann::json best_genes = nlohmann::json::parse(best.out)["genes"];
  const nlohmann::json outputs = nlohmann::json::parse(all.out)["outputs"];
  EXPECT_EQ(outputs[0]["terms"][0]["parameters"][0], best_genes[0]);
  EXPECT_EQ(outputs[7]["terms"][2]["parameters"][0], best_genes[33]);
}

}  // namespace
}  // namespace deburr
