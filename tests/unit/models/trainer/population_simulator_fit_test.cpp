#include "models/trainer/population_simulator_fit.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "common/random.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

// `people` participants (every third MCI), each with a person effect added to
// every dimension of every answer, answering each of `questions` questions
// `repeats` times with 3-dimensional vectors; only question `signal` carries
// the label (+1.5 on dimension 0 for MCI). `held_out` gets one more answer
// per person and question (participant, question, vector), not in the corpus.
struct Cohort {
  EncodedCorpus corpus;
  std::vector<double> person;
  struct Answer {
    std::size_t participant, question;
    std::vector<float> v;
  };
  std::vector<Answer> held_out;
};

Cohort MakeCohort(int people, std::size_t questions, std::size_t signal, int repeats,
                  std::uint64_t seed) {
  Cohort out;
  EncodedCorpus& c = out.corpus;
  c.dim = 3;
  Rng rng(seed);
  auto normal = [&] { return rng.Normal(); };
  for (int i = 0; i < people; ++i) {
    EncodedParticipant p;
    p.id = "P" + std::to_string(i);
    p.label = i % 3 == 0 ? 1 : 0;
    out.person.push_back(1.0 * normal());
    auto answer = [&](std::size_t q) {
      std::vector<float> v(c.dim);
      for (std::size_t j = 0; j < c.dim; ++j)
        v[j] = static_cast<float>(normal() + out.person.back() +
                                  (j == 0 && q == signal && p.label == 1 ? 1.5 : 0.0));
      return v;
    };
    EncodedConversation conv;
    for (int r = 0; r < repeats; ++r)
      for (std::size_t q = 0; q < questions; ++q) {
        conv.turns.push_back({q, true, c.vectors.size() / c.dim});
        for (float x : answer(q)) c.vectors.push_back(x);
      }
    for (std::size_t q = 0; q < questions; ++q)
      out.held_out.push_back({static_cast<std::size_t>(i), q, answer(q)});
    p.conversations.push_back(std::move(conv));
    c.participants.push_back(std::move(p));
  }
  return out;
}

TEST(PopulationSimulatorFitTest, AnswersLikeTheClassAndThePerson) {
  const std::size_t questions = 6, signal = 4;
  const Cohort h = MakeCohort(90, questions, signal, 4, 7);
  PopulationSimulatorFit fit;
  auto sim = FitPopulationSimulator(h.corpus, questions, {}, &fit);
  ASSERT_TRUE(sim.ok()) << sim.status().ToString();
  ASSERT_EQ(sim->participants(), 90u);
  EXPECT_EQ(sim->answers(0), 24);
  EXPECT_LT(fit.train_mse, fit.baseline_mse);
  // The class gap on the one question that carries the label, on no other
  // (dimension 0 against 1, so that the classes' mean person effects cancel;
  // sd of the gap about 0.16 here).
  const auto& cm = sim->parameters().class_mean;
  for (std::size_t q = 0; q < questions; ++q) {
    const double gap = (cm[1][q * 3] - cm[0][q * 3]) - (cm[1][q * 3 + 1] - cm[0][q * 3 + 1]);
    EXPECT_NEAR(gap, q == signal ? 1.5 : 0.0, 0.6) << "question " << q;
  }
  // Each person's offset follows their person effect.
  double agree = 0, total = 0;
  for (std::size_t i = 0; i < h.person.size(); ++i) {
    agree += h.person[i] * sim->parameters().offsets[i * 3 + 2];
    total += h.person[i] * h.person[i];
  }
  EXPECT_GT(agree / total, 0.6);
  // Answers the model has not seen: better than the population's mean.
  double err = 0, base = 0, mean = 0;
  for (const auto& a : h.held_out) mean += a.v[1] / h.held_out.size();
  std::vector<float> out(3);
  for (const auto& a : h.held_out) {
    sim->Predict(a.participant, a.question, out.data());
    err += (a.v[1] - out[1]) * (a.v[1] - out[1]);
    base += (a.v[1] - mean) * (a.v[1] - mean);
  }
  EXPECT_LT(err, 0.7 * base);
}

TEST(PopulationSimulatorFitTest, AQuestionAPersonNeverAnsweredGetsTheirClassAndOffset) {
  Cohort h = MakeCohort(30, 4, 2, 3, 9);
  // Participant 3 never answers question 1.
  auto& turns = h.corpus.participants[3].conversations[0].turns;
  std::erase_if(turns, [](const EncodedTurn& t) { return t.question == 1; });
  auto sim = FitPopulationSimulator(h.corpus, 4);
  ASSERT_TRUE(sim.ok());
  std::vector<float> out(3);
  sim->Predict(3, 1, out.data());
  const auto& p = sim->parameters();
  for (std::size_t j = 0; j < 3; ++j)
    EXPECT_FLOAT_EQ(
        out[j], p.class_mean[p.label[3]][3 + j] + p.offsets[9 + j]);  // question 1, participant 3
  EXPECT_EQ(sim->answers(3), 9);
}

TEST(PopulationSimulatorFitTest, SameCorpusSameBytesAndTheBytesRoundTrip) {
  const Cohort h = MakeCohort(12, 3, 0, 2, 5);
  auto a = FitPopulationSimulator(h.corpus, 3), b = FitPopulationSimulator(h.corpus, 3);
  ASSERT_TRUE(a.ok() && b.ok());
  const std::string bytes = a->Serialize();
  EXPECT_EQ(bytes, b->Serialize());
  auto back = PopulationSimulator::Deserialize(bytes);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->Serialize(), bytes);
  EXPECT_EQ(PopulationSimulator::Deserialize(bytes.substr(0, bytes.size() - 1)).status().code(),
            StatusCode::kCorruption);
  EXPECT_EQ(PopulationSimulator::Deserialize("SCRPOPS1").status().code(), StatusCode::kCorruption);
  EXPECT_EQ(PopulationSimulator::Deserialize("not a simulator").status().code(),
            StatusCode::kCorruption);
}

TEST(PopulationSimulatorFitTest, BadInputIsRefusedWithAReason) {
  EncodedCorpus empty;
  empty.dim = 3;
  EXPECT_THAT(FitPopulationSimulator(empty, 3).status().message(), HasSubstr("no answered turn"));
  const Cohort h = MakeCohort(6, 3, 0, 1, 1);
  EXPECT_THAT(FitPopulationSimulator(h.corpus, 2).status().message(),
              HasSubstr("outside a catalogue of 2"));
  PopulationSimulator::Parameters p;
  p.dim = 2;
  p.num_questions = 1;
  p.class_mean = {std::vector<float>(2), std::vector<float>(2)};
  p.label = {2};
  p.answers = {1};
  p.offsets = {0, 0};
  EXPECT_THAT(PopulationSimulator::Create(p).status().message(), HasSubstr("has label 2"));
  p.label = {1};
  p.offsets = {0, NAN};
  EXPECT_THAT(PopulationSimulator::Create(p).status().message(), HasSubstr("non-finite"));
  p.offsets = {0};
  EXPECT_THAT(PopulationSimulator::Create(p).status().message(), HasSubstr("offset values"));
}

}  // namespace
}  // namespace screener
