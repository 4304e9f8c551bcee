// deburr as a user runs it: exit status, output and one-line errors.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "core/numbers.hpp"
#include "optimizer/workpiece_set.hpp"
#include "support/run_command.hpp"
#include "support/sql.hpp"
#include "support/temp_dir_test.hpp"

namespace deburr {
namespace {

using test::run_deburr;

// A bad-input run: status 2, nothing on stdout, one line on stderr that
// contains `mention`.
void expect_one_line_error(const std::vector<std::string>& args, const std::string& mention) {
  test::CommandResult r = run_deburr(args);
  std::string call;
  for (const std::string& a : args) call += a + " ";
  EXPECT_EQ(r.status, 2) << call << "\n" << r.err;
  EXPECT_EQ(test::count_lines(r.err), 1) << call << "\n" << r.err;
  EXPECT_NE(r.err.find(mention), std::string::npos) << call << "\n" << r.err;
  EXPECT_TRUE(r.out.empty()) << call;
}

class Cli : public test::TempDirTest {};

TEST_F(Cli, SimulateJsonHasEveryField) {
  test::CommandResult r = run_deburr({"simulate", "--case", "case2", "--table1", "1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.out), 1);
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"score", "score1", "score2", "time_term", "count", "fail_reason", "max_abs_f1",
        "max_abs_f2", "max_gouge", "max_burr_left", "q", "removed_frac", "objective"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["fail_reason"], "none");
  EXPECT_EQ(j["count"], 559);
  EXPECT_EQ(j["objective"], "line");
}

TEST_F(Cli, BothObjectivesOnTheSamePass) {
  test::CommandResult line = run_deburr({"simulate", "--case", "case2", "--table1", "1"});
  test::CommandResult paper = run_deburr(
      {"simulate", "--case", "case2", "--table1", "1", "--set", "objective=paper", "--json"});
  ASSERT_EQ(line.status, 0) << line.err;
  ASSERT_EQ(paper.status, 0) << paper.err;
  // The readable summary puts the burr removed and the burr left beside the score.
  EXPECT_NE(line.out.find("score          8.025920  (line objective"), std::string::npos)
      << line.out;
  EXPECT_NE(line.out.find("burr removed   76.1%"), std::string::npos) << line.out;
  EXPECT_NE(line.out.find("max burr left  0.4620 mm"), std::string::npos) << line.out;
  const nlohmann::json j = nlohmann::json::parse(paper.out);
  EXPECT_EQ(j["objective"], "paper");
  EXPECT_EQ(j["q"], 1.0);
  EXPECT_NEAR(j["score"].get<double>(), 24.58351162, 1e-8);
  EXPECT_NEAR(j["removed_frac"].get<double>(), 0.760623, 1e-6);  // the same pass
  expect_one_line_error({"simulate", "--set", "objective=fast"}, "line | paper");
}

TEST_F(Cli, OutputThatCannotBeWrittenIsAnError) {
  for (const char* args : {" settings", " --help", " simulate --help"}) {
    const std::string command =
        std::string(DEBURR_BINARY) + args + " > /dev/full 2> " + dir + "/err.txt";
    const int status = std::system(command.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 2) << args;
    EXPECT_NE(test::read_file(dir + "/err.txt").find("writing the output failed"),
              std::string::npos)
        << args;
  }
}

TEST_F(Cli, WholeNumbersWithALeadingZeroAreDecimal) {
  const std::string path = dir + "/zero.db";
  const test::CommandResult r = test::run_deburr(
      {"train", "--db", path, "--seed", "010", "--population", "012", "--generations", "0", "-q"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::sql_value(path, "SELECT seed FROM runs"), "10");  // CLI11 alone reads 8
  EXPECT_EQ(test::sql_value(path, "SELECT count(*) FROM individuals"), "12");
}

// Floating-point options and --set took " 1", "1 " and "1\n", which the
// whole-number options refused: every number is now read strictly alike.
TEST_F(Cli, NumbersWithBlanksOrControlCharactersAreRefusedByEveryOption) {
  const std::string db = dir + "/new.db";
  // `serve` on an address it cannot listen on ends at once, had it started.
  const std::vector<std::vector<std::string>> commands = {
      {"train", "--db", db, "--heartbeat"},
      {"train", "--db", db, "--lease-timeout"},
      {"train", "--db", db, "--commit-interval"},
      {"worker", "--db", db, "--once", "--poll"},
      {"refine", "1", "--db", db, "--step"},
      {"explain", "1", "--db", db, "--shift"},
      {"serve", "--db", db, "--listen", "nowhere", "--request-timeout"},
      {"serve", "--db", db, "--listen", "nowhere", "--response-timeout"},
      {"train", "--db", db, "--seed"},
  };
  for (const std::string value : {" 1", "1 ", "1\n", "\t1", "1\x01"}) {
    for (std::vector<std::string> args : commands) {
      const std::string option = args.back();
      args.push_back(value);
      const std::string number = option == "--seed" ? "a whole number" : "a finite number";
      expect_one_line_error(args, option + ": '");
      expect_one_line_error(args, "' is not " + number);
    }
  }
  for (const std::string value : {" 1e-4", "1e-4 ", "1e-4\n", "\t1e-4", "1e-4\x01"}) {
    expect_one_line_error({"simulate", "--set", "kb=" + value}, "setting kb: '");
    expect_one_line_error({"simulate", "--set", "kb=" + value}, "' is not a finite number");
  }
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST_F(Cli, RunNamesWithControlCharactersAreRefused) {
  for (const char* name : {"a\nb", "a\tb", "\x1b[31mred"}) {
    const test::CommandResult r =
        test::run_deburr({"train", "--db", dir + "/names.db", "--name", name, "-q"});
    EXPECT_EQ(r.status, 2);
    EXPECT_NE(r.err.find("control character"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir + "/names.db"));
}

TEST_F(Cli, ControlCharactersInErrorsAreEscaped) {
  test::CommandResult r = run_deburr({"simulate", "--case", "case\r\x1b[2Jx"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(test::count_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("case\\x0d\\x1b[2Jx"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);
  EXPECT_EQ(r.err.find('\x1b'), std::string::npos);
}

TEST_F(Cli, CommandsThatNeedAResultsFileNeitherCreateNorChangeOne) {
  const std::string typo = dir + "/typo.db", empty = dir + "/empty.db";
  expect_one_line_error({"resume", "1", "--db", typo}, "no results database");
  expect_one_line_error({"refine", "1", "--db", typo}, "no results database");
  EXPECT_FALSE(std::filesystem::exists(typo));
  test::write_file(empty, "");
  expect_one_line_error({"resume", "1", "--db", empty}, "holds no deburr results");
  EXPECT_EQ(std::filesystem::file_size(empty), 0u);
}

TEST_F(Cli, AllDigitRunNamesAreRefused) {
  expect_one_line_error({"train", "--db", dir + "/t.db", "--name", "42"}, "not all digits");
  EXPECT_FALSE(std::filesystem::exists(dir + "/t.db"));
}

TEST_F(Cli, TrainTakesTheObjectiveFromSet) {
  const std::string db = dir + "/t.db";
  test::CommandResult r = run_deburr(
      {"train", "--db", db, "--generations", "2", "--quiet", "--set", "objective=paper"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("score (paper)"), std::string::npos) << r.out;
  test::CommandResult runs = run_deburr({"runs", "--db", db, "--json"});
  EXPECT_EQ(nlohmann::json::parse(runs.out)[0]["objective"], "paper");
  test::CommandResult settings = run_deburr({"settings", "--json"});
  bool listed = false;
  for (const auto& field : nlohmann::json::parse(settings.out)) {
    if (field["name"] != "objective") continue;
    listed = true;
    EXPECT_EQ(field["default"], "line");
    EXPECT_EQ(field["choices"], (nlohmann::json{"line", "paper"}));
  }
  EXPECT_TRUE(listed);

  // The printed job file takes --set, so it can start a paper job.
  test::CommandResult job =
      run_deburr({"train", "--print-default-job", "--set", "objective=paper"});
  EXPECT_NE(job.out.find("objective = \"paper\""), std::string::npos) << job.out;
  expect_one_line_error({"train", "--print-default-job", "--set", "objective=x"}, "line | paper");

  // Rows under different objectives are said to be.
  test::CommandResult mixed =
      run_deburr({"evaluate", "--db", db, "--run", "1", "--table1", "1", "--cases", "case1"});
  ASSERT_EQ(mixed.status, 0) << mixed.err;
  EXPECT_NE(mixed.out.find("note: the rows are scored under different objectives"),
            std::string::npos)
      << mixed.out;
}

TEST_F(Cli, SetAndGenesFileChangeTheResult) {
  std::string genes = dir + "/genes.txt";
  // Table-1 chromosome 4, comma separated over several lines.
  test::write_file(genes,
                   "-3,-2,1,9,11,16\n-3,5,7\n-5,-4,-2,1,3,9\n-2,3,15\n-5,-4,1,3,8,10\n"
                   "-4,10,15\n-4,-2,-1,0\n2,0,-6\n");
  test::CommandResult a =
      run_deburr({"simulate", "--genes", genes, "--set", "softness=0", "--json"});
  test::CommandResult b =
      run_deburr({"simulate", "--table1", "4", "--set", "softness=0", "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["score"], jb["score"]);
  EXPECT_EQ(ja["count"], 554);  // the reference's crisp case1 chromosome 4
}

// A genes file saved with a UTF-8 byte order mark was refused, the mark
// invisible in the message; profiles and job files took it.
TEST_F(Cli, AGenesFileWithAByteOrderMarkReadsAsWithout) {
  const std::string plain = dir + "/plain.genes", marked = dir + "/marked.genes";
  const std::string genes =
      "-3,-2,1,9,11,16\n-3,5,7\n-5,-4,-2,1,3,9\n-2,3,15\n-5,-4,1,3,8,10\n-4,10,15\n-4,-2,-1,0\n"
      "2,0,-6\n";
  test::write_file(plain, genes);
  test::write_file(marked, "\xef\xbb\xbf" + genes);
  const test::CommandResult a = run_deburr({"simulate", "--genes", plain, "--json"});
  const test::CommandResult b = run_deburr({"simulate", "--genes", marked, "--json"});
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  nlohmann::json ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  ja.erase("rules");  // the file's name
  jb.erase("rules");
  EXPECT_EQ(ja, jb);
  // A mark inside the file is not skipped, and shows in the message.
  test::write_file(marked, "-3,\xef\xbb\xbf" + genes.substr(3));
  expect_one_line_error({"simulate", "--genes", marked},
                        "gene 2 '\\xef\\xbb\\xbf-2' is not a finite number");
}

TEST_F(Cli, TraceAndSurfaceFiles) {
  std::string trace = dir + "/trace.csv", surface = dir + "/surface.csv";
  test::CommandResult r =
      run_deburr({"simulate", "--case", "case1", "--trace", trace, "--surface", surface, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  int count = nlohmann::json::parse(r.out)["count"];
  std::ifstream t(trace), s(surface);
  std::string trace_text((std::istreambuf_iterator<char>(t)), {});
  std::string surface_text((std::istreambuf_iterator<char>(s)), {});
  EXPECT_EQ(test::count_lines(trace_text), count + 1);  // a header and a row per control instant
  EXPECT_EQ(trace_text.rfind("t,x1,x2,", 0), 0u);
  EXPECT_EQ(test::count_lines(surface_text), 510 + 1);
  EXPECT_EQ(surface_text.rfind("x2,initial,final", 0), 0u);
}

// A named pipe that no process opened for writing (reading) made every
// command that reads (writes) it wait for ever.
TEST_F(Cli, ANamedPipeNobodyWritesToIsRefusedAsAnInput) {
  const std::string pipe = dir + "/pipe", fll = dir + "/pipe.fll", job = dir + "/job.toml";
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  ASSERT_EQ(mkfifo(fll.c_str(), 0600), 0);
  test::write_file(job, "cases = [\"pipe\"]\n");  // a profile, relative to the job file
  const std::string db = dir + "/new.db";
  const std::string refusal = "it is a pipe with nothing to read and no process writing to it";
  expect_one_line_error({"simulate", "--genes", pipe}, "genes file '" + pipe + "': " + refusal);
  expect_one_line_error({"simulate", "--profile", pipe}, refusal);
  expect_one_line_error({"simulate", "--rules", fll}, refusal);
  expect_one_line_error({"rules", "--table1", "1", "--outputs-at", pipe}, refusal);
  expect_one_line_error({"evaluate", "--table1", "1", "--cases", pipe}, refusal);
  expect_one_line_error({"train", "--config", pipe, "--db", db}, refusal);
  expect_one_line_error({"train", "--config", job, "--db", db}, refusal);
  expect_one_line_error({"submit", pipe, "--db", db}, refusal);
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST_F(Cli, ANamedPipeNobodyReadsIsRefusedAsAnOutput) {
  const std::string pipe = dir + "/pipe";
  ASSERT_EQ(mkfifo(pipe.c_str(), 0600), 0);
  expect_one_line_error({"simulate", "--trace", pipe}, "--trace '" + pipe +
                                                           "' is a pipe that no "
                                                           "process reads: start its reader first");
  expect_one_line_error({"simulate", "--surface", pipe, "--trace", dir + "/trace.csv"},
                        "--surface '" + pipe + "' is a pipe that no process reads");
  EXPECT_FALSE(std::filesystem::exists(dir + "/trace.csv"));
}

// Pipes that a process writes or reads, as bash's process substitution makes
// them, are read and written whole; a job file from one is stored as given
// (it was read twice, the second time empty).
TEST_F(Cli, PipesWithAWriterOrAReaderAreReadAndWrittenWhole) {
  const std::string genes = dir + "/g.genes", job = dir + "/job.toml", db = dir + "/t.db";
  test::write_file(genes,
                   "-3 -2 -1 0 1 2 3 -3 -2 -1 0 1 2 3 -3 -2 -1 0 1 2 3 -3 -2 -1 0 1 2 3 1 2 3 "
                   "4 5 6\n");
  test::write_file(job, "name = \"piped\"\n[stop]\nmax_generations = 1\n");
  const std::string deburr = DEBURR_BINARY;
  const std::string script = deburr + " simulate --genes <(cat " + genes + ") --trace >(cat > " +
                             dir + "/piped.csv) --json > " + dir + "/piped.json && wait $! && " +
                             deburr + " simulate --genes " + genes + " --trace " + dir +
                             "/file.csv --json > " + dir + "/file.json && " + deburr +
                             " train --config <(cat " + job + ") --db " + db + " -q";
  ASSERT_EQ(std::system(("bash -c '" + script + "'").c_str()), 0);
  nlohmann::json piped = nlohmann::json::parse(test::read_file(dir + "/piped.json"));
  nlohmann::json file = nlohmann::json::parse(test::read_file(dir + "/file.json"));
  piped.erase("rules");  // the file's name
  file.erase("rules");
  EXPECT_EQ(piped, file);
  EXPECT_EQ(test::read_file(dir + "/piped.csv"), test::read_file(dir + "/file.csv"));
  EXPECT_EQ(test::sql_value(db, "SELECT name FROM runs"), "piped");
  EXPECT_EQ(test::sql_value(db, "SELECT job_given FROM runs"), test::read_file(job));
}

TEST_F(Cli, ProfileCase) {
  std::string profile = dir + "/burr.csv";
  test::write_file(profile, "x2,h\n0.005,0\n0.01,0.001\n0.04,0.001\n0.045,0\n");
  test::CommandResult r = run_deburr({"simulate", "--profile", profile, "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["fail_reason"], "none");
}

TEST_F(Cli, CsvExportQuotesACaseNameWithACommaOrQuote) {
  const std::string profile = dir + "/burr, \"measured\".csv";
  test::write_file(profile, "x2,h\n0.005,0\n0.01,0.001\n0.04,0.001\n0.045,0\n");
  test::write_file(dir + "/job.toml", "cases = ['burr, \"measured\".csv']\n");
  const std::string db = dir + "/t.db";
  ASSERT_EQ(run_deburr({"train", "--config", dir + "/job.toml", "--db", db, "--generations", "0",
                        "--quiet"})
                .status,
            0);
  test::CommandResult csv = run_deburr({"export", "1", "--db", db, "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_NE(csv.out.find(",,\"burr, \"\"measured\"\".csv\","), std::string::npos) << csv.out;
}

// The CSV's constraint columns come last, after the genes: empty for a run
// without constraints, feasible (1 or 0), the violation and each bound's
// miss (empty for a bound not set) for a run with them.
TEST_F(Cli, CsvExportEndsWithEachIndividualsStandingAgainstTheConstraints) {
  const std::string db = dir + "/t.db";
  ASSERT_EQ(
      run_deburr({"train", "--db", db, "--generations", "0", "--population", "2", "-q"}).status, 0);
  test::write_file(dir + "/bounded.toml", "[constraints]\nburr_left = 1e-3\n");
  ASSERT_EQ(run_deburr({"train", "--config", dir + "/bounded.toml", "--db", db, "--generations",
                        "0", "--population", "2", "-q"})
                .status,
            0);
  const std::string plain = run_deburr({"export", "1", "--db", db, "--format", "csv"}).out;
  const std::string header = plain.substr(0, plain.find('\n'));
  EXPECT_EQ(header.substr(header.find(",g34,")),
            ",g34,feasible,violation,burr_left_miss,gouge_miss,max_force_miss,removed_miss");
  EXPECT_EQ(plain.substr(plain.size() - 7), ",,,,,,\n") << plain;
  const std::string bounded = run_deburr({"export", "2", "--db", db, "--format", "csv"}).out;
  const std::string last = bounded.substr(bounded.rfind('\n', bounded.size() - 2) + 1);
  const nlohmann::json ind =
      nlohmann::json::parse(run_deburr({"export", "2", "--db", db, "--json"}).out)["individuals"]
          .back()["constraints"];
  EXPECT_EQ(ind["feasible"], false);  // no pass leaves a burr below 1 µm
  EXPECT_NE(last.find(fmt::format(",0,{},{},,,\n", ind["violation"].get<double>(),
                                  ind["burr_left_miss"].get<double>())),
            std::string::npos)
      << last;
}

TEST_F(Cli, AllTableOneChromosomesPrintATable) {
  test::CommandResult r = run_deburr({"simulate", "--table1", "all"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::count_lines(r.out), 15);  // title, header, ten rows, the columns' legend
  EXPECT_NE(r.out.find("table1 10"), std::string::npos);
}

TEST_F(Cli, BadInputGivesOneLineErrorsAndStatusTwo) {
  std::string short_genes = dir + "/short.txt", bad_genes = dir + "/bad.txt";
  std::string bad_csv = dir + "/bad.csv";
  test::write_file(short_genes, "1 2 3");
  std::string ones;
  for (int i = 0; i < 33; ++i) ones += " 1";
  test::write_file(bad_genes, "x" + ones);  // 34 tokens, the first not a number
  test::write_file(bad_csv, "x2,h\n0,0\n0.01;0.001\n");
  expect_one_line_error({"simulate", "--case", "case9"}, "case9");
  expect_one_line_error({"simulate", "--genes", short_genes}, "expected 34 numbers, found 3");
  expect_one_line_error({"simulate", "--genes", bad_genes}, "'x' is not a finite number");
  expect_one_line_error({"simulate", "--genes", dir + "/missing.txt"}, "cannot read");
  expect_one_line_error({"simulate", "--set", "bogus=1"}, "unknown setting 'bogus'");
  expect_one_line_error({"simulate", "--set", "softness=2"}, "softness");
  expect_one_line_error({"simulate", "--set", "kb=abc"}, "not a finite number");
  expect_one_line_error({"simulate", "--profile", dir + "/missing.csv"}, "cannot read");
  expect_one_line_error({"simulate", "--profile", bad_csv}, "bad.csv:3");
  expect_one_line_error({"simulate", "--profile", dir}, "cannot read");
  expect_one_line_error({"simulate", "--profile", "/dev/zero"}, "larger than 16 MiB");
  expect_one_line_error({"simulate", "--genes", "/dev/zero"}, "larger than 16 MiB");
  expect_one_line_error({"simulate", "--table1", "11"}, "--table1");
  expect_one_line_error({"simulate", "--table1", "x"}, "--table1");
  expect_one_line_error({"simulate", "--table1", "1", "--genes", short_genes}, "excludes");
  expect_one_line_error({"simulate", "--frobnicate"}, "frobnicate");
  expect_one_line_error({"simulate", "--trace", dir + "/no/such/dir/t.csv"}, "cannot write");
  expect_one_line_error({}, "subcommand");
  expect_one_line_error({"bogus"}, "unknown command 'bogus'");
}

TEST_F(Cli, HelpDocumentsTheOptions) {
  test::CommandResult r = run_deburr({"simulate", "--help"});
  EXPECT_EQ(r.status, 0);
  for (const char* option :
       {"--case", "--profile", "--table1", "--genes", "--set", "--trace", "--surface", "--json"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  }
  test::CommandResult settings = run_deburr({"settings"});
  EXPECT_EQ(settings.status, 0);
  EXPECT_NE(settings.out.find("C_fri"), std::string::npos);
}

}  // namespace
}  // namespace deburr

namespace deburr {
namespace {

TEST(Evaluate, RulesTimesCasesAgreeWithSimulate) {
  test::CommandResult r = test::run_deburr(
      {"evaluate", "--table1", "1", "--table1", "4", "--cases", "case1,case2,case3", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  nlohmann::json rows = nlohmann::json::parse(r.out);
  ASSERT_EQ(rows.size(), 2u);
  ASSERT_EQ(rows[0]["results"].size(), 3u);
  for (int row = 0; row < 2; ++row) {
    double sum = 0, min = 1e300;
    for (int c = 0; c < 3; ++c) {
      const std::string n = row == 0 ? "1" : "4";
      nlohmann::json single =
          nlohmann::json::parse(test::run_deburr({"simulate", "--table1", n, "--case",
                                                  "case" + std::to_string(c + 1), "--json"})
                                    .out);
      EXPECT_EQ(rows[row]["results"][c]["score"], single["score"]);
      EXPECT_EQ(rows[row]["results"][c]["count"], single["count"]);
      sum += single["score"].get<double>() / 3;
      min = std::min(min, single["score"].get<double>());
    }
    EXPECT_EQ(rows[row]["mean"].get<double>(), sum);
    EXPECT_EQ(rows[row]["min"].get<double>(), min);
  }
  test::CommandResult table = test::run_deburr({"evaluate", "--table1", "all", "--cases", "case1"});
  EXPECT_EQ(test::count_lines(table.out), 11);
}

class EvaluateSets : public test::TempDirTest {};

// Each workpiece of a named set is scored under its own settings, as
// simulate scores its profile with those settings set.
TEST_F(EvaluateSets, ASetStandsForEachWorkpieceWithItsOwnSettings) {
  const std::string set = dir + "/set";
  ASSERT_EQ(test::run_deburr({"workpieces", "--seed", "2", "--count", "3", "--out", set}).status,
            0);
  test::CommandResult r = test::run_deburr(
      {"evaluate", "--table1", "1", "--cases", set + "/workpieces.toml,case1", "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json results = nlohmann::json::parse(r.out)[0]["results"];
  ASSERT_EQ(results.size(), 4u);
  const std::vector<WorkpieceSpec> specs = read_workpiece_manifest(set + "/workpieces.toml");
  for (std::size_t i = 0; i < specs.size(); ++i) {
    std::vector<std::string> simulate = {
        "simulate", "--table1", "1", "--profile", set + "/" + specs[i].name + ".csv", "--json"};
    for (const SettingValue& own : specs[i].settings) {
      simulate.insert(simulate.end(), {"--set", own.name + "=" + format_number(own.value)});
    }
    const nlohmann::json single = nlohmann::json::parse(test::run_deburr(simulate).out);
    EXPECT_EQ(results[i]["score"], single["score"]) << specs[i].name;
    EXPECT_EQ(results[i]["removed_frac"], single["removed_frac"]) << specs[i].name;
  }
}

TEST(Evaluate, BadInput) {
  expect_one_line_error({"evaluate"}, "name the rules");
  expect_one_line_error({"evaluate", "--table1", "12"}, "--table1");
  expect_one_line_error({"evaluate", "--table1", "1", "--cases", "case4"}, "unknown case 'case4'");
  expect_one_line_error({"evaluate", "--run", "1", "--db", "/nonexistent/x.db"},
                        "no results database");
}

}  // namespace
}  // namespace deburr
