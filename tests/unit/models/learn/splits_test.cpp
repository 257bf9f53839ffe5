#include "models/learn/splits.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

namespace screener {
namespace {

std::vector<int> Cohort(int mci, int nl) {
  std::vector<int> y(mci, 1);
  y.insert(y.end(), nl, 0);
  return y;
}

TEST(Splits, DefaultCohortIsStratifiedAndDisjoint) {
  const std::vector<int> y = Cohort(14, 27);
  auto splits = StratifiedShuffleSplits(y, {});
  ASSERT_TRUE(splits.ok()) << splits.status().ToString();
  ASSERT_EQ(splits->size(), 10u);
  std::set<std::vector<std::size_t>> distinct;
  for (const Split& s : *splits) {
    EXPECT_EQ(s.train.size() + s.test.size(), y.size());
    std::set<std::size_t> all(s.train.begin(), s.train.end());
    for (std::size_t t : s.test) EXPECT_TRUE(all.insert(t).second) << "participant on both sides";
    EXPECT_EQ(all.size(), y.size());
    int test_mci = 0;
    for (std::size_t t : s.test) test_mci += y[t];
    EXPECT_EQ(test_mci, 5);             // round(0.35 * 14)
    EXPECT_EQ(s.test.size(), 5u + 9u);  // + round(0.35 * 27)
    distinct.insert(s.test);
  }
  EXPECT_GT(distinct.size(), 5u);  // the splits actually differ
}

TEST(Splits, SameSeedSameSplitsOtherSeedOther) {
  const std::vector<int> y = Cohort(14, 27);
  SplitOptions a, b;
  b.seed = a.seed + 1;
  auto s1 = StratifiedShuffleSplits(y, a), s2 = StratifiedShuffleSplits(y, a),
       s3 = StratifiedShuffleSplits(y, b);
  ASSERT_TRUE(s1.ok() && s2.ok() && s3.ok());
  EXPECT_EQ((*s1)[3].test, (*s2)[3].test);
  EXPECT_NE((*s1)[0].test, (*s3)[0].test);
}

TEST(Splits, RefusesOneClassAndTinyClasses) {
  auto one = StratifiedShuffleSplits(Cohort(0, 10), {});
  ASSERT_FALSE(one.ok());
  EXPECT_THAT(one.status().message(), ::testing::HasSubstr("no participant of class MCI"));
  auto tiny = StratifiedShuffleSplits(Cohort(1, 10), {});
  ASSERT_FALSE(tiny.ok());
  EXPECT_THAT(tiny.status().message(), ::testing::HasSubstr("class MCI has 1 participant"));
  // Two members: one on each side, never zero in train.
  auto two = StratifiedShuffleSplits(Cohort(2, 10), {});
  ASSERT_TRUE(two.ok());
  for (const Split& s : *two) {
    int train_mci = 0;
    for (std::size_t t : s.train) train_mci += t < 2;
    EXPECT_EQ(train_mci, 1);
  }
}

}  // namespace
}  // namespace screener
