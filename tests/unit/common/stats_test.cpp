#include "common/stats.h"

#include <gtest/gtest.h>

namespace screener {
namespace {

TEST(MetricsAuc, HandComputedValues) {
  // Perfect ranking, inverted ranking, and a hand-counted mixed case.
  EXPECT_DOUBLE_EQ(RocAuc({0.1, 0.2, 0.8, 0.9}, {0, 0, 1, 1}), 1.0);
  EXPECT_DOUBLE_EQ(RocAuc({0.9, 0.8, 0.2, 0.1}, {0, 0, 1, 1}), 0.0);
  // Positives at 0.35, 0.8; negatives at 0.1, 0.4, 0.9. Pairs won: 0.35>0.1;
  // 0.8>0.1, 0.8>0.4 -> 3 of 6.
  EXPECT_DOUBLE_EQ(RocAuc({0.1, 0.35, 0.4, 0.8, 0.9}, {0, 1, 0, 1, 0}), 0.5);
  // Ties count one half: one positive tied with one negative.
  EXPECT_DOUBLE_EQ(RocAuc({0.5, 0.5}, {1, 0}), 0.5);
  EXPECT_DOUBLE_EQ(RocAuc({0.2, 0.5, 0.5}, {0, 1, 0}), 0.75);
  EXPECT_DOUBLE_EQ(RocAuc({0.3, 0.4}, {1, 1}), 0.5);  // one class only
}

TEST(MetricsThresholded, ConfusionCountsAndRates) {
  // labels:  1    1    1    0    0    0    0
  // preds:   1    1    0    1    0    0    0   (threshold 0.5)
  BinaryMetrics m = ComputeMetrics({0.9, 0.6, 0.4, 0.7, 0.2, 0.1, 0.3}, {1, 1, 1, 0, 0, 0, 0});
  EXPECT_EQ(m.tp, 2u);
  EXPECT_EQ(m.fn, 1u);
  EXPECT_EQ(m.fp, 1u);
  EXPECT_EQ(m.tn, 3u);
  EXPECT_DOUBLE_EQ(m.sensitivity, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(m.specificity, 3.0 / 4.0);
  EXPECT_DOUBLE_EQ(m.f1, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(m.accuracy, 5.0 / 7.0);
}

TEST(MetricsThresholded, DegenerateCasesAreZeroNotNaN) {
  BinaryMetrics m = ComputeMetrics({0.1, 0.2}, {0, 0});
  EXPECT_EQ(m.sensitivity, 0.0);
  EXPECT_EQ(m.f1, 0.0);
  EXPECT_EQ(m.specificity, 1.0);
  EXPECT_EQ(m.auc, 0.5);
}

TEST(MetricsSummary, MeanAndSampleSd) {
  MeanSd s = Summarise({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  EXPECT_NEAR(s.sd, 1.2909944487358056, 1e-12);
  EXPECT_EQ(Summarise({7.0}).sd, 0.0);
  EXPECT_EQ(Summarise({}).mean, 0.0);
}

}  // namespace
}  // namespace screener
