#include "models/agent/evidence_state.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/unit/answer_model_fixture.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

QuestionCatalogue Shipped() {
  return std::move(QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"))).value();
}

// A model over the catalogue in which only question `signal` carries the label.
AnswerModel OneSignal(std::size_t n, std::size_t signal) {
  return std::move(AnswerModel::Create(testing::OneSignalParameters(n, signal, 1.0, 0.2))).value();
}

TEST(EvidenceStateTest, MaskHidesFollowUpsUntilATopicalQuestionAndNeverOffersGoodbye) {
  const QuestionCatalogue cat = Shipped();
  const AnswerModel m = OneSignal(cat.size(), 6);
  auto s = EvidenceState::Create(cat, &m, 35);
  ASSERT_TRUE(s.ok());
  const std::size_t greeting = *cat.IndexOf("greetings.how_are_you");
  const std::size_t confirm = *cat.IndexOf("confirmation.is_that_right");
  const std::size_t topical = *cat.IndexOf("activity_check.like_activity");
  s->Record(greeting, 0.3);
  std::vector<unsigned char> mask = s->Mask();
  EXPECT_EQ(mask[greeting], 0);  // asked
  EXPECT_EQ(mask[confirm], 0);   // gated
  EXPECT_EQ(mask[cat.goodbye_index()], 0);
  EXPECT_EQ(mask[topical], 1);
  EXPECT_EQ(s->MaskedCategories().size(), 2u);
  s->Record(topical, -0.5);
  mask = s->Mask();
  EXPECT_EQ(mask[confirm], 1);
  EXPECT_EQ(mask[topical], 0);
  EXPECT_EQ(mask[cat.goodbye_index()], 0);
  EXPECT_TRUE(s->MaskedCategories().empty());
  EXPECT_EQ(s->evidence().answers, 2);
}

TEST(EvidenceStateTest, FeaturesAreTheAnswersSoFarAndEachQuestionsInformation) {
  const QuestionCatalogue cat = Shipped();
  const std::size_t n = cat.size();
  const AnswerModel m = OneSignal(n, 6);
  auto s = EvidenceState::Create(cat, &m, 35);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->dim(), 2 * n + 4);
  std::vector<float> f = s->Features();
  ASSERT_EQ(f.size(), 2 * n + 4);
  EXPECT_FLOAT_EQ(f[0], static_cast<float>(m.ProbabilityMci({})));
  EXPECT_FLOAT_EQ(f[2], 0.0f);
  // Before any answer the only informative question has the only positive information.
  for (std::size_t q = 0; q < n; ++q) {
    if (q == 6)
      EXPECT_GT(f[4 + n + q], 0.01f);
    else
      EXPECT_NEAR(f[4 + n + q], 0.0f, 1e-6);
  }
  s->Record(6, 2.0);
  f = s->Features();
  EXPECT_FLOAT_EQ(f[4 + 6], 1.0f);
  EXPECT_FLOAT_EQ(f[2], static_cast<float>(1.0 / 36.0));
  EXPECT_GT(f[0], 0.5f);  // a high score on the MCI question
  EXPECT_FLOAT_EQ(f[0], static_cast<float>(s->p_mci()));
}

TEST(EvidenceStateTest, RefusesABadBudgetOrAModelOfAnotherCatalogue) {
  const QuestionCatalogue cat = Shipped();
  const AnswerModel m = OneSignal(cat.size(), 6);
  EXPECT_EQ(EvidenceState::Create(cat, &m, 0).status().code(), StatusCode::kInvalidArgument);
  const AnswerModel small = OneSignal(4, 2);
  const auto s = EvidenceState::Create(cat, &small, 35);
  EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.status().message().find("(4)"), std::string::npos) << s.status().message();
}

}  // namespace
}  // namespace screener
