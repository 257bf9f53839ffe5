#include "models/agent/answer_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <vector>

#include "common/random.h"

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
  // The entropies are summed from single-precision exp and log (see the
  // next tests): a few 1e-8 nats of rounding.
  EXPECT_NEAR(useless, 0.0, 1e-7);
  // Information never exceeds the current entropy.
  const double p = 1.0 / 3.0;
  EXPECT_LT(informative, -p * std::log(p) - (1 - p) * std::log(1 - p));
}

// The expected information against its definition integrated on a fine
// grid: H(P) - sum_c P(c) E[H(P after an answer s)], s ~ N(the class's
// predictive mean, noise + the person effect's posterior variance), with
// the entropy of ProbabilityMci(Add(...)) computed the plain way. The
// 10-node Gauss-Hermite rule is not exact, hence the tolerance.
TEST(AnswerModelTest, ExpectedInformationMatchesItsDefinition) {
  AnswerModel::Parameters params = TwoQuestions();
  params.calibration_a = 0.8;
  params.calibration_b = -0.3;
  auto m = AnswerModel::Create(params);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  auto entropy = [](double p) { return -p * std::log(p) - (1 - p) * std::log(1 - p); };
  const float a = 0.4f;
  const AnswerModel::Evidence start = m->Add({}, 1, m->Score(1, &a));
  for (const AnswerModel::Evidence& e : {AnswerModel::Evidence{}, start}) {
    const double p = m->ProbabilityMci(e), tau2 = params.person_var;
    const double denom = 1 + tau2 * e.precision, var = params.noise_var[0] + tau2 / denom;
    double expected = 0;
    for (int c = 0; c < 2; ++c) {
      const double centre = params.class_mean[c][0] + tau2 * e.weighted_sum[c] / denom;
      double integral = 0;
      const double step = 1e-3;
      for (int i = -10000; i <= 10000; ++i) {
        const double x = i * step;
        const double density = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
        integral +=
            step * density * entropy(m->ProbabilityMci(m->Add(e, 0, centre + std::sqrt(var) * x)));
      }
      expected += (c == 1 ? p : 1 - p) * integral;
    }
    EXPECT_NEAR(m->ExpectedInformation(e, 0), entropy(p) - expected, 2e-4);
  }
}

// The same 10-node Gauss-Hermite rule as the model's, in double precision
// through the public calls (the entropy of ProbabilityMci(Add(...)) at each
// node): the model's single-precision entropies stay within 1e-7 nats of it
// over random models, evidence and questions; the batched call equals the
// single one.
TEST(AnswerModelTest, ExpectedInformationIsWithinSinglePrecisionOfTheDoubleRule) {
  static constexpr double kNodes[] = {-3.4361591188377376, -2.5327316742327897, -1.7566836492998818,
                                      -1.0366108297895136, -0.3429013272237046, 0.3429013272237046,
                                      1.0366108297895136,  1.7566836492998818,  2.5327316742327897,
                                      3.4361591188377376};
  static constexpr double kWeights[] = {
      7.640432855232621e-06, 0.0013436457467812327, 0.033874394455481063, 0.2401386110823147,
      0.6108626337353258,    0.6108626337353258,    0.2401386110823147,   0.033874394455481063,
      0.0013436457467812327, 7.640432855232621e-06};
  auto entropy = [](double p) {
    return p <= 0 || p >= 1 ? 0.0 : -p * std::log(p) - (1 - p) * std::log(1 - p);
  };
  Rng rng(20190804);
  auto normal = [](Rng& r) { return r.Normal(); };
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    AnswerModel::Parameters params = TwoQuestions();
    params.class_mean[0] = {normal(rng), normal(rng)};
    params.class_mean[1] = {normal(rng), normal(rng)};
    params.noise_var = {0.2 + std::abs(normal(rng)), 0.2 + std::abs(normal(rng))};
    params.calibration_a = 0.3 + std::abs(normal(rng));
    params.calibration_b = 0.5 * normal(rng);
    auto m = AnswerModel::Create(params);
    ASSERT_TRUE(m.ok()) << m.status().ToString();
    AnswerModel::Evidence e;
    for (int i = trial % 7; i > 0; --i) {
      const float a = static_cast<float>(normal(rng));
      const std::size_t q = static_cast<std::size_t>(i % 2);
      e = m->Add(e, q, m->Score(q, &a));
    }
    for (std::size_t q = 0; q < 2; ++q) {
      const double p = m->ProbabilityMci(e), tau2 = params.person_var;
      const double denom = 1 + tau2 * e.precision;
      const double spread = std::sqrt(2 * (params.noise_var[q] + tau2 / denom));
      double expected = 0;
      for (int c = 0; c < 2; ++c) {
        const double centre = params.class_mean[c][q] + tau2 * e.weighted_sum[c] / denom;
        for (std::size_t i = 0; i < std::size(kNodes); ++i)
          expected += (c == 1 ? p : 1 - p) * kWeights[i] / std::sqrt(M_PI) *
                      entropy(m->ProbabilityMci(m->Add(e, q, centre + spread * kNodes[i])));
      }
      const double diff = std::abs(m->ExpectedInformation(e, q) - (entropy(p) - expected));
      worst = std::max(worst, diff);
      EXPECT_LT(diff, 1e-7) << "trial " << trial << ", question " << q;
    }
    // The batched call (the agent's state, greedy) gives the same bits, in
    // any order and with repeats.
    const std::vector<std::size_t> questions = {1, 0, 1};
    std::vector<double> batch(questions.size());
    m->ExpectedInformation(e, questions, batch);
    for (std::size_t i = 0; i < questions.size(); ++i)
      EXPECT_EQ(batch[i], m->ExpectedInformation(e, questions[i])) << "trial " << trial;
  }
  std::printf("expected information: worst difference from the double rule %.2e nats\n", worst);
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
  // The outlook spread round-trips; a file written before it existed (the
  // same bytes without its last 8) reads with spread 1.
  AnswerModel::Parameters p = TwoQuestions();
  p.outlook_spread = 1.7;
  auto wide = AnswerModel::Create(p);
  ASSERT_TRUE(wide.ok());
  auto wide_back = AnswerModel::Deserialize(wide->Serialize());
  ASSERT_TRUE(wide_back.ok());
  EXPECT_EQ(wide_back->parameters().outlook_spread, 1.7);
  const std::string old = wide->Serialize().substr(0, wide->Serialize().size() - 8);
  auto old_back = AnswerModel::Deserialize(old);
  ASSERT_TRUE(old_back.ok()) << old_back.status().ToString();
  EXPECT_EQ(old_back->parameters().outlook_spread, 1.0);
  p.outlook_spread = 0.0;
  EXPECT_EQ(AnswerModel::Create(p).status().code(), StatusCode::kInvalidArgument);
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

// `n` questions of varied separation and noise, identity calibration.
AnswerModel::Parameters VariedQuestions(Rng* rng, int n) {
  AnswerModel::Parameters p;
  p.dim = 1;
  p.num_questions = static_cast<std::size_t>(n);
  p.question_mean.assign(p.num_questions, 0.0);
  p.question_sd.assign(p.num_questions, 1.0);
  p.direction = {1.0};
  for (int q = 0; q < n; ++q) {
    const double gap = rng->Uniform(0.0, 1.2);
    p.class_mean[0].push_back(-gap / 2);
    p.class_mean[1].push_back(gap / 2 + rng->Uniform(-0.1, 0.1));
    p.noise_var.push_back(rng->Uniform(0.5, 2.0));
  }
  p.person_var = 0.4;
  p.prior_log_odds = std::log(0.5);  // a third with MCI
  return p;
}

// A person of class `mci` and person effect `b`, drawn from the model
// itself, answering `q`.
AnswerModel::Evidence AnswerOnce(const AnswerModel& m, const AnswerModel::Evidence& e, bool mci,
                                 double b, std::size_t q, Rng* rng) {
  const auto& p = m.parameters();
  const double s = p.class_mean[mci ? 1 : 0][q] + b + rng->Normal(0.0, std::sqrt(p.noise_var[q]));
  return m.Add(e, q, s);
}

struct Coverage {
  double inside = 0, below = 0, above = 0;
};

// People drawn from the model answer k questions in a random order; the
// outlook is taken for `ahead` more from the rest (or, with `fixed`, for
// exactly the next `ahead` questions, each once), which they then answer.
Coverage OutlookCoverage(const AnswerModel& m, int k, int ahead, bool fixed, Rng* rng) {
  constexpr int kPeople = 3000;
  Coverage c;
  std::vector<std::size_t> order(m.num_questions());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  for (int i = 0; i < kPeople; ++i) {
    const bool mci = rng->Bernoulli(1.0 / 3.0);
    const double b = rng->Normal(0.0, std::sqrt(0.4));
    rng->Shuffle(&order);
    AnswerModel::Evidence e;
    for (int j = 0; j < k; ++j) e = AnswerOnce(m, e, mci, b, order[j], rng);
    const auto rest_end = order.begin() + k + (fixed ? ahead : static_cast<int>(order.size()) - k);
    const AnswerModel::Range r = m.Outlook(e, {order.begin() + k, rest_end}, ahead, 0.8);
    EXPECT_LE(r.low, r.high);
    for (int j = k; j < k + ahead; ++j) e = AnswerOnce(m, e, mci, b, order[j], rng);
    const double final_p = m.ProbabilityMci(e);
    (final_p < r.low ? c.below : final_p > r.high ? c.above : c.inside) += 1.0 / kPeople;
  }
  return c;
}

// The outlook's 80% range holds the final P(MCI) of about 80% of people drawn
// from the model (a wrong variance, a sign error or a misplaced centre moves
// the coverage or one tail far outside the bounds).
TEST(AnswerModelTest, TheOutlookCoversTheFinalProbabilityAsStated) {
  Rng rng(17);
  auto m = AnswerModel::Create(VariedQuestions(&rng, 40));
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  for (const auto& [k, ahead, fixed] : std::vector<std::tuple<int, int, bool>>{
           {1, 5, false}, {3, 10, false}, {8, 30, false}, {2, 6, true}, {5, 35, true}}) {
    const Coverage c = OutlookCoverage(*m, k, ahead, fixed, &rng);
    const std::string at = "k=" + std::to_string(k) + " ahead=" + std::to_string(ahead);
    EXPECT_GT(c.inside, 0.76) << at;
    EXPECT_LT(c.inside, 0.86) << at;
    EXPECT_GT(c.below, 0.05) << at;
    EXPECT_LT(c.below, 0.13) << at;
    EXPECT_GT(c.above, 0.05) << at;
    EXPECT_LT(c.above, 0.13) << at;
  }
}

TEST(AnswerModelTest, TheOutlookIsThePointWhenNothingIsLeftToAsk) {
  Rng rng(3);
  auto m = AnswerModel::Create(VariedQuestions(&rng, 8));
  ASSERT_TRUE(m.ok());
  AnswerModel::Evidence e = m->Add({}, 2, 0.3);
  const double p = m->ProbabilityMci(e);
  for (const auto& r : {m->Outlook(e, {1, 2}, 0, 0.8), m->Outlook(e, {}, 5, 0.8)}) {
    EXPECT_DOUBLE_EQ(r.low, p);
    EXPECT_DOUBLE_EQ(r.high, p);
  }
  // More answers ahead: a wider range around the same person.
  const auto near = m->Outlook(e, {0, 1, 2, 3}, 2, 0.8);
  const auto far = m->Outlook(e, {0, 1, 2, 3}, 20, 0.8);
  EXPECT_LT(far.low, near.low);
  EXPECT_GT(far.high, near.high);
}

}  // namespace
}  // namespace screener
