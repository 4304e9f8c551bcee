#include "core/text_file.hpp"

#include <gtest/gtest.h>

namespace deburr {
namespace {

TEST(Utf8, WellFormedTextPasses) {
  EXPECT_TRUE(is_utf8(""));
  EXPECT_TRUE(is_utf8("x2,h\n0.01,0.001\n"));
  EXPECT_TRUE(is_utf8("H\xc3\xb6he \xe2\x82\xac \xf0\x9f\x94\xa7"));  // ö, €, U+1F527
  EXPECT_TRUE(is_utf8("\xf4\x8f\xbf\xbf"));                           // U+10FFFF
}

TEST(Utf8, MalformedTextFails) {
  EXPECT_FALSE(is_utf8("H\xf6he"));           // Latin-1
  EXPECT_FALSE(is_utf8("\xc3"));              // cut short
  EXPECT_FALSE(is_utf8("\xc3x"));             // not a continuation byte
  EXPECT_FALSE(is_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(is_utf8("\xe0\x80\xaf"));      // overlong, three bytes
  EXPECT_FALSE(is_utf8("\xed\xa0\x80"));      // a surrogate
  EXPECT_FALSE(is_utf8("\xf4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(is_utf8("\x80"));              // a lone continuation byte
  EXPECT_FALSE(is_utf8("\xff"));
}

TEST(ByteOrderMark, OnlyALeadingMarkIsDropped) {
  EXPECT_EQ(without_utf8_bom("\xef\xbb\xbf"
                             "1 2"),
            "1 2");
  EXPECT_EQ(without_utf8_bom("1 2"), "1 2");
  EXPECT_EQ(without_utf8_bom(""), "");
  EXPECT_EQ(without_utf8_bom("1 \xef\xbb\xbf"
                             "2"),
            "1 \xef\xbb\xbf"
            "2");
  EXPECT_EQ(without_utf8_bom("\xef\xbb"), "\xef\xbb");  // cut short: not a mark
}

}  // namespace
}  // namespace deburr
