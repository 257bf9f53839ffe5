#include "models/agent/dialogue_env.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "models/trainer/user_simulator_trainer.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::ElementsAre;

// Responses come from real_response: dimension 0 is +1 for questions whose
// index is even, -1 for odd ones; dimension 1 is the question index / 100.
class DialogueEnvTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    ASSERT_TRUE(cat.ok()) << cat.status().ToString();
    catalogue_ = std::make_unique<QuestionCatalogue>(std::move(cat).value());
    greeting_ = *catalogue_->IndexOf("greetings.how_are_you");
    // A one-turn simulator, only so the participant has one (real_response
    // answers everything).
    auto sim = TrainUserSimulator({0}, {0.0f, 0.0f}, catalogue_->size(), 2,
                                  UserSimulatorOptions{4, 1, 1e-3, 0, 0, 1, 1}, 1);
    ASSERT_TRUE(sim.ok()) << sim.status().ToString();
    sim_ = std::make_unique<UserSimulator>(std::move(sim).value());
    participant_.simulator = sim_.get();
    participant_.summary = {0.1f, 0.2f, 0.3f, 0.4f};
    participant_.label = 1;
    participant_.real_response = [](std::size_t q, float* out) {
      out[0] = q % 2 == 0 ? 1.0f : -1.0f;
      out[1] = static_cast<float>(q) / 100.0f;
      return true;
    };
  }

  DialogueEnvironment Make(double bias, EnvironmentOptions o = {}) {
    auto sc = MciScorer::FromWeights({0.0, 0.0}, bias);
    EXPECT_TRUE(sc.ok());
    scorer_ = std::make_unique<MciScorer>(std::move(sc).value());
    auto env = DialogueEnvironment::Create(*catalogue_, *scorer_, 2, 4, greeting_, o);
    EXPECT_TRUE(env.ok()) << env.status().ToString();
    return std::move(env).value();
  }

  std::size_t FirstOf(Category c) const { return catalogue_->IndicesOf(c).front(); }

  std::unique_ptr<QuestionCatalogue> catalogue_;
  std::unique_ptr<UserSimulator> sim_;
  std::unique_ptr<MciScorer> scorer_;
  EnvParticipant participant_;
  std::size_t greeting_ = 0;
};

TEST_F(DialogueEnvTest, StateLayoutIsResponseAverageSummaryProbabilitiesTau) {
  DialogueEnvironment env = Make(2.0);  // P(MCI) = sigmoid(2) = 0.881 always
  EXPECT_EQ(env.state_dim(), 2u * 2 + 4 + 3);
  EXPECT_EQ(env.num_actions(), catalogue_->size());
  env.Reset(&participant_);
  const float g0 = greeting_ % 2 == 0 ? 1.0f : -1.0f, g1 = greeting_ / 100.0f;
  const double p = 1.0 / (1.0 + std::exp(-2.0));
  EXPECT_THAT(env.state(), ElementsAre(g0, g1, g0, g1, 0.1f, 0.2f, 0.3f, 0.4f,
                                       static_cast<float>(1 - p), static_cast<float>(p), 0.0f));
  const std::size_t q = FirstOf(Category::kHobbies);
  env.Step(q);
  const float q0 = q % 2 == 0 ? 1.0f : -1.0f, q1 = q / 100.0f;
  const std::vector<float>& s = env.state();
  EXPECT_FLOAT_EQ(s[0], q0);
  EXPECT_FLOAT_EQ(s[1], q1);
  EXPECT_FLOAT_EQ(s[2], (g0 + q0) / 2);  // the greeting is in the average
  EXPECT_FLOAT_EQ(s[3], (g1 + q1) / 2);
  EXPECT_FLOAT_EQ(s[10], 1.0f / 35.0f);  // tau = 1 of T = 35
  EXPECT_EQ(env.turn(), 1);
  EXPECT_THAT(env.asked(), ElementsAre(greeting_, q));
}

TEST_F(DialogueEnvTest, PushedAnswersGiveTheSameEpisodeAsPulledOnes) {
  // Begin/Observe with the answers pushed in is Reset/Step with the same
  // answers pulled from the participant: state, mask, rewards, P(MCI).
  DialogueEnvironment pulled = Make(0.3);
  DialogueEnvironment pushed = pulled;  // a copy shares the scorer
  EnvParticipant silent = participant_;
  silent.real_response = nullptr;  // pushed answers must not be drawn
  pulled.Reset(&participant_);
  pushed.Begin(&silent);
  float answer[2];
  participant_.real_response(greeting_, answer);
  const StepResult opening = pushed.Observe(greeting_, answer);
  EXPECT_FALSE(opening.terminal);
  EXPECT_EQ(opening.reward, 0.0);
  EXPECT_EQ(pushed.state(), pulled.state());
  EXPECT_EQ(pushed.mask(), pulled.mask());
  for (std::size_t q :
       {FirstOf(Category::kHobbies), FirstOf(Category::kFamily), catalogue_->goodbye_index()}) {
    participant_.real_response(q, answer);
    const StepResult a = pulled.Step(q), b = pushed.Observe(q, answer);
    EXPECT_EQ(a.reward, b.reward);
    EXPECT_EQ(a.terminal, b.terminal);
    EXPECT_EQ(pushed.state(), pulled.state());
    EXPECT_EQ(pushed.mask(), pulled.mask());
  }
  EXPECT_TRUE(pushed.done());
  EXPECT_EQ(pushed.p_history(), pulled.p_history());
}

TEST_F(DialogueEnvTest, NonTerminalRewardGrowsWithTau) {
  DialogueEnvironment confident = Make(2.0);
  confident.Reset(&participant_);
  EXPECT_DOUBLE_EQ(confident.Step(FirstOf(Category::kTravel)).reward, -20.0);  // tau 1
  EXPECT_DOUBLE_EQ(confident.Step(FirstOf(Category::kFamily)).reward, -30.0);  // tau 2
  EXPECT_EQ(confident.tau(), 2);

  DialogueEnvironment unsure = Make(0.0);  // P = 0.5 < 0.65: tau stays 0
  unsure.Reset(&participant_);
  EXPECT_DOUBLE_EQ(unsure.Step(FirstOf(Category::kTravel)).reward, -10.0);
  EXPECT_DOUBLE_EQ(unsure.Step(FirstOf(Category::kFamily)).reward, -10.0);
  EXPECT_EQ(unsure.tau(), 0);
}

TEST_F(DialogueEnvTest, GoodbyeEndsWithCorrectOrWrongReward) {
  DialogueEnvironment env = Make(2.0);  // predicts MCI
  participant_.label = 1;
  env.Reset(&participant_);
  StepResult r = env.Step(catalogue_->goodbye_index());
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(r.correct);
  EXPECT_DOUBLE_EQ(r.reward, 1000.0);
  EXPECT_TRUE(env.done());

  participant_.label = 0;
  env.Reset(&participant_);
  r = env.Step(catalogue_->goodbye_index());
  EXPECT_FALSE(r.correct);
  EXPECT_DOUBLE_EQ(r.reward, -500.0);
}

TEST_F(DialogueEnvTest, BudgetEndsTheEpisodeWithTheTerminalReward) {
  EnvironmentOptions o;
  o.max_turns = 2;
  o.correct_reward = 7;
  DialogueEnvironment env = Make(-2.0, o);  // predicts NL
  participant_.label = 0;
  env.Reset(&participant_);
  StepResult r = env.Step(FirstOf(Category::kTravel));
  EXPECT_FALSE(r.terminal);
  r = env.Step(FirstOf(Category::kFamily));
  EXPECT_TRUE(r.terminal);
  EXPECT_TRUE(r.correct);
  EXPECT_DOUBLE_EQ(r.reward, 7.0);
}

TEST_F(DialogueEnvTest, PolicyMaskUnlocksConfirmationAfterATopicalQuestion) {
  DialogueEnvironment env = Make(0.0);
  env.Reset(&participant_);
  const std::size_t confirm = FirstOf(Category::kConfirmation);
  const std::size_t clarify = FirstOf(Category::kClarification);
  EXPECT_EQ(env.mask()[confirm], 0);
  EXPECT_EQ(env.mask()[clarify], 0);
  EXPECT_EQ(env.mask()[catalogue_->goodbye_index()], 1);
  EXPECT_EQ(env.MaskedCategories().size(), 2u);
  env.Step(FirstOf(Category::kPets));  // not topical: still masked
  EXPECT_EQ(env.mask()[confirm], 0);
  env.Step(FirstOf(Category::kOccupation));
  EXPECT_EQ(env.mask()[confirm], 1);
  EXPECT_EQ(env.mask()[clarify], 1);
  EXPECT_TRUE(env.MaskedCategories().empty());
}

TEST_F(DialogueEnvTest, AskedQuestionsAreMaskedUnlessRepeatsAllowed) {
  DialogueEnvironment env = Make(0.0);
  env.Reset(&participant_);
  EXPECT_EQ(env.mask()[greeting_], 0);  // the greeting was asked at reset
  const std::size_t q = FirstOf(Category::kTech);
  EXPECT_EQ(env.mask()[q], 1);
  env.Step(q);
  EXPECT_EQ(env.mask()[q], 0);

  EnvironmentOptions o;
  o.no_repeat = false;
  o.policy_mask = false;
  DialogueEnvironment open = Make(0.0, o);
  open.Reset(&participant_);
  open.Step(q);
  for (unsigned char m : open.mask()) EXPECT_EQ(m, 1);
}

TEST_F(DialogueEnvTest, SimulatorAnswersWhenThereIsNoRealResponse) {
  DialogueEnvironment env = Make(0.0);
  participant_.real_response = nullptr;
  env.Reset(&participant_);
  std::vector<float> expect(2);
  sim_->Predict(greeting_, expect.data());
  EXPECT_FLOAT_EQ(env.state()[0], expect[0]);
  EXPECT_FLOAT_EQ(env.state()[1], expect[1]);
}

TEST_F(DialogueEnvTest, RejectsBadOptions) {
  auto sc = MciScorer::FromWeights({0.0, 0.0}, 0.0);
  ASSERT_TRUE(sc.ok());
  EnvironmentOptions o;
  o.max_turns = 0;
  EXPECT_FALSE(DialogueEnvironment::Create(*catalogue_, *sc, 2, 4, greeting_, o).ok());
  EXPECT_FALSE(DialogueEnvironment::Create(*catalogue_, *sc, 3, 4, greeting_, {}).ok());
  EXPECT_FALSE(DialogueEnvironment::Create(*catalogue_, *sc, 2, 4, catalogue_->size(), {}).ok());
}

}  // namespace
}  // namespace screener
