#include "models/trainer/dqn.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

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

// How far the OpenBLAS trainer may drift from the libtorch one (scaled
// units for the update test, reward units for the short training run).
// Measured on the development VM: at most 7e-8 after 50 updates (losses
// 5e-8 apart); 6e-5 after the short run, where |Q| reaches 330.
constexpr double kUpdateTolerance = 1e-6;
constexpr double kShortRunTolerance = 0.5;

// `n` seeded transitions of `state_dim` Normal features, a few masked
// actions and terminals, and rewards of the agent's magnitudes.
ReplayBuffer RandomBuffer(std::size_t state_dim, std::size_t actions, int n, std::uint64_t seed) {
  Rng rng(seed);
  ReplayBuffer b(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    Transition t;
    for (std::size_t d = 0; d < state_dim; ++d) t.state.push_back(static_cast<float>(rng.Normal()));
    for (std::size_t d = 0; d < state_dim; ++d)
      t.next_state.push_back(static_cast<float>(rng.Normal()));
    for (std::size_t a = 0; a < actions; ++a) t.next_mask.push_back(rng.Uniform() < 0.8 ? 1 : 0);
    t.next_mask[0] = 1;
    t.action = rng.Index(actions);
    t.terminal = rng.Uniform() < 0.2;
    t.reward = t.terminal ? (rng.Uniform() < 0.5 ? 1000.0f : -500.0f) : -10.0f;
    b.Add(std::move(t));
  }
  return b;
}

std::unique_ptr<DqnTrainer> MakeTrainer(DqnOptions o, DqnBackend backend, std::uint64_t seed) {
  o.backend = backend;
  auto t = DqnTrainer::Create(20, 6, o, seed);
  EXPECT_TRUE(t.ok()) << t.status().ToString();
  return t.ok() ? std::move(*t) : nullptr;
}

double MaxAbsDiff(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::fabs(double{a[i]} - b[i]));
  return d;
}

TEST(DqnBackendTest, NamesRoundTripAndBothStartFromTheSameWeights) {
  for (DqnBackend b : {DqnBackend::kBlas, DqnBackend::kTorch})
    EXPECT_EQ(*ParseDqnBackend(DqnBackendName(b)), b);
  EXPECT_FALSE(ParseDqnBackend("eigen").ok());
  const auto blas = MakeTrainer(Small(), DqnBackend::kBlas, 4);
  const auto torch = MakeTrainer(Small(), DqnBackend::kTorch, 4);
  ASSERT_TRUE(blas && torch);
  EXPECT_EQ(blas->Weights().w1, torch->Weights().w1);
  EXPECT_EQ(blas->Weights().b3, torch->Weights().b3);
  EXPECT_NE(blas->Weights().w1, MakeTrainer(Small(), DqnBackend::kBlas, 5)->Weights().w1);
}

struct UpdateCase {
  MaskingMode masking;
  bool huber;
};

class DqnBackendUpdateTest : public ::testing::TestWithParam<UpdateCase> {};

// The same minibatches through both backends from the same weights: losses,
// weights (after Adam) and Q-values agree to float rounding.
TEST_P(DqnBackendUpdateTest, BlasUpdatesMatchLibtorch) {
  DqnOptions o = Small();
  o.hidden = 24;
  o.batch_size = 8;
  o.learning_rate = 1e-3;
  o.masking = GetParam().masking;
  o.huber = GetParam().huber;
  const ReplayBuffer buffer = RandomBuffer(20, 6, 64, 17);
  auto blas = MakeTrainer(o, DqnBackend::kBlas, 3);
  auto torch = MakeTrainer(o, DqnBackend::kTorch, 3);
  ASSERT_TRUE(blas && torch);
  Rng rb(9), rt(9);
  for (int u = 0; u < 50; ++u) {
    auto lb = blas->Update(buffer, &rb);
    auto lt = torch->Update(buffer, &rt);
    ASSERT_TRUE(lb.ok() && lt.ok());
    ASSERT_NEAR(*lb, *lt, kUpdateTolerance * (1 + std::fabs(*lt))) << "update " << u;
    if (u % 10 == 9) {
      blas->SyncTarget();
      torch->SyncTarget();
    }
  }
  const QPolicy::Weights wb = blas->Weights(), wt = torch->Weights();
  EXPECT_LT(MaxAbsDiff(wb.w1, wt.w1), kUpdateTolerance);
  EXPECT_LT(MaxAbsDiff(wb.b2, wt.b2), kUpdateTolerance);
  EXPECT_LT(MaxAbsDiff(wb.w3, wt.w3), kUpdateTolerance);
  // And they moved: 50 steps of 1e-3 leave the start far behind.
  EXPECT_GT(MaxAbsDiff(wb.w3, MakeTrainer(o, DqnBackend::kBlas, 3)->Weights().w3), 1e-2);
  std::vector<float> qb(6), qt(6);
  blas->OnlineQ(buffer.at(0).state.data(), qb.data());
  torch->OnlineQ(buffer.at(0).state.data(), qt.data());
  EXPECT_LT(MaxAbsDiff(qb, qt), kUpdateTolerance);
}

INSTANTIATE_TEST_SUITE_P(Losses, DqnBackendUpdateTest,
                         ::testing::Values(UpdateCase{MaskingMode::kAdditive, true},
                                           UpdateCase{MaskingMode::kMultiplicative, true},
                                           UpdateCase{MaskingMode::kAdditive, false}),
                         [](const auto& info) {
                           return std::string(MaskingName(info.param.masking)) +
                                  (info.param.huber ? "_huber" : "_mse");
                         });

TEST(DqnBackendTest, BlasTrainingIsTheSameBitsForASeed) {
  const ReplayBuffer buffer = RandomBuffer(20, 6, 64, 17);
  std::vector<QPolicy::Weights> runs;
  for (int r = 0; r < 2; ++r) {
    auto t = MakeTrainer(Small(), DqnBackend::kBlas, 3);
    ASSERT_TRUE(t);
    Rng rng(9);
    for (int u = 0; u < 30; ++u) ASSERT_TRUE(t->Update(buffer, &rng).ok());
    runs.push_back(t->Weights());
  }
  EXPECT_EQ(runs[0].w1, runs[1].w1);
  EXPECT_EQ(runs[0].w3, runs[1].w3);
  EXPECT_EQ(runs[0].b3, runs[1].b3);
}

TEST(DqnBackendTest, LoadRefusesAnotherShape) {
  auto t = MakeTrainer(Small(), DqnBackend::kBlas, 3);
  ASSERT_TRUE(t);
  QPolicy::Weights w = t->Weights();
  EXPECT_TRUE(t->Load(w).ok());
  w.b3.pop_back();
  EXPECT_EQ(t->Load(w).code(), StatusCode::kInvalidArgument);
}

// A tiny environment in which one first question is known to be best: with a
// budget of one question, only the answer to `key` tells MCI (+3) from NL
// (-3); every other answer leaves P(MCI) at 0.5, which is read as MCI and so
// is wrong for NL participants. The start state is the same for everyone,
// so asking `key` is worth +1000 and anything else +1000 or -500 by label
// (250 on average).
struct TinySetup {
  std::optional<QuestionCatalogue> cat;
  std::optional<MciScorer> scorer;  // the environment points to it
  std::optional<DialogueEnvironment> env;
  std::optional<UserSimulator> sim;
  std::vector<AgentParticipant> train;
  std::size_t key = 0;
};

void MakeTinySetup(TinySetup* t) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  t->cat = std::move(*cat);
  const std::size_t greeting = *t->cat->IndexOf("greetings.how_are_you");
  const std::size_t key = t->key = *t->cat->IndexOf("hobbies.free_time");
  auto scorer = MciScorer::FromWeights({5.0, 0.0}, 0.0);
  ASSERT_TRUE(scorer.ok());
  t->scorer.emplace(std::move(*scorer));
  EnvironmentOptions eo;
  eo.max_turns = 1;
  auto env = DialogueEnvironment::Create(*t->cat, *t->scorer, 2, 4, greeting, eo);
  ASSERT_TRUE(env.ok());
  t->env.emplace(std::move(*env));
  auto sim = TrainUserSimulator({0}, {0.0f, 0.0f}, t->cat->size(), 2,
                                UserSimulatorOptions{4, 1, 1e-3, 0, 0, 1, 1}, 1);
  ASSERT_TRUE(sim.ok());
  t->sim.emplace(std::move(*sim));
  t->train.resize(6);
  for (std::size_t i = 0; i < t->train.size(); ++i) {
    const int label = static_cast<int>(i % 2);
    t->train[i].env.simulator = &*t->sim;
    t->train[i].env.summary = {0.5f, 0.5f, 0.5f, 0.5f};  // the state does not tell labels apart
    t->train[i].env.label = label;
    t->train[i].env.real_response = [key, label](std::size_t q, float* out) {
      out[0] = q == key ? (label ? 3.0f : -3.0f) : 0.0f;
      out[1] = static_cast<float>(q % 7) / 7.0f;
      return true;
    };
  }
}

DqnOptions TinyOptions(MaskingMode masking) {
  DqnOptions o;
  o.hidden = 32;
  o.learning_rate = 1e-3;
  o.episodes_per_participant = 150;
  o.pretrain_updates = 0;
  o.replay_capacity = 5000;
  o.target_sync_episodes = 20;
  o.masking = masking;
  return o;
}

class TinyEnvironmentTest : public ::testing::TestWithParam<MaskingMode> {};

TEST_P(TinyEnvironmentTest, AgentLearnsTheInformativeFirstQuestion) {
  TinySetup t;
  ASSERT_NO_FATAL_FAILURE(MakeTinySetup(&t));
  AgentTrainReport rep;
  auto policy = TrainAgent(&*t.env, t.train, TinyOptions(GetParam()), 42, nullptr, &rep);
  ASSERT_TRUE(policy.ok()) << policy.status().ToString();
  EXPECT_EQ(rep.episodes, 900);
  int right = 0;
  for (const auto& p : t.train) {
    const EpisodeTrace tr = RunGreedyEpisode(&*t.env, *policy, &p.env);
    ASSERT_EQ(tr.questions.size(), 1u);
    right += tr.questions[0] == t.key ? 1 : 0;
  }
  EXPECT_EQ(right, 6) << "rep.final_accuracy=" << rep.final_accuracy;
}

// The whole of Algorithm 1 on the tiny environment with each backend from
// the same seed: the OpenBLAS trainer's Q-values end close to libtorch's.
// Rounding differs between the two (summation order in the products), so
// a greedy choice could flip and the runs drift apart; the bound leaves room
// for that, and is still well under the trained values (|Q| > 100).
TEST_P(TinyEnvironmentTest, BlasTrainingEndsCloseToLibtorch) {
  TinySetup t;
  ASSERT_NO_FATAL_FAILURE(MakeTinySetup(&t));
  DqnOptions o = TinyOptions(GetParam());
  o.episodes_per_participant = 30;
  std::vector<std::vector<float>> q;
  for (DqnBackend b : {DqnBackend::kBlas, DqnBackend::kTorch}) {
    o.backend = b;
    auto policy = TrainAgent(&*t.env, t.train, o, 42, nullptr, nullptr);
    ASSERT_TRUE(policy.ok()) << policy.status().ToString();
    t.env->Reset(&t.train[0].env);
    q.emplace_back(policy->num_actions());
    policy->QValues(t.env->state().data(), q.back().data());
  }
  double max_diff = 0, max_abs = 0;
  for (std::size_t a = 0; a < q[0].size(); ++a) {
    max_diff = std::max(max_diff, static_cast<double>(std::fabs(q[0][a] - q[1][a])));
    max_abs = std::max(max_abs, static_cast<double>(std::fabs(q[1][a])));
  }
  EXPECT_GT(max_abs, 1.0);  // trained values, in reward units
  EXPECT_LT(max_diff, kShortRunTolerance) << "largest |Q| " << max_abs;
}

INSTANTIATE_TEST_SUITE_P(Masks, TinyEnvironmentTest,
                         ::testing::Values(MaskingMode::kAdditive, MaskingMode::kMultiplicative),
                         [](const auto& info) { return std::string(MaskingName(info.param)); });

}  // namespace
}  // namespace screener
