// The bad-input catalogue (tests/data/bad_inputs/cases.txt): command lines,
// settings, profiles, genes files, job files, results files and run ids that
// deburr must refuse with one line on stderr and exit status 2, leaving a
// results file byte for byte as it was and creating none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
    const test::CommandResult good = test::run_deburr(
        {"train", "--db", *dir_ + "/good.db", "--name", "good", "--generations", "1", "--quiet"});
    ASSERT_EQ(good.status, 0) << good.err;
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
  const std::string before = test::read_file(dir + "/good.db");
  ASSERT_FALSE(before.empty());
  const test::CommandResult r = test::run_deburr(args);
  EXPECT_EQ(r.status, 2) << "cases.txt:" << c.line << ": " << shown << "\n" << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1)
      << "cases.txt:" << c.line << ": " << shown << "\n"
      << r.err;
  EXPECT_NE(r.err.find(c.mention), std::string::npos)
      << "cases.txt:" << c.line << ": " << shown << "\nexpected: " << c.mention << "\n"
      << r.err;
  EXPECT_EQ(test::read_file(dir + "/good.db"), before) << "cases.txt:" << c.line;
  for (const char* made : {"new.db", "typo.db", "x.db"}) {
    EXPECT_FALSE(std::filesystem::exists(dir + "/" + made))
        << "cases.txt:" << c.line << ": " << shown << "created " << made;
  }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInputs, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<BadInput>& case_info) {
                           return "line" + std::to_string(case_info.param.line);
                         });

TEST(BadInputCatalogue, HoldsEveryClass) { EXPECT_GE(catalogue().size(), 80u); }

}  // namespace
}  // namespace deburr
