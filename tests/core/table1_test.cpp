// The embedded Table 1 equals the paper's (tests/data/paper/table1_initial_population.csv).
#include <gtest/gtest.h>

#include <fstream>

#include "core/numbers.hpp"
#include "core/rule_layout.hpp"
#include "support/test_data.hpp"

namespace deburr {
namespace {

double bound(std::string_view text) {
  if (text == "-inf") return -INFINITY;
  if (text == "inf") return INFINITY;
  return parse_finite(text).value();
}

TEST(Table1, EmbeddedTableEqualsThePapersCsv) {
  std::ifstream file(test::data_path("paper/table1_initial_population.csv"));
  ASSERT_TRUE(file);
  std::string line;
  int gene = 0;
  bool header = true;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const std::vector<std::string_view> f = split_list(line);
    ASSERT_GE(f.size(), 15u) << line;
    ASSERT_LT(gene, kGeneCount);
    // Which table and region this gene is.
    int table = 0;
    while (table + 1 < kTableCount && rule_tables()[table + 1].first_gene <= gene) ++table;
    const RuleTableLayout& layout = rule_tables()[table];
    int region = gene - layout.first_gene;
    EXPECT_EQ(f[0], layout.name) << line;
    EXPECT_EQ(f[1], std::to_string(region + 1)) << line;
    EXPECT_EQ(f[2], enum_name(layout.input)) << line;
    EXPECT_EQ(bound(f[3]), layout.lower(region)) << line;
    EXPECT_EQ(bound(f[4]), layout.upper(region)) << line;
    for (int c = 0; c < kTable1Count; ++c) {
      EXPECT_EQ(parse_finite(f[5 + c]).value(), table1_chromosome(c)[gene])
          << line << " chromosome " << c + 1;
    }
    ++gene;
  }
  EXPECT_EQ(gene, kGeneCount);
}

}  // namespace
}  // namespace deburr
