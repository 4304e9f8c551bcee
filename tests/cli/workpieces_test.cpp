// deburr workpieces: the set it writes, and what it refuses.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "support/run_command.hpp"
#include "support/temp_dir_test.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

namespace fs = std::filesystem;

using test::run_deburr;

// The name and bytes of every file in `dir`.
std::map<std::string, std::string> set_files(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    files[entry.path().filename().string()] = test::read_file(entry.path().string());
  }
  return files;
}

class Workpieces : public test::TempDirTest {};

TEST_F(Workpieces, WritesTheSetAndASecondRunWithoutForceRefusesAndChangesNothing) {
  const std::string set = dir + "/set";
  const test::CommandResult first =
      run_deburr({"workpieces", "--seed", "7", "--count", "16", "--out", set});
  ASSERT_EQ(first.status, 0) << first.err;
  EXPECT_EQ(test::count_lines(first.out), 1);
  EXPECT_TRUE(first.out.starts_with("wrote 16 workpieces (families: ramp ")) << first.out;
  EXPECT_TRUE(first.out.ends_with(") to " + set + "/workpieces.toml\n")) << first.out;
  const std::map<std::string, std::string> written = set_files(set);
  EXPECT_EQ(written.size(), 17u);
  EXPECT_TRUE(written.contains("workpieces.toml"));
  EXPECT_TRUE(written.contains("w0000-spike.csv"));

  const test::CommandResult again =
      run_deburr({"workpieces", "--seed", "8", "--count", "16", "--out", set});
  EXPECT_EQ(again.status, 2);
  EXPECT_EQ(test::count_lines(again.err), 1) << again.err;
  EXPECT_NE(again.err.find("workpieces.toml' exists already: choose another folder, or replace "
                           "the set (--force)"),
            std::string::npos)
      << again.err;
  EXPECT_TRUE(again.out.empty());
  EXPECT_EQ(set_files(set), written);

  const test::CommandResult forced =
      run_deburr({"workpieces", "--seed", "8", "--count", "16", "--out", set, "--force"});
  ASSERT_EQ(forced.status, 0) << forced.err;
  EXPECT_NE(test::read_file(set + "/workpieces.toml"), written.at("workpieces.toml"));
}

// The same seed and count write the same bytes; a manifest given as
// --config, with its [settings] as --set, draws its set again.
TEST_F(Workpieces, ASetIsDrawnAgainFromItsSeedAndItsManifest) {
  const std::vector<std::string> line = {"--set", "L=0.08", "--set", "x2_init=0.002"};
  auto workpieces = [&](const std::string& out, std::vector<std::string> extra) {
    std::vector<std::string> args = {"workpieces", "--seed", "3", "--count", "40", "--out", out};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_deburr(args);
  };
  const test::CommandResult config = run_deburr({"workpieces", "--print-default-config"});
  ASSERT_EQ(config.status, 0) << config.err;
  std::string changed = config.out;
  const std::string height = "height = [1e-04, 0.003]";
  ASSERT_NE(changed.find(height), std::string::npos) << changed;
  changed.replace(changed.find(height), height.size(), "height = [0.0005, 0.001]");
  test::write_file(dir + "/gen.toml", changed);
  std::vector<std::string> first_args = line;
  first_args.insert(first_args.end(), {"--config", dir + "/gen.toml"});
  ASSERT_EQ(workpieces(dir + "/a", first_args).status, 0);
  ASSERT_EQ(workpieces(dir + "/b", first_args).status, 0);
  EXPECT_EQ(set_files(dir + "/a"), set_files(dir + "/b"));
  std::vector<std::string> again_args = line;
  again_args.insert(again_args.end(), {"--config", dir + "/a/workpieces.toml"});
  ASSERT_EQ(workpieces(dir + "/c", again_args).status, 0);
  EXPECT_EQ(set_files(dir + "/a"), set_files(dir + "/c"));
  ASSERT_EQ(workpieces(dir + "/d", line).status, 0);
  EXPECT_NE(set_files(dir + "/a"), set_files(dir + "/d")) << "the config's height applied";
}

TEST_F(Workpieces, ARefusalMakesNoFolder) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--set", "Ke1=2e4"},
                                               {"--set", "L=0.002"},
                                               {"--config", dir + "/missing.toml"}}) {
    std::vector<std::string> call = {"workpieces", "--count", "4", "--out", dir + "/new/set"};
    call.insert(call.end(), args.begin(), args.end());
    const test::CommandResult r = run_deburr(call);
    EXPECT_EQ(r.status, 2) << args.back();
    EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir + "/new")) << args.back();
  }
}

// Each field `evaluated` gives of a case, but its name, is as `stored` has it.
void expect_same_results(const nlohmann::json& evaluated, const nlohmann::json& stored) {
  ASSERT_EQ(evaluated.size(), stored.size());
  for (std::size_t c = 0; c < evaluated.size(); ++c) {
    ASSERT_TRUE(evaluated[c].contains("score")) << evaluated[c];
    for (const auto& [field, value] : evaluated[c].items()) {
      if (field != "case") EXPECT_EQ(value, stored[c].at(field)) << field << " of case " << c;
    }
  }
}

// The training set of the generation of a resampling run's best and its test
// set, written out by --run, score the run's best under `evaluate --run` as
// the run stored it.
TEST_F(Workpieces, ARunsSetsWrittenOutAreScoredByEvaluateAsTheRunStoredThem) {
  fs::copy_file(test::data_path("golden/profiles/terrace.csv"), dir + "/terrace.csv");
  test::write_file(dir + "/job.toml",
                   "name = \"sets\"\nseed = 5\nresample = 1\ncases = [{ generate = 2, seed = "
                   "11 }, { case = \"terrace.csv\", settings = { Ke1 = 8000 } }]\n"
                   "test = [{ generate = 1, seed = 31 }]\n[es]\npopulation = 4\nelite = 1\n"
                   "[stop]\nmax_generations = 1\n");
  const std::string db = dir + "/runs.db";
  ASSERT_EQ(
      run_deburr({"train", "--config", dir + "/job.toml", "--db", db, "--threads", "1"}).status, 0);
  const test::CommandResult best = run_deburr({"best", "sets", "--db", db, "--json"});
  ASSERT_EQ(best.status, 0) << best.err;
  const nlohmann::json stored = nlohmann::json::parse(best.out);
  const int gen = stored.at("gen").get<int>();

  const test::CommandResult training =
      run_deburr({"workpieces", "--run", "sets", "--db", db, "--generation", std::to_string(gen),
                  "--out", dir + "/train"});
  ASSERT_EQ(training.status, 0) << training.err;
  EXPECT_EQ(training.out, fmt::format("wrote the training set of generation {0} (epoch {0}) of "
                                      "run 1 (sets), 3 workpieces, to {1}/train/workpieces.toml\n",
                                      gen, dir));
  const test::CommandResult scored = run_deburr({"evaluate", "--run", "sets", "--db", db, "--cases",
                                                 dir + "/train/workpieces.toml", "--json"});
  ASSERT_EQ(scored.status, 0) << scored.err;
  expect_same_results(nlohmann::json::parse(scored.out).at(0).at("results"), stored.at("results"));

  const test::CommandResult test_set =
      run_deburr({"workpieces", "--run", "sets", "--db", db, "--test", "--out", dir + "/test"});
  ASSERT_EQ(test_set.status, 0) << test_set.err;
  EXPECT_EQ(test_set.out, "wrote the test set of run 1 (sets), 1 workpiece, to " + dir +
                              "/test/workpieces.toml\n");
  const test::CommandResult tested = run_deburr({"evaluate", "--run", "sets", "--db", db, "--cases",
                                                 dir + "/test/workpieces.toml", "--json"});
  ASSERT_EQ(tested.status, 0) << tested.err;
  expect_same_results(nlohmann::json::parse(tested.out).at(0).at("results"),
                      stored.at("held_out").at("workpieces"));
}

TEST_F(Workpieces, HelpNamesTheFamiliesTheSettingsAndTheOptions) {
  test::CommandResult r = run_deburr({"workpieces", "--help"});
  ASSERT_EQ(r.status, 0);
  std::replace(r.out.begin(), r.out.end(), '\n', ' ');  // the help is wrapped
  for (const char* text : {"ramp, step, spike, gap, sawtooth, rough, multi",
                           "Be1, Be2, Ke1, Ke2, C_fri, kb, sigma, x1_init", "--seed", "--count",
                           "--out", "--config", "--set", "--force", "--print-default-config",
                           "--run", "--generation", "--validation", "--test", "built-in case"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace deburr
