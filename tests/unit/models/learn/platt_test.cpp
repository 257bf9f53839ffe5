#include "models/learn/platt.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace screener {
namespace {

// With one decision value per class at -1 / +1 and N+ = N- = 1, the targets
// are 2/3 and 1/3; P(y=1 | f=1) = 1/(1+exp(A)) = 2/3 gives A = -ln 2, and the
// symmetric point f=-1 is then matched exactly with B = 0.
TEST(PlattTest, HandWorkedTwoPoints) {
  const Result<PlattSigmoid> s = FitPlattSigmoid({-1.0, 1.0}, {0, 1});
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  EXPECT_TRUE(s->converged);
  EXPECT_NEAR(s->a, -std::log(2.0), 1e-6);
  EXPECT_NEAR(s->b, 0.0, 1e-6);
  EXPECT_NEAR(s->Probability(1.0), 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(s->Probability(-1.0), 1.0 / 3.0, 1e-6);
}

// N+ = N- = 2 at -1 / +1: targets 3/4 and 1/4, so A = -ln 3, B = 0.
TEST(PlattTest, HandWorkedFourPoints) {
  const Result<PlattSigmoid> s = FitPlattSigmoid({-1.0, -1.0, 1.0, 1.0}, {0, 0, 1, 1});
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s->a, -std::log(3.0), 1e-5);  // gradient tolerance 1e-5
  EXPECT_NEAR(s->b, 0.0, 1e-5);
}

// All decision values 0: A has no gradient and stays 0; B must make the
// constant probability equal the mean target. N+ = 1, N- = 3: targets 2/3 and
// 1/5, mean 19/60 = 1/(1+exp(B)), so B = ln(41/19).
TEST(PlattTest, HandWorkedConstantDecisions) {
  const Result<PlattSigmoid> s = FitPlattSigmoid({0.0, 0.0, 0.0, 0.0}, {1, 0, 0, 0});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->converged);
  EXPECT_DOUBLE_EQ(s->a, 0.0);
  EXPECT_NEAR(s->b, std::log(41.0 / 19.0), 1e-6);
  EXPECT_NEAR(s->Probability(5.0), 19.0 / 60.0, 1e-6);
}

// Decision values symmetric under (f, y) -> (-f, 1 - y) give B = 0 and a
// negative slope; probabilities rise with the decision value.
TEST(PlattTest, SymmetricInputGivesNegativeSlopeAndZeroOffset) {
  const std::vector<double> f = {-3, -2, -1.5, -1, -0.5, 0.5, 1, 1.5, 2, 3};
  const std::vector<int> y = {0, 0, 0, 1, 0, 1, 0, 1, 1, 1};
  const Result<PlattSigmoid> s = FitPlattSigmoid(f, y);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->converged);
  EXPECT_LT(s->a, 0.0);
  EXPECT_NEAR(s->b, 0.0, 1e-6);
  double previous = -1.0;
  for (int i = 0; i <= 40; ++i) {  // v from -5 to 5 in steps of 0.25
    const double v = -5.0 + 0.25 * i;
    const double p = s->Probability(v);
    EXPECT_GT(p, previous) << "at " << v;
    previous = p;
  }
  EXPECT_NEAR(s->Probability(0.0), 0.5, 1e-6);
}

// Unequal priors move the 0.5 point: with more negatives, f = 0 is below 0.5.
TEST(PlattTest, PriorsShiftOffset) {
  const std::vector<double> f = {-2, -1.5, -1, -0.5, -0.2, 0.3, 0.4, 1, 2};
  const std::vector<int> y = {0, 0, 0, 0, 1, 0, 0, 1, 1};
  const Result<PlattSigmoid> s = FitPlattSigmoid(f, y);
  ASSERT_TRUE(s.ok());
  EXPECT_LT(s->a, 0.0);
  EXPECT_LT(s->Probability(0.0), 0.5);
}

// Perfectly separable, widely spread decision values: the regularised
// targets keep the optimum finite (no NaN) and it satisfies the optimality
// conditions sum(t - p) = 0 and sum f (t - p) = 0. (The targets 51/52 and
// 1/52 make the fitted slope gentle: the far points must not reach p = 1.)
TEST(PlattTest, SeparableInputConvergesFinite) {
  std::vector<double> f;
  std::vector<int> y;
  for (int i = 1; i <= 50; ++i) {
    f.push_back(10.0 * i);
    y.push_back(1);
    f.push_back(-10.0 * i);
    y.push_back(0);
  }
  const Result<PlattSigmoid> s = FitPlattSigmoid(f, y);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s->converged);
  EXPECT_TRUE(std::isfinite(s->a));
  EXPECT_TRUE(std::isfinite(s->b));
  EXPECT_LT(s->a, 0.0);
  double g_b = 0, g_a = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double p = s->Probability(f[i]);
    ASSERT_TRUE(std::isfinite(p));
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    const double t = y[i] == 1 ? 51.0 / 52.0 : 1.0 / 52.0;
    g_b += t - p;
    g_a += f[i] * (t - p);
  }
  EXPECT_NEAR(g_b, 0.0, 1e-5);
  EXPECT_NEAR(g_a, 0.0, 1e-5);
  EXPECT_GT(s->Probability(500.0), 0.95);
  EXPECT_LT(s->Probability(-500.0), 0.05);
}

TEST(PlattTest, HugeDecisionValuesStayFinite) {
  const Result<PlattSigmoid> s = FitPlattSigmoid({-1e9, -1e8, 1e8, 1e9}, {0, 0, 1, 1});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(std::isfinite(s->a));
  EXPECT_TRUE(std::isfinite(s->b));
  const PlattSigmoid steep{-1e3, 0.0};
  EXPECT_DOUBLE_EQ(steep.Probability(1e300), 1.0);
  EXPECT_DOUBLE_EQ(steep.Probability(-1e300), 0.0);
}

TEST(PlattTest, OneClassOnlyIsAccepted) {
  // Targets are then all (N+ + 1)/(N+ + 2); the fit must still be finite.
  const Result<PlattSigmoid> s = FitPlattSigmoid({-1.0, 0.5, 2.0}, {1, 1, 1});
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(std::isfinite(s->a));
  EXPECT_TRUE(std::isfinite(s->b));
  EXPECT_GT(s->Probability(0.0), 0.5);
}

TEST(PlattTest, RejectsBadInput) {
  EXPECT_EQ(FitPlattSigmoid({}, {}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitPlattSigmoid({1.0}, {1, 0}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(FitPlattSigmoid({1.0, 2.0}, {1, 2}).status().code(), StatusCode::kInvalidArgument);
  const Result<PlattSigmoid> nan = FitPlattSigmoid({1.0, std::nan("")}, {1, 0});
  EXPECT_EQ(nan.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(nan.status().message().find("decision value 1"), std::string::npos);
}

}  // namespace
}  // namespace screener
