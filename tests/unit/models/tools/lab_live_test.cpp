#include "models/tools/lab_live.h"

#include <gtest/gtest.h>

#include <fstream>

#include "models/cohort/synthetic_cohort.h"
#include "tests/unit/tiny_bundle.h"

namespace screener {
namespace {

TEST(SpearmanTest, RanksWithTies) {
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4}, {10, 20, 30, 40}), 1.0, 1e-12);
  EXPECT_NEAR(SpearmanCorrelation({1, 2, 3, 4}, {4, 3, 2, 1}), -1.0, 1e-12);
  // Ties take average ranks: a = (1.5, 1.5, 3), b = (1, 2, 3).
  EXPECT_NEAR(SpearmanCorrelation({0, 0, 5}, {1, 2, 3}), 0.8660254037844386, 1e-12);
  EXPECT_EQ(SpearmanCorrelation({1, 1, 1}, {1, 2, 3}), 0.0);
  EXPECT_EQ(SpearmanCorrelation({1, 2}, {1, 2, 3}), 0.0);
}

class LiveRespondentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto cat = testing::ShippedCatalogue();
    ASSERT_TRUE(cat.ok());
    catalogue_.emplace(std::move(cat).value());
    SynthOptions o;
    o.participants = 10;
    o.seed = 42;
    ASSERT_TRUE(WriteSyntheticCohort(*catalogue_, o, dir_.path()).ok());
    truth_ = dir_.path() + "/truth.json";
  }
  testing::TempDir dir_;
  std::optional<QuestionCatalogue> catalogue_;
  std::string truth_;
};

TEST_F(LiveRespondentTest, AnswersHeldOutAndFreshPeopleAfreshAndReproducibly) {
  LiveRespondentOptions o;
  o.fresh_per_split = 4;
  auto live = MakeLiveRespondent(truth_, *catalogue_, o);
  ASSERT_TRUE(live.ok()) << live.status().ToString();
  EXPECT_EQ(live->yield_profile, "default");
  EXPECT_EQ(live->question_weights.size(), catalogue_->size());
  auto r = live->factory(0, {"S002", "S005"});
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  ASSERT_EQ((*r)->size(), 6u);
  EXPECT_EQ((*r)->id(0), "S002");
  EXPECT_EQ((*r)->id(2), "F001");
  const std::size_t q = *catalogue_->IndexOf("greetings.how_are_you");
  EXPECT_TRUE((*r)->Askable(0, q, 0));
  auto a = (*r)->Answer(0, q, 0, 0), b = (*r)->Answer(0, q, 0, 0);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_FALSE(a->text.empty());
  EXPECT_EQ(a->text, b->text);  // the same draw for the same person, question and turn
  // Another split draws other fresh people.
  auto other = live->factory(1, {"S002"});
  ASSERT_TRUE(other.ok());
  bool differs = false;
  for (std::size_t i = 1; i < (*other)->size(); ++i)
    differs |= (*other)->Answer(i, q, 0, 0)->text != (*r)->Answer(i + 1, q, 0, 0)->text;
  EXPECT_TRUE(differs);
}

TEST_F(LiveRespondentTest, RefusesMissingTruthTheCorpusSeedAndUnknownPeople) {
  EXPECT_EQ(MakeLiveRespondent("", *catalogue_, {}).status().code(), StatusCode::kNotFound);
  LiveRespondentOptions same;
  same.fresh_seed = 42;
  EXPECT_EQ(MakeLiveRespondent(truth_, *catalogue_, same).status().code(),
            StatusCode::kInvalidArgument);
  auto live = MakeLiveRespondent(truth_, *catalogue_, {});
  ASSERT_TRUE(live.ok());
  EXPECT_EQ(live->factory(0, {"S999"}).status().code(), StatusCode::kNotFound);
  std::ofstream(dir_.path() + "/bad.json") << "{\"format\": \"something else\"}";
  EXPECT_EQ(MakeLiveRespondent(dir_.path() + "/bad.json", *catalogue_, {}).status().code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(GeneratorTruthPath(dir_.path(), ""), truth_);
  EXPECT_EQ(GeneratorTruthPath(dir_.path() + "/none", ""), "");
}

}  // namespace
}  // namespace screener
