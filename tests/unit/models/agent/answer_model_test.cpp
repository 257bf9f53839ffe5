#include "models/agent/answer_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace screener {
namespace {

AnswerModel::Parameters TwoQuestions() {
  AnswerModel::Parameters p;
  p.dim = 1;
  p.num_questions = 2;
  p.question_mean = {0.0, 0.0};
  p.question_sd = {1.0, 1.0};
  p.direction = {1.0};
  // Question 0 separates the classes, question 1 does not.
  p.class_mean[0] = {-1.0, 0.0};
  p.class_mean[1] = {1.0, 0.0};
  p.noise_var = {1.0, 1.0};
  p.person_var = 0.5;
  p.prior_log_odds = std::log(0.5);
  return p;
}

// log N(r | 0, I*var + tau2 11') by brute force for two answers.
double LogLik2(double r0, double r1, double var, double tau2) {
  const double a = var + tau2, b = tau2, det = a * a - b * b;
  const double quad = (a * r0 * r0 - 2 * b * r0 * r1 + a * r1 * r1) / det;
  return -0.5 * (quad + std::log(det));
}

TEST(AnswerModelTest, LogOddsMatchTheCorrelatedGaussianLikelihood) {
  auto m = AnswerModel::Create(TwoQuestions());
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const float a0 = 0.7f, a1 = -0.2f;
  AnswerModel::Evidence e;
  e = m->Add(e, 0, m->Score(0, &a0));
  e = m->Add(e, 1, m->Score(1, &a1));
  EXPECT_EQ(e.answers, 2);
  const double expected =
      std::log(0.5) + LogLik2(a0 - 1.0, a1, 1.0, 0.5) - LogLik2(a0 + 1.0, a1, 1.0, 0.5);
  EXPECT_NEAR(m->LogOdds(e), expected, 1e-9);
  // Identity calibration: P is the logistic of the log-odds.
  EXPECT_NEAR(m->ProbabilityMci(e), 1.0 / (1.0 + std::exp(-expected)), 1e-12);
  // No answer: the prior.
  EXPECT_NEAR(m->ProbabilityMci({}), 1.0 / 3.0, 1e-12);
}

TEST(AnswerModelTest, TheSeparatingQuestionCarriesTheInformation) {
  auto m = AnswerModel::Create(TwoQuestions());
  ASSERT_TRUE(m.ok());
  const double informative = m->ExpectedInformation({}, 0);
  const double useless = m->ExpectedInformation({}, 1);
  EXPECT_GT(informative, 0.05);
  EXPECT_NEAR(useless, 0.0, 1e-9);
  // Information never exceeds the current entropy.
  const double p = 1.0 / 3.0;
  EXPECT_LT(informative, -p * std::log(p) - (1 - p) * std::log(1 - p));
}

TEST(AnswerModelTest, CorrelatedAnswersCountLessThanIndependentOnes) {
  AnswerModel::Parameters correlated = TwoQuestions(), independent = TwoQuestions();
  independent.person_var = 0.0;
  auto c = AnswerModel::Create(correlated), i = AnswerModel::Create(independent);
  ASSERT_TRUE(c.ok() && i.ok());
  AnswerModel::Evidence ec, ei;
  const float a = 1.0f;  // ten answers that all lean MCI
  for (int k = 0; k < 10; ++k) {
    ec = c->Add(ec, 0, c->Score(0, &a));
    ei = i->Add(ei, 0, i->Score(0, &a));
  }
  EXPECT_GT(i->LogOdds(ei), c->LogOdds(ec));
  EXPECT_GT(c->LogOdds(ec), 0.0);
}

TEST(AnswerModelTest, SerializeRoundTripsAndRefusesDamage) {
  auto m = AnswerModel::Create(TwoQuestions());
  ASSERT_TRUE(m.ok());
  const std::string bytes = m->Serialize();
  auto back = AnswerModel::Deserialize(bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Serialize(), bytes);
  EXPECT_EQ(AnswerModel::Deserialize(bytes.substr(0, bytes.size() - 3)).status().code(),
            StatusCode::kCorruption);
  EXPECT_EQ(AnswerModel::Deserialize("garbage").status().code(), StatusCode::kCorruption);
}

// Found by tests/fuzz/binary_readers_fuzzer.cpp: finite but extreme
// parameters (a mean of 1e51 over an sd of 1e-309) overflowed the score and
// gave P(MCI) = NaN; Create refuses them.
TEST(AnswerModelTest, CreateRefusesParametersThatOverflow) {
  AnswerModel::Parameters p = TwoQuestions();
  p.question_mean[0] = -1.8e51;
  p.question_sd[0] = 1e-309;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  p = TwoQuestions();
  p.noise_var[0] = 1e-300;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  p = TwoQuestions();
  p.calibration_a = 1e300;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  // At the bounds, any float answer still gives a probability.
  p = TwoQuestions();
  p.question_mean[0] = -1e9;
  p.question_sd[0] = 1e-4;
  p.direction[0] = 1e9;
  auto m = AnswerModel::Create(p);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const float huge = 3.4e38f;
  const double s = m->Score(0, &huge);
  const double prob = m->ProbabilityMci(m->Add(m->Add({}, 0, s), 0, s));
  EXPECT_TRUE(prob >= 0.0 && prob <= 1.0) << prob;
}

TEST(AnswerModelTest, CreateRefusesBadParameters) {
  AnswerModel::Parameters p = TwoQuestions();
  p.noise_var[1] = 0.0;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  p = TwoQuestions();
  p.direction.push_back(1.0);
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  p = TwoQuestions();
  p.person_var = -1.0;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
  p = TwoQuestions();
  p.class_mean[1][0] = NAN;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
