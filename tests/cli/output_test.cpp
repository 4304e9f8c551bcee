// What the commands print for people: figures that count what their
// columns say, and tables and help that fit a terminal.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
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

// The line of show's table header among `lines` (lines.size() if none).
std::size_t table_header(const std::vector<std::string>& lines) {
  const auto header = std::find_if(lines.begin(), lines.end(), [](const std::string& line) {
    const std::vector<std::string> words = words_of(line);
    return !words.empty() && words[0] == "gen";
  });
  return static_cast<std::size_t>(header - lines.begin());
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
  const std::size_t header = table_header(lines);
  // The header and generations 0 to 2.
  ASSERT_LT(header + 3, lines.size());
  EXPECT_EQ(words_of(lines[header]),
            (std::vector<std::string>{"gen", "best", "removed", "left", "mm", "case", "mean",
                                      "case", "min", "case", "cvar", "mean", "stddev", "evaluated",
                                      "cumulative", "wall", "s", "store", "s"}));
  // Generation 1: 9 evaluated (one elite carried over), 19 since generation 0.
  const std::vector<std::string> second = words_of(lines[header + 2]);
  EXPECT_EQ(second[0], "1");
  EXPECT_EQ(second[9], "9");
  EXPECT_EQ(second[10], "19");
}

// A run of one case: its best's case mean, min and CVaR are its one score,
// the fitness, in every generation; the legend under the table says so and
// fits a terminal.
TEST_F(Output, ShowGivesTheBestsCaseScoresWhichOneCaseMakesItsFitness) {
  train(2);
  const std::vector<std::string> lines = lines_of(output_of({"show", "1", "--db", db()}));
  const std::size_t header = table_header(lines);
  ASSERT_LT(header + 4, lines.size());
  for (std::size_t row = header + 1; row <= header + 3; ++row) {
    const std::vector<std::string> figures = words_of(lines[row]);
    ASSERT_GE(figures.size(), 7u) << lines[row];
    EXPECT_EQ(figures[4], figures[1]) << lines[row];  // case mean
    EXPECT_EQ(figures[5], figures[1]) << lines[row];  // case min
    EXPECT_EQ(figures[6], figures[1]) << lines[row];  // case cvar
  }
  bool explained = false;
  for (std::size_t line = header + 4; line < lines.size(); ++line) {
    explained |= lines[line].starts_with("case mean, case min, case cvar: ");
    EXPECT_LE(lines[line].size(), 80u) << lines[line];
  }
  EXPECT_TRUE(explained) << "no legend of the case scores under the table";
}

// jobs showed 401/401 for a job of 400 generations: the progress counts the
// generations after the initial population, of max_generations.
TEST_F(Output, ShowAndBestSayWhetherAnIndividualMeetsTheConstraintsAndByHowMuchItMisses) {
  const std::string job = dir + "/constrained.toml";
  {
    std::ofstream out(job);
    out << "cases = [\"case1\", \"case3\"]\n[es]\npopulation = 12\n[stop]\n"
           "max_generations = 1\n[constraints]\nburr_left = 1\nmax_force = 40\n";
  }
  const test::CommandResult r = run_deburr({"train", "--db", db(), "--config", job, "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  // The summary's best initial chromosome and trained rules both meet them.
  EXPECT_NE(r.out.find(" mm; feasible\n  trained rules (gen 1)"), std::string::npos) << r.out;
  const std::string shown = output_of({"show", "1", "--gen", "0", "--db", db()});
  // Table-1 chromosome 9 leaves 1.17 mm of burr on a case: 0.17 above the bound.
  EXPECT_NE(shown.find("individual 0 fitness 7.629798; feasible\n"), std::string::npos) << shown;
  EXPECT_NE(shown.find("individual 8 fitness -1000000.172995; infeasible, violation 0.172995; "
                       "missed by burr_left 0.173 mm\n"),
            std::string::npos)
      << shown;
  EXPECT_NE(output_of({"best", "1", "--db", db()}).find("; feasible), generation"),
            std::string::npos);
  train(1, "free");
  EXPECT_EQ(output_of({"show", "2", "--gen", "0", "--db", db()}).find("feasible"),
            std::string::npos);
}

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

// The commands deburr has, as `deburr --help` lists them.
const std::vector<std::string> kCommands = {
    "simulate", "train",  "resume",  "validate", "runs",     "show",      "best",
    "export",   "refine", "compare", "evaluate", "explain",  "rules",     "submit",
    "worker",   "jobs",   "cancel",  "serve",    "settings", "workpieces"};

// The top-level help wrapped each command's description into a paragraph:
// it lists each on one line, and every help fits 80 columns.
TEST_F(Output, HelpListsEachCommandOnOneLineAndFitsEightyColumns) {
  const std::vector<std::string> lines = lines_of(output_of({"--help"}));
  const auto listed = std::find(lines.begin(), lines.end(), "Subcommands:");
  ASSERT_NE(listed, lines.end());
  ASSERT_GT(lines.end() - listed, static_cast<long>(kCommands.size()));
  for (std::size_t c = 0; c < kCommands.size(); ++c) {
    EXPECT_EQ(words_of(listed[1 + c]).front(), kCommands[c]) << listed[1 + c];
  }
  EXPECT_EQ(listed[1 + kCommands.size()], "");
  for (const std::string& command : kCommands) {
    for (const std::string& line : lines_of(output_of({command, "--help"}))) {
      EXPECT_LE(line.size(), 80u) << command << " --help: " << line;
    }
  }
  for (const std::string& line : lines) EXPECT_LE(line.size(), 80u) << line;
  // The detail is under the command's own help.
  EXPECT_NE(output_of({"train", "--help"}).find("Without --config: the paper's job"),
            std::string::npos);
}

// Profile paths were the column headings, as long as the paths: a profile's
// column is headed by its file name, its path given below the table.
TEST_F(Output, EvaluateHeadsProfileColumnsWithTheirFileNames) {
  const std::string folder = dir + "/a folder with a long name for measured burrs";
  std::filesystem::create_directory(folder);
  const std::string profile = folder + "/edge.csv";
  test::write_file(profile, "x2,h\n0,0.001\n0.05,0.001\n");
  const std::vector<std::string> lines = lines_of(
      output_of({"evaluate", "--table1", "1", "--cases", "case1," + profile, "--threads", "1"}));
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0].find(folder), std::string::npos) << lines[0];
  EXPECT_EQ(words_of(lines[0]),
            (std::vector<std::string>{"rules", "objective", "case1", "edge.csv", "mean", "min"}));
  // Each cell ends under its heading's end.
  const std::size_t heading_end = lines[0].find("edge.csv") + 8;
  EXPECT_EQ(lines[1].rfind(" mm)") + 4, heading_end) << lines[1];
  EXPECT_EQ(lines[2], "edge.csv: " + profile);
}

// q, score1, count and fail_reason headed the per-individual tables with no
// word on what they are: a legend follows each table.
TEST_F(Output, TablesOfResultsExplainTheirTerseColumns) {
  train(1);
  const std::string legend = "q: the share of the possible improvement achieved";
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"show", "1", "--db", db(), "--gen", "0"},
        {"best", "1", "--db", db()},
        {"simulate", "--table1", "all"}}) {
    const std::string out = output_of(args);
    EXPECT_NE(out.find(legend), std::string::npos) << args[0] << ":\n" << out;
    for (const char* column : {"score1,", "count:", "fail_reason:", "time:"}) {
      EXPECT_NE(out.find(column), std::string::npos) << args[0] << ": " << column;
    }
  }
}

// export without --format was refused: it writes CSV, and says so in --help.
TEST_F(Output, ExportWritesCsvUnlessToldOtherwise) {
  train(1);
  const std::string csv = output_of({"export", "1", "--db", db()});
  EXPECT_EQ(csv.rfind("gen,idx,fitness,", 0), 0u) << csv.substr(0, 80);
  EXPECT_EQ(csv, output_of({"export", "1", "--db", db(), "--format", "csv"}));
  EXPECT_EQ(output_of({"export", "1", "--db", db(), "--json"}),
            output_of({"export", "1", "--db", db(), "--format", "json"}));
  EXPECT_NE(output_of({"export", "--help"}).find("(default: csv)"), std::string::npos);
}

}  // namespace
}  // namespace deburr
