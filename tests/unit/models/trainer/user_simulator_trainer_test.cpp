#include "models/trainer/user_simulator_trainer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"
#include "models/agent/user_simulator.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

// A participant whose answer to question q is a fixed vector m[q] plus noise.
struct KnownMapping {
  std::size_t d = 12, c = 6;
  std::vector<float> means;  // d x c
  std::vector<std::size_t> questions;
  std::vector<float> targets;

  KnownMapping(int turns_per_question, double noise, std::uint64_t seed) {
    Rng rng(seed);
    means.resize(d * c);
    for (float& m : means) m = static_cast<float>(rng.Normal(0.0, 1.0));
    for (int r = 0; r < turns_per_question; ++r)
      for (std::size_t q = 0; q < d; ++q) {
        questions.push_back(q);
        for (std::size_t k = 0; k < c; ++k)
          targets.push_back(means[q * c + k] + static_cast<float>(rng.Normal(0.0, noise)));
      }
  }
};

UserSimulatorOptions SmallSimulator() {
  UserSimulatorOptions o;
  o.hidden = 64;
  o.max_epochs = 400;
  o.learning_rate = 3e-3;
  o.l2 = 1e-5;
  return o;
}

TEST(UserSimulator, LearnsAKnownMapping) {
  KnownMapping data(8, 0.1, 7);
  auto sim = TrainUserSimulator(data.questions, data.targets, data.d, data.c, SmallSimulator(), 1);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  // Prediction error against the true means, relative to their variance (1).
  double se = 0;
  std::vector<float> out(data.c);
  for (std::size_t q = 0; q < data.d; ++q) {
    sim->Predict(q, out.data());
    for (std::size_t k = 0; k < data.c; ++k) se += std::pow(out[k] - data.means[q * data.c + k], 2);
  }
  const double mse = se / static_cast<double>(data.d * data.c);
  EXPECT_LT(mse, 0.05) << "epochs " << sim->report().epochs;
  EXPECT_GT(sim->report().epochs, 0);
  EXPECT_GT(sim->report().holdout_mse, 0.0);
  EXPECT_EQ(sim->report().turns, static_cast<int>(data.questions.size()));
}

TEST(UserSimulator, SameSeedSameWeightsOtherSeedOther) {
  KnownMapping data(3, 0.3, 9);
  UserSimulatorOptions o = SmallSimulator();
  o.max_epochs = 30;
  auto a = TrainUserSimulator(data.questions, data.targets, data.d, data.c, o, 5);
  auto b = TrainUserSimulator(data.questions, data.targets, data.d, data.c, o, 5);
  auto c = TrainUserSimulator(data.questions, data.targets, data.d, data.c, o, 6);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->Serialize(), b->Serialize());
  EXPECT_NE(a->Serialize(), c->Serialize());
  EXPECT_EQ(a->FirstLayerSummary().size(), 64u);
}

TEST(UserSimulator, SerializeRoundTripsAndRejectsDamage) {
  KnownMapping data(2, 0.3, 11);
  UserSimulatorOptions o = SmallSimulator();
  o.max_epochs = 5;
  auto sim = TrainUserSimulator(data.questions, data.targets, data.d, data.c, o, 3);
  ASSERT_TRUE(sim.ok());
  const std::string bytes = sim->Serialize();
  auto back = UserSimulator::Deserialize(bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  std::vector<float> x(data.c), y(data.c);
  for (std::size_t q = 0; q < data.d; ++q) {
    sim->Predict(q, x.data());
    back->Predict(q, y.data());
    EXPECT_EQ(x, y);
  }
  EXPECT_EQ(UserSimulator::Deserialize(bytes.substr(0, bytes.size() - 4)).status().code(),
            StatusCode::kCorruption);
  EXPECT_EQ(UserSimulator::Deserialize("not a simulator at all").status().code(),
            StatusCode::kCorruption);
}

TEST(UserSimulator, BadInputIsRefusedWithAReason) {
  UserSimulatorOptions o = SmallSimulator();
  EXPECT_THAT(TrainUserSimulator({}, {}, 5, 2, o, 1).status().message(), HasSubstr("no turns"));
  EXPECT_THAT(TrainUserSimulator({0, 1}, {1, 2, 3}, 5, 2, o, 1).status().message(),
              HasSubstr("3 target values for 2 turns"));
  EXPECT_THAT(TrainUserSimulator({7}, {1, 2}, 5, 2, o, 1).status().message(),
              HasSubstr("asks question 7, catalogue has 5"));
  EXPECT_THAT(TrainUserSimulator({0}, {NAN, 1}, 5, 2, o, 1).status().message(),
              HasSubstr("non-finite"));
  o.hidden = 0;
  EXPECT_THAT(TrainUserSimulator({0}, {1, 1}, 5, 2, o, 1).status().message(),
              HasSubstr("options out of range"));
}

}  // namespace
}  // namespace screener
