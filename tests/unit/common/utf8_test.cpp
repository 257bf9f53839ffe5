#include "common/utf8.h"

#include <gtest/gtest.h>

namespace screener {
namespace {

TEST(Utf8Test, CountsCodePointsNotBytes) {
  EXPECT_EQ(CountCodePoints(""), 0u);
  EXPECT_EQ(CountCodePoints("abc"), 3u);
  EXPECT_EQ(CountCodePoints("\xc3\xa9t\xc3\xa9"), 3u);             // été
  EXPECT_EQ(CountCodePoints("\xe2\x82\xac\xf0\x9f\x98\x80"), 2u);  // € and an emoji
}

TEST(Utf8Test, PrintableExcerptEscapesEveryByteOutsidePrintableAscii) {
  EXPECT_EQ(PrintableExcerpt("abc-123", 64), "abc-123");
  EXPECT_EQ(PrintableExcerpt("a\xff"
                             "b",
                             64),
            "a\\xffb");
  EXPECT_EQ(PrintableExcerpt("\n\"\\\x7f", 64), "\\x0a\\x22\\x5c\\x7f");
  EXPECT_EQ(PrintableExcerpt(std::string(100, 'z'), 4), "zzzz...(100 bytes)");
  EXPECT_EQ(PrintableExcerpt("abcd", 4), "abcd");
}

}  // namespace
}  // namespace screener
