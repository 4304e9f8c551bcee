// The bad-input catalogue (tests/data/bad_inputs/cases.txt): command lines,
// settings, profiles, genes files, job files, results files and run ids that
// deburr must refuse with one line on stderr and exit status 2, leaving
// every file of the fixture folder (the results files among them) byte for
// byte as it was and creating none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <regex>

#include "support/run_command.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

struct BadInput {
  int line = 0;                   // in cases.txt
  std::vector<std::string> args;  // with {dir} and {db} still in them
  std::string mention;            // text the error must contain
};

// How gtest names a case: its line, not the bytes of the struct.
void PrintTo(const BadInput& c, std::ostream* os) { *os << "cases.txt:" << c.line; }

std::vector<BadInput> catalogue() {
  std::ifstream file(test::data_path("bad_inputs/cases.txt"));
  std::vector<BadInput> cases;
  std::string text;
  for (int line = 1; std::getline(file, text); ++line) {
    if (text.empty() || text[0] == '#') continue;
    const std::size_t tab = text.find('\t');
    BadInput c{line, {}, text.substr(tab + 1)};
    const std::string command = text.substr(0, tab);
    // Words separated by single spaces: two spaces in a row give an empty word.
    std::size_t start = 0;
    for (std::size_t space = command.find(' '); space != std::string::npos;
         space = command.find(' ', start)) {
      c.args.push_back(command.substr(start, space - start));
      start = space + 1;
    }
    c.args.push_back(command.substr(start));
    cases.push_back(c);
  }
  return cases;
}

// The name and content of every file in `dir` but SQLite's -wal and -shm
// files, which a reader may leave beside a results file.
std::map<std::string, std::string> files_in(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && !name.ends_with("-wal") && !name.ends_with("-shm")) {
      files[name] = test::read_file(entry.path().string());
    }
  }
  return files;
}

std::string replaced(std::string word, const std::string& dir) {
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"{dir}", dir}, {"{db}", dir + "/good.db"}}) {
    for (std::size_t at = word.find(from); at != std::string::npos; at = word.find(from)) {
      word.replace(at, from.size(), to);
    }
  }
  return word;
}

class BadInputs : public ::testing::TestWithParam<BadInput> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::temp_dir());
    std::filesystem::copy(test::data_path("bad_inputs"), *dir_);
    // Trained by the build (tests/CMakeLists.txt): `train --name good --generations 1`.
    std::filesystem::copy_file(DEBURR_GOOD_DB, *dir_ + "/good.db");
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete dir_;
  }
  static std::string* dir_;
};

std::string* BadInputs::dir_ = nullptr;

TEST_P(BadInputs, OneLineStatusTwoAndNothingStoredChanges) {
  const BadInput& c = GetParam();
  const std::string& dir = *dir_;
  std::vector<std::string> args;
  std::string shown;
  for (const std::string& word : c.args) {
    args.push_back(replaced(word, dir));
    shown += word + " ";
  }
  const std::map<std::string, std::string> before = files_in(dir);
  ASSERT_FALSE(before.at("good.db").empty());
  const test::CommandResult r = test::run_deburr(args);
  EXPECT_EQ(r.status, 2) << "cases.txt:" << c.line << ": " << shown << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
      << "cases.txt:" << c.line << ": " << shown << "\n"
      << r.err;
  EXPECT_NE(r.err.find(c.mention), std::string::npos)
      << "cases.txt:" << c.line << ": " << shown << "\nexpected: " << c.mention << "\n"
      << r.err;
  // Every file as it was (the results files above all), and none made.
  const std::map<std::string, std::string> after = files_in(dir);
  for (const auto& [name, content] : after) {
    EXPECT_TRUE(before.contains(name))
        << "cases.txt:" << c.line << ": " << shown << "made " << name;
    EXPECT_TRUE(!before.contains(name) || before.at(name) == content)
        << "cases.txt:" << c.line << ": " << shown << "changed " << name;
  }
  EXPECT_EQ(after.size(), before.size()) << "cases.txt:" << c.line << ": " << shown;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<BadInput>& case_info) {
                           return "line" + std::to_string(case_info.param.line);
                         });

// How many cases each class of cases.txt holds (a class is a "# Name" line
// after the header comment), in the file's order.
std::vector<int> cases_per_class() {
  std::ifstream file(test::data_path("bad_inputs/cases.txt"));
  std::vector<int> counts;
  bool in_header = true;
  for (std::string text; std::getline(file, text);) {
    if (text == "#") in_header = false;  // the header ends with a bare '#'
    if (text.size() > 2 && text.starts_with("# ") && !in_header) counts.push_back(0);
    if (!text.empty() && text[0] != '#' && !counts.empty()) ++counts.back();
  }
  return counts;
}

// TESTING.md's catalogue: the total it states and each class's count in
// its table, in the table's order.
std::pair<int, std::vector<int>> documented_counts() {
  std::ifstream file(test::data_path("../../docs/TESTING.md"));
  const std::regex total(R"(cases\.txt` lists (\d+) command lines)");
  const std::regex row(R"(^\| [^|]+ \| (\d+) \| )");
  int stated = -1;
  std::vector<int> counts;
  bool in_catalogue = false;
  for (std::string text; std::getline(file, text);) {
    std::smatch found;
    if (text.starts_with("## ")) in_catalogue = text == "## The bad-input catalogue";
    if (!in_catalogue) continue;
    if (std::regex_search(text, found, total)) stated = std::stoi(found[1]);
    if (std::regex_search(text, found, row)) counts.push_back(std::stoi(found[1]));
  }
  return {stated, counts};
}

// TESTING.md once said 156 cases when the file held 161.
TEST(BadInputCatalogue, TestingMdCountsWhatCasesTxtHolds) {
  const std::vector<int> held = cases_per_class();
  const auto [stated, documented] = documented_counts();
  EXPECT_EQ(stated, static_cast<int>(catalogue().size()));
  EXPECT_EQ(documented, held);
  EXPECT_EQ(held.size(), 7u);
}

}  // namespace
}  // namespace deburr
