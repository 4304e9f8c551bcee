// What the commands print for people: figures that count what their
// columns say, and tables and help that fit a terminal.
#include <gtest/gtest.h>

#include <sstream>

#include "support/run_command.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

// The lines of `text`.
std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The words of `line`, split at blanks.
std::vector<std::string> words_of(const std::string& line) {
  std::vector<std::string> words;
  std::istringstream in(line);
  for (std::string word; in >> word;) words.push_back(word);
  return words;
}

class Output : public test::TempDirTest {
 protected:
  std::string db() const { return dir + "/runs.db"; }

  // Trains `generations` generations of 10 into db() as `name`.
  void train(int generations, const std::string& name = "small") const {
    const test::CommandResult r =
        run_deburr({"train", "--db", db(), "--name", name, "--generations",
                    std::to_string(generations), "--population", "10", "--quiet"});
    ASSERT_EQ(r.status, 0) << r.err;
  }

  // The output of a command that must succeed.
  static std::string output_of(const std::vector<std::string>& args) {
    const test::CommandResult r = run_deburr(args);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  }
};

// A run of 100 generations showed 101 (the initial population counted too)
// under "gens"; the JSON keeps counting the generations stored.
TEST_F(Output, RunsCountsTheGenerationsAfterTheInitialPopulation) {
  train(7);
  const std::vector<std::string> lines = lines_of(output_of({"runs", "--db", db()}));
  ASSERT_EQ(lines.size(), 2u);
  const std::vector<std::string> header = words_of(lines[0]), row = words_of(lines[1]);
  ASSERT_EQ(header[5], "gens");
  EXPECT_EQ(row[5], "7") << lines[1];
  EXPECT_NE(output_of({"runs", "--db", db(), "--json"}).find("\"generations\":8"),
            std::string::npos);
}

// Names over 16 characters pushed the rest of their row out of line.
TEST_F(Output, RunsLinesUpRowsWhateverTheNamesLength) {
  train(1, "a name of thirty characters ok");
  train(1, "short");
  const std::vector<std::string> lines = lines_of(output_of({"runs", "--db", db()}));
  ASSERT_EQ(lines.size(), 3u);
  const std::size_t status = lines[0].find("status");
  EXPECT_EQ(lines[1].find("finished"), status) << lines[0] << "\n" << lines[1];
  EXPECT_EQ(lines[2].find("finished"), status) << lines[0] << "\n" << lines[2];
  EXPECT_EQ(lines[1].rfind("case1"), lines[0].rfind("cases"));
  EXPECT_EQ(lines[2].rfind("case1"), lines[0].rfind("cases"));
}

// show's header read "new evaluations", one column by its look: the
// generation's evaluations and the running total have a word each.
TEST_F(Output, ShowNamesTheGenerationsEvaluationsAndTheirTotalApart) {
  train(2);
  const std::vector<std::string> lines = lines_of(output_of({"show", "1", "--db", db()}));
  ASSERT_EQ(lines.size(), 6u);
  EXPECT_EQ(words_of(lines[2]),
            (std::vector<std::string>{"gen", "best", "removed", "left", "mm", "mean", "stddev",
                                      "evaluated", "cumulative", "wall", "s", "store", "s"}));
  // Generation 1: 9 evaluated (one elite carried over), 19 since generation 0.
  const std::vector<std::string> second = words_of(lines[4]);
  EXPECT_EQ(second[0], "1");
  EXPECT_EQ(second[6], "9");
  EXPECT_EQ(second[7], "19");
}

// jobs showed 401/401 for a job of 400 generations: the progress counts the
// generations after the initial population, of max_generations.
TEST_F(Output, JobsShowProgressOfMaxGenerations) {
  const std::string job = dir + "/job.toml";
  test::write_file(job, "[es]\npopulation = 10\n[stop]\nmax_generations = 3\n");
  ASSERT_EQ(run_deburr({"submit", job, "--db", db(), "--seeds", "1-2"}).status, 0);
  const std::vector<std::string> queued = lines_of(output_of({"jobs", "--db", db()}));
  ASSERT_EQ(queued.size(), 3u);
  EXPECT_EQ(words_of(queued[1])[6], "0/3") << queued[1];
  ASSERT_EQ(run_deburr({"worker", "--db", db(), "--once", "--max-jobs", "1", "--quiet"}).status, 0);
  const std::vector<std::string> after = lines_of(output_of({"jobs", "--db", db()}));
  EXPECT_EQ(words_of(after[1])[6], "3/3") << after[1];
  EXPECT_EQ(words_of(after[2])[6], "0/3") << after[2];
}

}  // namespace
}  // namespace deburr
