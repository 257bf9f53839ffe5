#include "models/agent/mci_scorer.h"

#include <gtest/gtest.h>

#include "common/random.h"
#include "models/trainer/agent_pipeline.h"

namespace screener {
namespace {

// 40 rows, 3 columns on different scales; MCI when column 0 is high.
void Data(Matrix* x, std::vector<int>* y) {
  Rng rng(5);
  *x = Matrix(40, 3);
  y->clear();
  for (std::size_t i = 0; i < 40; ++i) {
    const int label = static_cast<int>(i % 2);
    x->at(i, 0) = 10.0 + 4.0 * label + rng.Normal(0, 3);
    x->at(i, 1) = 0.01 * rng.Normal();
    x->at(i, 2) = 7.0;  // constant: standardises to 0
    y->push_back(label);
  }
}

class MciScorerTest : public ::testing::TestWithParam<const char*> {};

TEST_P(MciScorerTest, MatchesTheClassifierOnStandardisedInput) {
  Matrix x;
  std::vector<int> y;
  Data(&x, &y);
  Standardizer st;
  st.Fit(x);
  auto clf = MakeClassifier(GetParam());
  ASSERT_TRUE(clf.ok());
  ASSERT_TRUE((*clf)->Fit(st.Transform(x), y, 11).ok());
  auto expected = (*clf)->PredictProba(st.Transform(x));
  ASSERT_TRUE(expected.ok());
  auto scorer = MciScorerFromFitted(st, **clf);
  ASSERT_TRUE(scorer.ok()) << scorer.status().ToString();
  EXPECT_EQ(scorer->kind(), GetParam());
  auto back = MciScorer::Deserialize(scorer->Serialize());
  ASSERT_TRUE(back.ok());
  for (std::size_t i = 0; i < x.rows; ++i) {
    std::vector<float> row(x.row(i), x.row(i) + 3);
    EXPECT_NEAR(scorer->ProbabilityMci(row.data()), (*expected)[i], 1e-5) << "row " << i;
    EXPECT_DOUBLE_EQ(back->ProbabilityMci(row.data()), scorer->ProbabilityMci(row.data()));
  }
}

INSTANTIATE_TEST_SUITE_P(LinearKinds, MciScorerTest,
                         ::testing::Values("lr_l1", "svm_l1", "svm_l2"));

TEST(MciScorerRefusalTest, NonLinearAndUnfittedClassifiersAreRefused) {
  Matrix x;
  std::vector<int> y;
  Data(&x, &y);
  Standardizer st;
  st.Fit(x);
  auto lr = MakeClassifier("lr_l1");
  EXPECT_EQ(MciScorerFromFitted(st, **lr).status().code(), StatusCode::kFailedPrecondition);
  auto rf = MakeClassifier("rf");
  ASSERT_TRUE((*rf)->Fit(st.Transform(x), y, 1).ok());
  EXPECT_EQ(MciScorerFromFitted(st, **rf).status().code(), StatusCode::kFailedPrecondition);
  Standardizer narrow;
  narrow.Fit(Matrix(3, 2));
  ASSERT_TRUE((*lr)->Fit(st.Transform(x), y, 1).ok());
  EXPECT_EQ(MciScorerFromFitted(narrow, **lr).status().code(), StatusCode::kInvalidArgument);
}

TEST(MciScorerRefusalTest, DamagedBytesAreCorruption) {
  auto s = MciScorer::FromWeights({1.0, -2.0}, 0.5);
  ASSERT_TRUE(s.ok());
  const std::string bytes = s->Serialize();
  EXPECT_EQ(MciScorer::Deserialize(bytes.substr(0, bytes.size() - 1)).status().code(),
            StatusCode::kCorruption);
  EXPECT_EQ(MciScorer::Deserialize(bytes + "x").status().code(), StatusCode::kCorruption);
  EXPECT_EQ(MciScorer::Deserialize("").status().code(), StatusCode::kCorruption);
  const float v[2] = {1.0f, 0.25f};  // decision 1 - 0.5 + 0.5 = 1
  EXPECT_NEAR(s->ProbabilityMci(v), 1.0 / (1.0 + std::exp(-1.0)), 1e-12);
}

}  // namespace
}  // namespace screener
