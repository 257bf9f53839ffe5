#include "models/agent/question_policy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace screener {
namespace {

// Four questions; only question 2 carries the label.
AnswerModel OneSignalQuestion() {
  AnswerModel::Parameters p;
  p.dim = 1;
  p.num_questions = 4;
  p.question_mean.assign(4, 0.0);
  p.question_sd.assign(4, 1.0);
  p.direction = {1.0};
  p.class_mean[0] = {0.0, 0.0, -1.0, 0.0};
  p.class_mean[1] = {0.0, 0.0, 1.0, 0.0};
  p.noise_var.assign(4, 1.0);
  p.person_var = 0.2;
  p.prior_log_odds = std::log(0.5);
  return std::move(AnswerModel::Create(p)).value();
}

TEST(QuestionPolicyTest, GreedyAsksTheOnlyInformativeQuestionFirst) {
  const AnswerModel m = OneSignalQuestion();
  GreedyPolicy greedy(&m);
  const std::vector<unsigned char> all(4, 1);
  const auto c = greedy.Choose({}, all, 3);
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c[0].question, 2u);
  EXPECT_GT(c[0].value, c[1].value);
  // Masked, it is not asked; the rest carry no information.
  std::vector<unsigned char> no_signal = all;
  no_signal[2] = 0;
  const auto d = greedy.Choose({}, no_signal, 4);
  ASSERT_EQ(d.size(), 3u);
  for (const auto& x : d) EXPECT_NE(x.question, 2u);
}

TEST(QuestionPolicyTest, RankedFollowsTheModelsOrderAndTheMask) {
  const AnswerModel m = OneSignalQuestion();
  RankedPolicy ranked = RankedPolicy::FromModel(m);
  EXPECT_EQ(ranked.order().front().question, 2u);
  std::vector<unsigned char> mask = {1, 0, 0, 1};
  const auto c = ranked.Choose({}, mask, 5);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(std::set<std::size_t>({c[0].question, c[1].question}), std::set<std::size_t>({0, 3}));
  EXPECT_FALSE(RankedPolicy::FromOrder({{1, 0.5}, {1, 0.2}}).ok());
}

TEST(QuestionPolicyTest, RandomIsSeededAndStaysInsideTheMask) {
  const std::vector<unsigned char> mask = {1, 0, 1, 1, 0, 1};
  RandomPolicy a(5), b(5);
  std::set<std::size_t> seen;
  for (int i = 0; i < 200; ++i) {
    const auto x = a.Choose({}, mask, 1), y = b.Choose({}, mask, 1);
    ASSERT_EQ(x.size(), 1u);
    EXPECT_EQ(x[0].question, y[0].question);
    EXPECT_TRUE(mask[x[0].question]);
    seen.insert(x[0].question);
  }
  EXPECT_EQ(seen.size(), 4u);
  EXPECT_TRUE(a.Choose({}, std::vector<unsigned char>(6, 0), 1).empty());
}

}  // namespace
}  // namespace screener
