#include "models/trainer/dqn.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "models/trainer/user_simulator_trainer.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

TEST(MaskedArgmaxTest, AdditiveIgnoresMaskedActions) {
  const float q[4] = {5.0f, -1.0f, 3.0f, -2.0f};
  const unsigned char mask[4] = {0, 1, 1, 1};
  EXPECT_EQ(MaskedArgmax(q, mask, 4, MaskingMode::kAdditive), 2u);
  EXPECT_FLOAT_EQ(MaskedMax(q, mask, 4, MaskingMode::kAdditive), 3.0f);
  const unsigned char negatives[4] = {0, 1, 0, 1};
  EXPECT_EQ(MaskedArgmax(q, negatives, 4, MaskingMode::kAdditive), 1u);  // -1 > -2
}

TEST(MaskedArgmaxTest, MultiplicativeZeroesMaskedActionsAndPrefersAllowedOnTies) {
  const float q[4] = {5.0f, 0.0f, 3.0f, 0.0f};
  const unsigned char mask[4] = {0, 1, 1, 1};
  EXPECT_EQ(MaskedArgmax(q, mask, 4, MaskingMode::kMultiplicative), 2u);
  // Every allowed value is 0, as is the masked product: an allowed one wins.
  const float zeros[3] = {0.0f, 0.0f, 0.0f};
  const unsigned char m2[3] = {0, 0, 1};
  EXPECT_EQ(MaskedArgmax(zeros, m2, 3, MaskingMode::kMultiplicative), 2u);
  // The paper's rule on negative values: a masked 0 beats an allowed -1.
  const float neg[2] = {-1.0f, 4.0f};
  const unsigned char m3[2] = {1, 0};
  EXPECT_EQ(MaskedArgmax(neg, m3, 2, MaskingMode::kMultiplicative), 1u);
  EXPECT_FLOAT_EQ(MaskedMax(neg, m3, 2, MaskingMode::kMultiplicative), 0.0f);
}

TEST(MaskingNameTest, RoundTrips) {
  for (MaskingMode m : {MaskingMode::kAdditive, MaskingMode::kMultiplicative})
    EXPECT_EQ(*ParseMasking(MaskingName(m)), m);
  EXPECT_FALSE(ParseMasking("subtractive").ok());
}

Transition T(float reward) {
  Transition t;
  t.state = {reward};
  t.next_state = {reward};
  t.next_mask = {1};
  t.reward = reward;
  return t;
}

TEST(ReplayBufferTest, OverwritesTheOldestWhenFull) {
  ReplayBuffer b(3);
  for (int i = 0; i < 5; ++i) b.Add(T(static_cast<float>(i)));
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.added(), 5u);
  std::vector<float> rewards;
  for (std::size_t i = 0; i < b.size(); ++i) rewards.push_back(b.at(i).reward);
  EXPECT_THAT(rewards, ::testing::UnorderedElementsAre(2.0f, 3.0f, 4.0f));
}

TEST(ReplayBufferTest, SamplesEveryItemUniformly) {
  ReplayBuffer b(4);
  for (int i = 0; i < 4; ++i) b.Add(T(static_cast<float>(i)));
  Rng rng(7);
  std::vector<int> counts(4, 0);
  for (std::size_t i : b.Sample(4000, &rng)) ++counts.at(i);
  for (int c : counts) EXPECT_NEAR(c, 1000, 150);
}

DqnOptions Small() {
  DqnOptions o;
  o.hidden = 16;
  o.batch_size = 4;
  o.replay_capacity = 100;
  o.learning_rate = 1e-2;
  return o;
}

TEST(DqnTrainerTest, TargetNetworkChangesOnlyWhenSynchronised) {
  auto t = DqnTrainer::Create(3, 2, Small(), 1);
  ASSERT_TRUE(t.ok()) << t.status().ToString();
  DqnTrainer& trainer = **t;
  ReplayBuffer buffer(10);
  for (int i = 0; i < 10; ++i) {
    Transition tr;
    tr.state = {1.0f, 0.0f, static_cast<float>(i)};
    tr.next_state = tr.state;
    tr.next_mask = {1, 1};
    tr.action = i % 2;
    tr.reward = 100.0f;
    tr.terminal = true;
    buffer.Add(tr);
  }
  const float s[3] = {1.0f, 0.0f, 2.0f};
  float online[2], target[2], before[2];
  trainer.TargetQ(s, before);
  Rng rng(3);
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(trainer.Update(buffer, &rng).ok());
  EXPECT_EQ(trainer.updates(), 20u);
  trainer.OnlineQ(s, online);
  trainer.TargetQ(s, target);
  EXPECT_FLOAT_EQ(target[0], before[0]);
  EXPECT_NE(online[0], target[0]);
  trainer.SyncTarget();
  trainer.TargetQ(s, target);
  EXPECT_FLOAT_EQ(online[0], target[0]);
  EXPECT_FLOAT_EQ(online[1], target[1]);
  // Terminal reward 100 at scale 0.01 is a target of 1: the values move there.
  EXPECT_GT(online[0], before[0] - 1.0f);
}

TEST(DqnTrainerTest, ExportedPolicyMatchesTheTrainerAndRoundTrips) {
  auto t = DqnTrainer::Create(5, 3, Small(), 9);
  ASSERT_TRUE(t.ok());
  const QPolicy p = (*t)->Export();
  const float s[5] = {0.5f, -1.0f, 2.0f, 0.0f, 1.0f};
  float q[3];
  (*t)->OnlineQ(s, q);
  std::vector<float> pq(3);
  p.QValues(s, pq.data());
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(pq[a], q[a] / 0.01f, 1e-3);  // reward units
  auto back = QPolicy::Deserialize(p.Serialize());
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  std::vector<float> bq(3);
  back->QValues(s, bq.data());
  EXPECT_EQ(bq, pq);
  std::string bytes = p.Serialize();
  EXPECT_EQ(QPolicy::Deserialize(bytes.substr(0, bytes.size() - 3)).status().code(),
            StatusCode::kCorruption);
  bytes[0] = 'X';
  EXPECT_EQ(QPolicy::Deserialize(bytes).status().code(), StatusCode::kCorruption);
}

TEST(DqnOptionsTest, RejectsOutOfRange) {
  DqnOptions o;
  o.gamma = 1.5;
  EXPECT_FALSE(ValidateDqnOptions(o).ok());
  o = DqnOptions{};
  o.replay_capacity = 1;
  EXPECT_FALSE(ValidateDqnOptions(o).ok());
  EXPECT_TRUE(ValidateDqnOptions(DqnOptions{}).ok());
}

// A tiny environment in which one first question is known to be best: with a
// budget of one question, only the answer to `key` tells MCI (+3) from NL
// (-3); every other answer leaves P(MCI) at 0.5, which is read as MCI and so
// is wrong for NL participants. The start state is the same for everyone,
// so asking `key` is worth +1000 and anything else +1000 or -500 by label
// (250 on average).
class TinyEnvironmentTest : public ::testing::TestWithParam<MaskingMode> {};

TEST_P(TinyEnvironmentTest, AgentLearnsTheInformativeFirstQuestion) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  const std::size_t greeting = *cat->IndexOf("greetings.how_are_you");
  const std::size_t key = *cat->IndexOf("hobbies.free_time");
  auto scorer = MciScorer::FromWeights({5.0, 0.0}, 0.0);
  ASSERT_TRUE(scorer.ok());
  EnvironmentOptions eo;
  eo.max_turns = 1;
  auto env = DialogueEnvironment::Create(*cat, *scorer, 2, 4, greeting, eo);
  ASSERT_TRUE(env.ok());
  auto sim = TrainUserSimulator({0}, {0.0f, 0.0f}, cat->size(), 2,
                                UserSimulatorOptions{4, 1, 1e-3, 0, 0, 1, 1}, 1);
  ASSERT_TRUE(sim.ok());
  std::vector<AgentParticipant> train(6);
  for (std::size_t i = 0; i < train.size(); ++i) {
    const int label = static_cast<int>(i % 2);
    train[i].env.simulator = &*sim;
    train[i].env.summary = {0.5f, 0.5f, 0.5f, 0.5f};  // the state does not tell labels apart
    train[i].env.label = label;
    train[i].env.real_response = [key, label](std::size_t q, float* out) {
      out[0] = q == key ? (label ? 3.0f : -3.0f) : 0.0f;
      out[1] = static_cast<float>(q % 7) / 7.0f;
      return true;
    };
  }
  DqnOptions o;
  o.hidden = 32;
  o.learning_rate = 1e-3;
  o.episodes_per_participant = 150;
  o.pretrain_updates = 0;
  o.replay_capacity = 5000;
  o.target_sync_episodes = 20;
  o.masking = GetParam();
  AgentTrainReport rep;
  auto policy = TrainAgent(&*env, train, o, 42, nullptr, &rep);
  ASSERT_TRUE(policy.ok()) << policy.status().ToString();
  EXPECT_EQ(rep.episodes, 900);
  int right = 0;
  for (const auto& p : train) {
    const EpisodeTrace tr = RunGreedyEpisode(&*env, *policy, &p.env);
    ASSERT_EQ(tr.questions.size(), 1u);
    right += tr.questions[0] == key ? 1 : 0;
  }
  EXPECT_EQ(right, 6) << "rep.final_accuracy=" << rep.final_accuracy;
}

INSTANTIATE_TEST_SUITE_P(Masks, TinyEnvironmentTest,
                         ::testing::Values(MaskingMode::kAdditive, MaskingMode::kMultiplicative),
                         [](const auto& info) { return std::string(MaskingName(info.param)); });

}  // namespace
}  // namespace screener
