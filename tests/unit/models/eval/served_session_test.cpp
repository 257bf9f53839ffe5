// The evaluation's interviews and a live session at the server compute the
// same state, predictions and next questions for the same answers: an
// evaluation episode of every servable policy is replayed through
// ScreeningSession and compared step by step.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "models/eval/screening_interview.h"
#include "models/runtime/screening.h"
#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

const char* const kAnswers[] = {"i am fine thank you", "um I forget the the name of it",
                                "we went to the lake with the grandchildren on sunday",
                                "my wife and I met in 1962 at a dance",
                                "I went to the store yesterday um and bought some thing"};

// One person who answers every question with typed text, cycling kAnswers by turn.
class TypedRespondent : public Respondent {
 public:
  std::size_t size() const override { return 1; }
  const std::string& id(std::size_t) const override { return id_; }
  int label(std::size_t) const override { return 0; }
  bool Askable(std::size_t, std::size_t, int) const override { return true; }
  Result<RespondentAnswer> Answer(std::size_t, std::size_t, int turn, int) const override {
    return RespondentAnswer{kAnswers[static_cast<std::size_t>(turn) % 5], {}};
  }

 private:
  std::string id_ = "typed";
};

class ServedSessionTest : public ::testing::TestWithParam<std::string> {
 protected:
  static void SetUpTestSuite() {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    dir_ = new testing::TempDir();
    auto b = testing::TrainTinyBundle(*catalogue_, *dir_);
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    bundle_ = b->release();
  }
  static void TearDownTestSuite() {
    delete bundle_;
    delete catalogue_;
    delete dir_;
  }
  static QuestionCatalogue* catalogue_;
  static Bundle* bundle_;
  static testing::TempDir* dir_;
};
QuestionCatalogue* ServedSessionTest::catalogue_ = nullptr;
Bundle* ServedSessionTest::bundle_ = nullptr;
testing::TempDir* ServedSessionTest::dir_ = nullptr;

TEST_P(ServedSessionTest, EvaluationEpisodeReplaysIdenticallyThroughASession) {
  const std::string policy = GetParam();
  const int budget = 8;
  bundle_->served_policy = policy;
  const SplitModels models{*bundle_->answer_model, StopRuleFit{}, bundle_->policy, 0.5,
                           bundle_->agent_horizon};
  const TypedRespondent respondent;
  const InterviewContext cx{
      catalogue_, bundle_->encoder.get(), &bundle_->scaler, &respondent, &models, bundle_->greeting,
      budget};
  auto interviews = RunPolicyInterviews(cx, policy, 1);
  ASSERT_TRUE(interviews.ok()) << interviews.status().ToString();
  const Interview& iv = interviews->front();
  ASSERT_EQ(iv.questions.size(), static_cast<std::size_t>(budget));

  ScreeningOptions o;
  o.max_turns = budget;
  auto s = ScreeningSession::Start(*bundle_, *catalogue_, o);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  for (int turn = 0; turn <= budget; ++turn) {
    const NextQuestion n = s->Next();
    ASSERT_FALSE(n.done) << "turn " << turn;
    EXPECT_EQ(n.policy, policy);
    const std::size_t want =
        turn == 0 ? bundle_->greeting : iv.questions[static_cast<std::size_t>(turn - 1)];
    ASSERT_EQ(n.question, want) << policy << ": question after " << turn << " answers";
    auto v = s->ResponseVector(kAnswers[static_cast<std::size_t>(turn) % 5]);
    ASSERT_TRUE(v.ok());
    ASSERT_TRUE(s->Apply(n.question, *v).ok());
    EXPECT_DOUBLE_EQ(s->prediction().p_mci, iv.p_mci[static_cast<std::size_t>(turn)])
        << policy << ": P(MCI) after " << turn << " questions";
    EXPECT_EQ(s->prediction().answers, iv.answers[static_cast<std::size_t>(turn)]);
    // The outlook the server shows is the one the evaluation scores.
    EXPECT_DOUBLE_EQ(s->prediction().p_mci_low, iv.outlook_low[static_cast<std::size_t>(turn)]);
    EXPECT_DOUBLE_EQ(s->prediction().p_mci_high, iv.outlook_high[static_cast<std::size_t>(turn)]);
  }
  EXPECT_TRUE(s->done());
}

INSTANTIATE_TEST_SUITE_P(EveryServablePolicy, ServedSessionTest,
                         ::testing::Values("dqn", "greedy", "ranked"));

}  // namespace
}  // namespace screener
