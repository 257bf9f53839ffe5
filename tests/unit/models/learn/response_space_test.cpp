#include "models/learn/response_space.h"

#include <gtest/gtest.h>

#include <cmath>

#include "models/cohort/synthetic_cohort.h"
#include "models/text/encoder_factory.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

TEST(ResponseScalerTest, StandardisesAndZeroesConstantDimensions) {
  const std::vector<float> data = {1, 5, 3, 5, 5, 5};  // 3 rows x 2
  const ResponseScaler s = ResponseScaler::Fit(data, 2);
  EXPECT_DOUBLE_EQ(s.mean()[0], 3.0);
  EXPECT_NEAR(s.sd()[0], std::sqrt(8.0 / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(s.sd()[1], 0.0);
  float v[2] = {3.0f, 9.0f};
  s.Apply(v);
  EXPECT_FLOAT_EQ(v[0], 0.0f);
  EXPECT_FLOAT_EQ(v[1], 0.0f);
  auto back = ResponseScaler::Deserialize(s.Serialize());
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->mean(), s.mean());
  EXPECT_EQ(ResponseScaler::Deserialize("junk").status().code(), StatusCode::kCorruption);
}

TEST(EncodeCorpusTest, EncodesEveryAnsweredTurnOfLabelledParticipants) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  testing::TempDir dir;
  SynthOptions o;
  o.participants = 6;
  o.with_question_ids = true;
  ASSERT_TRUE(WriteSyntheticCohort(*cat, o, dir.path()).ok());
  auto corpus = LoadCorpus(dir.path(), *cat);
  ASSERT_TRUE(corpus.ok());
  EncoderSpec spec;
  spec.kind = "lexical";
  auto enc = MakeEncoder(spec, {}, 1);
  ASSERT_TRUE(enc.ok());
  auto ec = EncodeCorpus(*corpus, **enc);
  ASSERT_TRUE(ec.ok()) << ec.status().ToString();
  EXPECT_EQ(ec->participants.size(), 6u);
  EXPECT_EQ(ec->dim, (*enc)->dim());
  std::size_t answered = 0;
  for (const auto& p : corpus->participants)
    for (const auto& c : p.conversations)
      for (const auto& t : c.turns) answered += t.answered;
  ASSERT_EQ(ec->vectors.size(), answered * ec->dim);
  // Scaled: every non-constant dimension has mean 0 over the turns.
  for (std::size_t j = 0; j < ec->dim; ++j) {
    double m = 0;
    for (std::size_t i = 0; i < answered; ++i) m += ec->vector(i)[j];
    EXPECT_NEAR(m / answered, 0.0, 1e-4) << "dimension " << j;
  }
  // A turn's row holds the scaled encoding of its response.
  const CorpusTurn* first = nullptr;
  for (const auto& t : corpus->participants[0].conversations[0].turns)
    if (t.answered && !first) first = &t;
  ASSERT_NE(first, nullptr);
  std::vector<float> v(ec->dim);
  ASSERT_TRUE((*enc)->Encode(first->response, v.data()).ok());
  ec->scaler.Apply(v.data());
  std::size_t row = 0;
  for (const auto& t : ec->participants[0].conversations[0].turns)
    if (t.answered) {
      row = t.row;
      break;
    }
  for (std::size_t j = 0; j < ec->dim; ++j) EXPECT_FLOAT_EQ(ec->vector(row)[j], v[j]);

  std::vector<std::size_t> qs;
  std::vector<float> ys;
  ec->SimulatorData(0, {0}, &qs, &ys);
  EXPECT_EQ(ys.size(), qs.size() * ec->dim);
  EXPECT_EQ(ec->Means({0, 1}).rows, 2u);
}

}  // namespace
}  // namespace screener
