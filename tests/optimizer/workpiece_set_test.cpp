#include "optimizer/workpiece_set.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "core/input_error.hpp"
#include "optimizer/workpiece_generator.hpp"
#include "support/error_message.hpp"
#include "support/run_command.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

namespace fs = std::filesystem;

// The name and bytes of every file under `dir`, its subfolders' too.
std::map<std::string, std::string> files_under(const fs::path& dir) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(entry.path(), dir).string();
    files[name] = entry.is_regular_file() ? test::read_file(entry.path().string()) : "(folder)";
  }
  return files;
}

std::string manifest_error(const fs::path& manifest) {
  return test::message_of<InputError>([&] { read_workpiece_manifest(manifest); });
}

class WorkpieceSet : public test::TempDirTest {
 protected:
  std::vector<WorkpieceSpec> generated(std::uint64_t seed, int count) const {
    return generate_workpieces(config, seed, count, settings);
  }
  void write(const fs::path& folder, const std::vector<WorkpieceSpec>& specs, std::uint64_t seed,
             Overwrite overwrite = Overwrite::refuse) const {
    write_workpiece_set(folder, specs, {seed, config, settings}, overwrite);
  }

  GeneratorConfig config;
  Settings settings;
};

TEST_F(WorkpieceSet, WriteThenReadGivesTheSameSpecs) {
  const std::vector<WorkpieceSpec> specs = generated(11, 64);
  const fs::path folder = fs::path(dir) / "nested" / "set";
  write(folder, specs, 11);
  EXPECT_EQ(read_workpiece_manifest(folder / kManifestName), specs);
  for (const WorkpieceSpec& spec : specs) {
    EXPECT_EQ(test::read_file((folder / (spec.name + ".csv")).string()), spec.profile_csv);
  }
  EXPECT_EQ(files_under(folder).size(), specs.size() + 1) << "no temporary file is left";
}

TEST_F(WorkpieceSet, TheManifestKeepsTheSeedCountLineAndConfig) {
  config.height = {5e-4, 1e-3};
  settings.L = 0.08;
  write(dir, generated(4, 3), 4);
  const std::string manifest = test::read_file(dir + "/workpieces.toml");
  EXPECT_NE(manifest.find("\nseed = 4\ncount = 3\n"), std::string::npos) << manifest;
  EXPECT_NE(manifest.find("\nL = 0.08\nw = 0.001\nx2_init = 0\n"), std::string::npos);
  EXPECT_EQ(parse_generator_config(manifest, "workpieces.toml"), config);
}

TEST_F(WorkpieceSet, AnExistingSetIsReplacedOnlyWhenTold) {
  write(dir, generated(1, 5), 1);
  const std::map<std::string, std::string> before = files_under(dir);
  EXPECT_NE(test::message_of<InputError>([&] { write(dir, generated(2, 5), 2); })
                .find("workpieces.toml' exists already: choose another folder, or replace the "
                      "set (--force)"),
            std::string::npos);
  EXPECT_EQ(files_under(dir), before);
  write(dir, generated(2, 5), 2, Overwrite::replace);
  EXPECT_EQ(read_workpiece_manifest(fs::path(dir) / kManifestName), generated(2, 5));
}

TEST_F(WorkpieceSet, AProfileFileThereIsNotReplacedUnlessTold) {
  const std::vector<WorkpieceSpec> specs = generated(1, 3);
  test::write_file(dir + "/" + specs[2].name + ".csv", "mine\n");
  EXPECT_NE(test::message_of<InputError>([&] {
              write(dir, specs, 1);
            }).find(specs[2].name + ".csv' exists already"),
            std::string::npos);
  EXPECT_EQ(files_under(dir).size(), 1u);
}

// A set refused before writing makes no folder and no file.
TEST_F(WorkpieceSet, ABadSetWritesNothing) {
  std::vector<WorkpieceSpec> specs = generated(1, 4);
  specs[2].settings.push_back({"dt", 1e-4});
  const fs::path folder = fs::path(dir) / "new" / "set";
  EXPECT_THROW(write(folder, specs, 1), InputError);
  specs = generated(1, 4);
  specs[3].name = specs[1].name;
  EXPECT_THROW(write(folder, specs, 1), InputError);
  EXPECT_THROW(write(folder, {}, 1), InputError);
  EXPECT_TRUE(files_under(dir).empty());
}

// A write that fails part of the way (here the fourth file's temporary
// name is taken by a folder) removes the files it wrote.
TEST_F(WorkpieceSet, AFailedWriteLeavesNothingBehind) {
  const std::vector<WorkpieceSpec> specs = generated(1, 6);
  fs::create_directories(fs::path(dir) / ("." + specs[3].name + ".csv.tmp"));
  const std::map<std::string, std::string> before = files_under(dir);
  EXPECT_THROW(write(dir, specs, 1), InputError);
  EXPECT_EQ(files_under(dir), before);
}

TEST_F(WorkpieceSet, AFolderThatIsAFileIsRefused) {
  test::write_file(dir + "/set", "");
  EXPECT_NE(test::message_of<InputError>([&] {
              write(fs::path(dir) / "set", generated(1, 2), 1);
            }).find("set' is not a folder: name a folder for the set"),
            std::string::npos);
}

TEST_F(WorkpieceSet, AHandWrittenManifestNeedsOnlyNamesAndProfiles) {
  fs::create_directories(fs::path(dir) / "measured");
  const std::string edge = "x2,h\n0.01,0\n0.02,0.001\n0.03,0\n";
  test::write_file(dir + "/measured/edge.csv", edge);
  test::write_file(dir + "/workpieces.toml",
                   "[[workpiece]]\nname = \"left-edge\"\nprofile = \"measured/edge.csv\"\n"
                   "settings = { kb = 4e-4, Ke1 = 8000, x1_init = 0.3985 }\n\n"
                   "[[workpiece]]\nname = \"plain\"\nprofile = \"measured/edge.csv\"\n");
  const std::vector<WorkpieceSpec> specs =
      read_workpiece_manifest(fs::path(dir) / "workpieces.toml");
  const std::vector<WorkpieceSpec> expected = {
      {"left-edge", "", edge, {{"Ke1", 8000}, {"kb", 4e-4}, {"x1_init", 0.3985}}},
      {"plain", "", edge, {}}};
  EXPECT_EQ(specs, expected);
}

// Cases become workpieces named after them, each with its profile and own
// settings; written with where they come from in place of a seed, they read
// back as the same cases, named by the folder.
TEST_F(WorkpieceSet, CasesAreWrittenAsAWorkpieceSetThatReadsBackAsThem) {
  const std::string edge = "x2,h\n0.01,0\n0.02,0.001\n0.03,0\n";
  const std::vector<CaseSpec> cases = {
      {"seed11/e1/w0003-spike", edge, {{"Ke1", 8000}}, "seed11/e1/w0003-spike", DrawnFrom{11, 3}},
      {"../profiles/step.csv", edge, {{"C_fri", 0.3}}},
      {"profiles/step.csv", edge, {{"C_fri", 0.35}}},
      {"./.hidden b.csv", edge}};
  const std::vector<WorkpieceSpec> specs = workpieces_of_cases(cases);
  const std::vector<WorkpieceSpec> expected = {{"seed11-e1-w0003-spike", "", edge, {{"Ke1", 8000}}},
                                               {"profiles-step", "", edge, {{"C_fri", 0.3}}},
                                               {"profiles-step-2", "", edge, {{"C_fri", 0.35}}},
                                               {"_hidden_b", "", edge, {}}};
  EXPECT_EQ(specs, expected);

  write_workpiece_set(fs::path(dir) / "run", specs, "the test set of run 3 (main)");
  const std::string manifest = test::read_file(dir + "/run/workpieces.toml");
  EXPECT_TRUE(
      manifest.starts_with("# deburr workpiece set: 4 workpieces, the test set of run 3 (main).\n"))
      << manifest;
  EXPECT_EQ(manifest.find("seed ="), std::string::npos) << manifest;
  EXPECT_EQ(manifest.find("[generator]"), std::string::npos) << manifest;
  const std::vector<CaseSpec> read = workpiece_set_cases(dir + "/run/workpieces.toml", ".");
  ASSERT_EQ(read.size(), cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    EXPECT_EQ(read[i].name, dir + "/run/" + expected[i].name);
    EXPECT_EQ(read[i].profile_csv, cases[i].profile_csv);
    EXPECT_EQ(read[i].settings, cases[i].settings);
  }
}

TEST_F(WorkpieceSet, ASetOfCasesWithABuiltInOneIsRefusedNamingIt) {
  const std::vector<CaseSpec> cases = {
      {"case1", ""}, {"step.csv", "x2,h\n0.01,0\n0.02,0.001\n"}, {"case3", "", {{"Ke1", 8000}}}};
  EXPECT_EQ(test::message_of<InputError>([&] { workpieces_of_cases(cases); }),
            "the set holds the built-in cases case1, case3 (Ke1=8000): a workpiece set holds "
            "profiles only, so name them in the job beside the set");
}

TEST_F(WorkpieceSet, WorkpieceSettingsOverrideTheBase) {
  Settings base;
  base.kb = 3e-4;
  base.dt = 5e-5;
  const Settings s =
      with_own_settings(base, std::vector<SettingValue>{{"Ke1", 7000}, {"x1_init", 0.3991}});
  EXPECT_EQ(s.Ke1, 7000);
  EXPECT_EQ(s.x1_init, 0.3991);
  EXPECT_EQ(s.kb, 3e-4);
  EXPECT_EQ(s.dt, 5e-5);
  EXPECT_THROW(with_own_settings(base, std::vector<SettingValue>{{"dt", 1e-4}}), InputError);
  EXPECT_THROW(with_own_settings(base, std::vector<SettingValue>{{"Ke1", -1}}), InputError);
}

struct BadManifest {
  std::string toml;
  std::string mention;
};

TEST_F(WorkpieceSet, BadManifestsAreOneLineErrorsNamingTheFileAndLine) {
  test::write_file(dir + "/ok.csv", "x2,h\n0.01,0\n0.02,0.001\n");
  test::write_file(dir + "/bad.csv", "x2,h\n0.01,0\n0.02;0.001\n");
  fs::create_directories(fs::path(dir) / "folder.csv");
  const std::string ok = "[[workpiece]]\nname = \"a\"\nprofile = \"ok.csv\"\n";
  const std::string m = dir + "/workpieces.toml";
  const std::vector<BadManifest> cases = {
      {"", m + ": lists no workpiece: give each one a [[workpiece]] table"},
      {"seed = 1\n", m + ": lists no workpiece"},
      {"workpiece = []\n", m + ":1: workpiece must be [[workpiece]] tables"},
      {"[[workpiece]]\nname = \"a\"\nprofile = \"missing.csv\"\n",
       m + ":3: cannot read profile '" + dir + "/missing.csv': check the path"},
      {"[[workpiece]]\nname = \"a\"\nprofile = \"folder.csv\"\n", m + ":3: cannot read profile"},
      {"[[workpiece]]\nname = \"a\"\nprofile = \"bad.csv\"\n", dir + "/bad.csv:3: expected two"},
      {ok + "settings = { Kee1 = 1 }\n", m + ":4: unknown setting 'Kee1'"},
      {ok + "settings = { dt = 1e-4 }\n",
       m + ":4: setting 'dt' cannot differ per workpiece; the ones that can are Be1, Be2, Ke1, "
           "Ke2, C_fri, kb, sigma and x1_init"},
      {ok + "settings = { Ke1 = -5 }\n",
       m + ":4: setting Ke1 = -5 is out of range: it must be in (0, 1e+09]"},
      {ok + "settings = { x1_init = 0.5 }\n", m + ":4: setting x1_init = 0.5 is out of range"},
      {ok + "settings = { kb = \"fast\" }\n", m + ":4: setting kb must be a finite number"},
      {ok + "settings = 3\n", m + ":4: a workpiece's settings must be a table"},
      {ok + "\n[[workpiece]]\nname = \"a\"\nprofile = \"ok.csv\"\n",
       m + ":6: workpiece name 'a' is given twice (also at line 2): names must be unique"},
      {"[[workpiece]]\nname = \"a b\"\nprofile = \"ok.csv\"\n",
       m + ":2: workpiece name 'a b' must be letters, digits"},
      {"[[workpiece]]\nname = \".a\"\nprofile = \"ok.csv\"\n", m + ":2: workpiece name '.a'"},
      {"[[workpiece]]\nname = 7\nprofile = \"ok.csv\"\n", m + ":2: name must be a string"},
      {"[[workpiece]]\nprofile = \"ok.csv\"\n", m + ":1: a [[workpiece]] has no name"},
      {"[[workpiece]]\nname = \"a\"\n", m + ":1: workpiece 'a' has no profile"},
      {ok + "family = \"blob\"\n", m + ":4: family 'blob' is not known"},
      {ok + "colour = \"red\"\n",
       m + ":4: unknown key 'colour' in a [[workpiece]]; the keys are name, family, profile and "
           "settings"},
      {"sed = 1\n" + ok, m + ":1: unknown key 'sed' in a workpiece manifest"},
      {"seed = -1\n" + ok, m + ":1: seed must be a whole number from 0 to 9007199254740991"},
      {"count = 0\n" + ok, m + ":1: count must be a whole number from 1 to 10000"},
      {"[generator]\nweights = { blob = 1 }\n\n" + ok,
       m + ":2: unknown family 'blob' in generator.weights"},
      {"[generator]\nheigth = [1, 2]\n\n" + ok, m + ":2: unknown generator key 'heigth'"},
      {"[settings]\nL = 0\n\n" + ok, m + ":2: setting L = 0 is out of range"},
      {"[settings]\ndt = 0.001\n\n" + ok, m + ":2: setting 'dt' in a manifest's [settings]"},
      {"[[workpiece]\n", m + ":1:"},
  };
  for (const BadManifest& c : cases) {
    test::write_file(m, c.toml);
    const std::string error = manifest_error(m);
    EXPECT_NE(error.find(c.mention), std::string::npos) << c.toml << "\n" << error;
    EXPECT_EQ(error.find('\n'), std::string::npos) << error;
  }
  EXPECT_NE(manifest_error(dir + "/none.toml").find("cannot read workpiece manifest"),
            std::string::npos);
}

}  // namespace
}  // namespace deburr
