// deburr workpieces: the set it writes, and what it refuses.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "support/run_command.hpp"
#include "support/temp_dir_test.hpp"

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

TEST_F(Workpieces, HelpNamesTheFamiliesTheSettingsAndTheOptions) {
  test::CommandResult r = run_deburr({"workpieces", "--help"});
  ASSERT_EQ(r.status, 0);
  std::replace(r.out.begin(), r.out.end(), '\n', ' ');  // the help is wrapped
  for (const char* text : {"ramp, step, spike, gap, sawtooth, rough, multi",
                           "Be1, Be2, Ke1, Ke2, C_fri, kb, sigma, x1_init", "--seed", "--count",
                           "--out", "--config", "--set", "--force", "--print-default-config"}) {
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  }
}

}  // namespace
}  // namespace deburr
