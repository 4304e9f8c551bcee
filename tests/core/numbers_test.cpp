// Splitting the lists deburr reads: every piece in order, empty ones too.
#include <gtest/gtest.h>

#include "core/numbers.hpp"

namespace deburr {
namespace {

using Pieces = std::vector<std::string_view>;

TEST(SplitList, KeepsEveryPieceBetweenCommasEmptyOnesToo) {
  EXPECT_EQ(split_list("case1,case2"), (Pieces{"case1", "case2"}));
  EXPECT_EQ(split_list("1,,2"), (Pieces{"1", "", "2"}));
  EXPECT_EQ(split_list(",a,"), (Pieces{"", "a", ""}));
  EXPECT_EQ(split_list(""), (Pieces{""}));
}

TEST(SplitList, SplitsAtAnyOfTheSeparatorsGiven) {
  EXPECT_EQ(split_list("1 2,\t3", " \t,"), (Pieces{"1", "2", "", "3"}));
  EXPECT_EQ(split_numbers(" 1 2,\t3\n"), (Pieces{"1", "2", "3"}));
}

}  // namespace
}  // namespace deburr
