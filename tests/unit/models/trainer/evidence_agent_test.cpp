#include "models/trainer/evidence_agent.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/agent/evidence_state.h"
#include "tests/unit/answer_model_fixture.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

QuestionCatalogue Shipped() {
  return std::move(QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"))).value();
}

// Only question `signal` carries the label (a large class difference).
AnswerModel::Parameters OneSignal(std::size_t n, std::size_t signal) {
  return testing::OneSignalParameters(n, signal, 1.5, 0.1);
}

EvidenceAgentOptions SmallAgent() {
  EvidenceAgentOptions o = *EvidenceAgentProfile("quick");
  o.episodes = 60;
  o.demonstrations = 40;
  o.dqn.pretrain_updates = 300;
  o.budget = 6;
  return o;
}

class EvidenceAgentTest : public ::testing::Test {
 protected:
  QuestionCatalogue cat_ = Shipped();
  std::size_t signal_ = *cat_.IndexOf("activity_check.like_activity");
  std::size_t greeting_ = *cat_.IndexOf("greetings.how_are_you");
  AnswerModel model_ = std::move(AnswerModel::Create(OneSignal(cat_.size(), signal_))).value();
  std::vector<AnswerModel::Parameters> respondents_ = {OneSignal(cat_.size(), signal_)};
};

TEST_F(EvidenceAgentTest, SameSeedSameAgentAndItAsksTheInformativeQuestionFirst) {
  EvidenceAgentReport report;
  auto a = TrainEvidenceAgent(model_, respondents_, cat_, greeting_, 0.5, SmallAgent(), 7, &report);
  auto b = TrainEvidenceAgent(model_, respondents_, cat_, greeting_, 0.5, SmallAgent(), 7, nullptr);
  ASSERT_TRUE(a.ok() && b.ok()) << a.status().ToString();
  EXPECT_EQ(a->Serialize(), b->Serialize());
  EXPECT_EQ(report.episodes, 60);
  EXPECT_GT(report.updates, 300u);
  auto state = EvidenceState::Create(cat_, &model_, SmallAgent().budget);
  ASSERT_TRUE(state.ok());
  state->Record(greeting_, 0.0);
  EXPECT_EQ(a->Greedy(state->Features().data(), state->Mask().data()), signal_);
  auto c = TrainEvidenceAgent(model_, respondents_, cat_, greeting_, 0.5, SmallAgent(), 8, nullptr);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->Serialize(), c->Serialize());
}

TEST_F(EvidenceAgentTest, RefusesMissingOrMismatchedRespondents) {
  const EvidenceAgentOptions o = SmallAgent();
  EXPECT_EQ(TrainEvidenceAgent(model_, {}, cat_, greeting_, 0.5, o, 1, nullptr).status().code(),
            StatusCode::kInvalidArgument);
  const std::vector<AnswerModel::Parameters> other = {OneSignal(4, 1)};
  EXPECT_EQ(TrainEvidenceAgent(model_, other, cat_, greeting_, 0.5, o, 1, nullptr).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(TrainEvidenceAgent(model_, respondents_, cat_, cat_.size(), 0.5, o, 1, nullptr)
                .status()
                .code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
