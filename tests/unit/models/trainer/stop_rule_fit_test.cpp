#include "models/trainer/stop_rule_fit.h"

#include <gtest/gtest.h>

namespace screener {
namespace {

// A path whose P(MCI) moves linearly from `from` to `to` over `n` answers.
HeldOutPath Ramp(int label, double from, double to, int n) {
  HeldOutPath p;
  p.label = label;
  for (int i = 0; i <= n; ++i) p.p_mci.push_back(from + (to - from) * i / n);
  return p;
}

TEST(StopRuleTest, StopsOnlyWhenConfidentAfterEnoughAnswers) {
  const StopRule rule{3, 0.8};
  EXPECT_FALSE(rule.ShouldStop(0.95, 2));
  EXPECT_TRUE(rule.ShouldStop(0.95, 3));
  EXPECT_TRUE(rule.ShouldStop(0.1, 5));
  EXPECT_FALSE(rule.ShouldStop(0.7, 30));
  EXPECT_FALSE(StopRule{}.ShouldStop(0.0, 100));
}

TEST(StopRuleFitTest, StopsEarlyWhenEarlyConfidenceIsRight) {
  // Confident and right from the fourth answer on, so stopping loses nothing.
  std::vector<HeldOutPath> paths;
  for (int i = 0; i < 30; ++i) {
    paths.push_back(Ramp(1, 0.5, 0.99, 4));
    paths.back().p_mci.resize(37, 0.99);
    paths.push_back(Ramp(0, 0.5, 0.01, 4));
    paths.back().p_mci.resize(37, 0.01);
  }
  auto fit = FitStopRule(paths, StopRuleFitOptions{});
  ASSERT_TRUE(fit.ok()) << fit.status().ToString();
  EXPECT_TRUE(fit->rule.enabled());
  EXPECT_EQ(fit->stopped, 60);
  EXPECT_DOUBLE_EQ(fit->accuracy_at_stop, 1.0);
  EXPECT_GT(fit->answers_saved, 25.0);
}

TEST(StopRuleFitTest, NeverStopsWhenEarlyConfidenceIsOftenWrong) {
  // Confident about the wrong class for ten answers, then unconfident but
  // right to the end.
  std::vector<HeldOutPath> paths;
  for (int i = 0; i < 40; ++i) {
    const int label = i % 2;
    HeldOutPath p = Ramp(label, label ? 0.02 : 0.98, label ? 0.02 : 0.98, 10);
    p.p_mci.resize(37, label ? 0.55 : 0.45);
    paths.push_back(p);
  }
  auto fit = FitStopRule(paths, StopRuleFitOptions{});
  ASSERT_TRUE(fit.ok());
  EXPECT_FALSE(fit->rule.enabled());
  EXPECT_EQ(fit->stopped, 0);
}

TEST(StopRuleFitTest, RefusesBadOptions) {
  std::vector<HeldOutPath> paths = {Ramp(1, 0.5, 0.9, 5)};
  StopRuleFitOptions o;
  o.confidences = {0.4};
  EXPECT_EQ(FitStopRule(paths, o).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitStopRule({}, StopRuleFitOptions{}).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
