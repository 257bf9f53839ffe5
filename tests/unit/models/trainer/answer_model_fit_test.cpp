#include "models/trainer/answer_model_fit.h"

#include <gtest/gtest.h>

#include "common/random.h"

namespace screener {
namespace {

// A hand-made encoded corpus: `people` participants (every third MCI), each
// answering every one of `questions` questions `repeats` times with a
// 3-dimensional vector; only question `signal` carries the label (dimension 0
// shifted by +1.5 for MCI), every answer has noise and a person effect.
EncodedCorpus OneQuestionCarriesTheLabel(int people, std::size_t questions, std::size_t signal,
                                         int repeats, std::uint64_t seed) {
  EncodedCorpus c;
  c.dim = 3;
  Rng rng(seed);
  auto normal = [&] {
    const double u1 = rng.Uniform(1e-12, 1.0), u2 = rng.Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  };
  for (int i = 0; i < people; ++i) {
    EncodedParticipant p;
    p.id = "P" + std::to_string(i);
    p.label = i % 3 == 0 ? 1 : 0;
    const double person = 0.3 * normal();
    EncodedConversation conv;
    for (int r = 0; r < repeats; ++r)
      for (std::size_t q = 0; q < questions; ++q) {
        conv.turns.push_back({q, true, c.vectors.size() / c.dim});
        for (std::size_t j = 0; j < c.dim; ++j) {
          double v = normal() + person;
          if (j == 0 && q == signal && p.label == 1) v += 1.5;
          c.vectors.push_back(static_cast<float>(v));
        }
      }
    p.conversations.push_back(std::move(conv));
    c.participants.push_back(std::move(p));
  }
  return c;
}

std::vector<std::size_t> All(const EncodedCorpus& c) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < c.participants.size(); ++i) out.push_back(i);
  return out;
}

TEST(AnswerModelFitTest, TheOnlyQuestionThatCarriesTheLabelIsTheMostInformative) {
  const std::size_t questions = 8, signal = 5;
  const EncodedCorpus c = OneQuestionCarriesTheLabel(45, questions, signal, 3, 11);
  AnswerModelFitReport report;
  auto m = FitAnswerModel(c, All(c), questions, {}, 3, &report);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  std::size_t best = 0;
  for (std::size_t q = 1; q < questions; ++q)
    if (m->ExpectedInformation({}, q) > m->ExpectedInformation({}, best)) best = q;
  EXPECT_EQ(best, signal);
  EXPECT_FALSE(report.held_out.empty());
  // A calibration that shrinks rather than inverts the model's log-odds.
  EXPECT_GT(m->parameters().calibration_a, 0.0);
}

TEST(AnswerModelFitTest, PredictionsOfNewPeopleAreCalibratedAndInformative) {
  const std::size_t questions = 6, signal = 2;
  const EncodedCorpus train = OneQuestionCarriesTheLabel(60, questions, signal, 3, 21);
  const EncodedCorpus test = OneQuestionCarriesTheLabel(300, questions, signal, 1, 22);
  auto m = FitAnswerModel(train, All(train), questions, {}, 5);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  // One answer to each question: P(MCI) is better than the base rate (Brier
  // score) and its mean matches the share of MCI (calibration in the large).
  double mean_p = 0, mean_y = 0, brier = 0, base = 0;
  for (const EncodedParticipant& p : test.participants) {
    AnswerModel::Evidence e;
    for (const EncodedTurn& t : p.conversations[0].turns)
      e = m->Add(e, t.question, m->Score(t.question, test.vector(t.row)));
    const double pm = m->ProbabilityMci(e);
    mean_p += pm / test.participants.size();
    mean_y += static_cast<double>(p.label) / test.participants.size();
    brier += (pm - p.label) * (pm - p.label);
    base += (1.0 / 3 - p.label) * (1.0 / 3 - p.label);
  }
  EXPECT_NEAR(mean_p, mean_y, 0.08);
  EXPECT_LT(brier, base);
}

// Stage 5: the spread fitted on held-out training paths makes the outlook
// hold about its 80% for new people of the same corpus.
TEST(AnswerModelFitTest, TheOutlookSpreadIsFittedSoTheRangeHoldsForNewPeople) {
  const std::size_t questions = 12, signal = 4;
  const EncodedCorpus train = OneQuestionCarriesTheLabel(60, questions, signal, 3, 31);
  const EncodedCorpus test = OneQuestionCarriesTheLabel(600, questions, signal, 1, 32);
  AnswerModelFitReport report;
  auto m = FitAnswerModel(train, All(train), questions, {}, 5, &report);
  ASSERT_TRUE(m.ok()) << m.status().ToString();
  const double spread = m->parameters().outlook_spread;
  EXPECT_GE(spread, 0.7);
  EXPECT_LE(spread, 3.0);
  EXPECT_TRUE(report.outlook_coverage >= 0.8 || spread == 3.0) << report.outlook_coverage;
  // New people answer every question once: the outlook after 2 answers over
  // the 10 they answer next, against P(MCI) after all 12.
  int inside = 0;
  for (const EncodedParticipant& p : test.participants) {
    const std::vector<EncodedTurn>& turns = p.conversations[0].turns;
    AnswerModel::Evidence e;
    std::vector<std::size_t> next;
    AnswerModel::Range r;
    for (std::size_t i = 0; i < turns.size(); ++i) {
      if (i == 2) {
        for (std::size_t j = 2; j < turns.size(); ++j) next.push_back(turns[j].question);
        r = m->Outlook(e, next, static_cast<int>(next.size()), 0.8);
      }
      e = m->Add(e, turns[i].question, m->Score(turns[i].question, test.vector(turns[i].row)));
    }
    const double final_p = m->ProbabilityMci(e);
    inside += final_p >= r.low && final_p <= r.high;
  }
  const double coverage = static_cast<double>(inside) / test.participants.size();
  EXPECT_GT(coverage, 0.72) << "spread " << spread;
  EXPECT_LT(coverage, 0.92) << "spread " << spread;
}

TEST(AnswerModelFitTest, RefusesTooFewPeopleOfALabel) {
  EncodedCorpus c = OneQuestionCarriesTheLabel(6, 3, 0, 1, 1);
  for (auto& p : c.participants) p.label = 0;
  c.participants[0].label = 1;
  EXPECT_EQ(FitAnswerModel(c, All(c), 3, {}, 1).status().code(), StatusCode::kInvalidArgument);
}

TEST(AnswerModelFitTest, TheSameSeedGivesTheSameModel) {
  const EncodedCorpus c = OneQuestionCarriesTheLabel(30, 4, 1, 2, 9);
  auto a = FitAnswerModel(c, All(c), 4, {}, 17), b = FitAnswerModel(c, All(c), 4, {}, 17);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->Serialize(), b->Serialize());
}

}  // namespace
}  // namespace screener
