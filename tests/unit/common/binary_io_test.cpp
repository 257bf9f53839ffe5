#include "common/binary_io.h"

#include <gtest/gtest.h>

namespace screener::binary_io {
namespace {

TEST(BinaryIo, RoundTripsValuesArraysAndStrings) {
  Writer w("MAGIC");
  w.U64(7);
  w.F64(0.25);
  w.Array(std::vector<float>{1.0f, 2.0f});
  w.Str("abc");
  const std::string bytes = w.Take();
  Reader r(bytes, "MAGIC");
  std::uint64_t u = 0;
  double d = 0;
  std::vector<float> v;
  std::string s;
  ASSERT_TRUE(r.U64(&u) && r.F64(&d) && r.Array(&v) && r.Str(&s));
  EXPECT_EQ(u, 7u);
  EXPECT_EQ(d, 0.25);
  EXPECT_EQ(v, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_EQ(s, "abc");
  EXPECT_TRUE(r.at_end());
}

// Found by tests/fuzz/binary_readers_fuzzer.cpp: an empty array copied into
// an empty vector called memcpy with a null destination (undefined).
TEST(BinaryIo, ReadsAnEmptyArray) {
  Writer w("M");
  w.Array(std::vector<double>{});
  const std::string bytes = w.Take();
  Reader r(bytes, "M");
  std::vector<double> v;
  EXPECT_TRUE(r.Array(&v));
  EXPECT_TRUE(v.empty());
  EXPECT_TRUE(r.at_end());
}

TEST(BinaryIo, RefusesWrongMagicTruncationAndHugeSizes) {
  EXPECT_FALSE(Reader("XY", "MAGIC").ok());
  Writer w("M");
  w.U64(1000);  // an array of 1000 floats, with none following
  const std::string bytes = w.Take();
  Reader r(bytes, "M");
  std::vector<float> v;
  EXPECT_FALSE(r.Array(&v));
  EXPECT_FALSE(r.ok());
}

}  // namespace
}  // namespace screener::binary_io
