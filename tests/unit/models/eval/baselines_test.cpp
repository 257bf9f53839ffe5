#include "models/eval/baselines.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "common/random.h"
#include "models/cohort/synthetic_cohort.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

class BaselinesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    ASSERT_TRUE(cat.ok()) << cat.status().ToString();
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
    std::string tmpl = (std::filesystem::temp_directory_path() / "screener-bl-XXXXXX").string();
    dir_ = new std::string(mkdtemp(tmpl.data()));
    SynthOptions o;
    o.participants = 30;
    o.mci_fraction = 0.4;
    o.with_question_ids = true;
    ASSERT_TRUE(WriteSyntheticCohort(*catalogue_, o, *dir_).ok());
    auto corpus = LoadCorpus(*dir_, *catalogue_);
    ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
    corpus_ = new Corpus(std::move(corpus).value());
  }
  static void TearDownTestSuite() {
    std::filesystem::remove_all(*dir_);
    delete corpus_;
    delete catalogue_;
    delete dir_;
  }

  static BaselinesOptions Options() {
    BaselinesOptions o;
    EncoderSpec lexical;
    lexical.kind = "lexical";
    o.encoders = {lexical};
    o.classifiers = {"lr_l1", "svm_l2"};
    o.splits.splits = 4;
    return o;
  }

  static QuestionCatalogue* catalogue_;
  static Corpus* corpus_;
  static std::string* dir_;
};
QuestionCatalogue* BaselinesTest::catalogue_ = nullptr;
Corpus* BaselinesTest::corpus_ = nullptr;
std::string* BaselinesTest::dir_ = nullptr;

TEST_F(BaselinesTest, SameSeedGivesIdenticalResultsWhateverTheThreadCount) {
  BaselinesOptions a = Options(), b = Options();
  a.threads = 1;
  b.threads = 2;
  auto ra = RunBaselines(*corpus_, *catalogue_, a);
  auto rb = RunBaselines(*corpus_, *catalogue_, b);
  ASSERT_TRUE(ra.ok()) << ra.status().ToString();
  ASSERT_TRUE(rb.ok()) << rb.status().ToString();
  EXPECT_EQ(ra->ToJson(), rb->ToJson());
  BaselinesOptions c = Options();
  c.splits.seed += 1;
  auto rc = RunBaselines(*corpus_, *catalogue_, c);
  ASSERT_TRUE(rc.ok());
  EXPECT_NE(ra->ToJson(), rc->ToJson());
}

TEST_F(BaselinesTest, ResultsRecordProvenanceAndEveryCell) {
  auto r = RunBaselines(*corpus_, *catalogue_, Options());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  auto doc = nlohmann::json::parse(r->ToJson());
  // One writer, one reader: FromJson of the document writes the same bytes.
  auto back = BaselinesResult::FromJson(r->ToJson());
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->ToJson(), r->ToJson());
  EXPECT_EQ(doc["format"], "screener-baselines");
  EXPECT_EQ(doc["corpus"]["participants"], 30);
  EXPECT_EQ(doc["corpus"]["transcripts_sha256"], corpus_->transcripts_sha256);
  EXPECT_EQ(doc["catalogue_sha256"], catalogue_->content_hash());
  ASSERT_EQ(doc["splits"]["indices"].size(), 4u);
  ASSERT_EQ(doc["results"].size(), 2u);
  for (const auto& row : doc["results"]) {
    EXPECT_EQ(row["per_split"].size(), 4u);
    for (const auto& s : row["per_split"]) {
      for (const char* k : {"auc", "sensitivity", "specificity", "f1"}) {
        EXPECT_GE(s[k].get<double>(), 0.0);
        EXPECT_LE(s[k].get<double>(), 1.0);
      }
    }
    EXPECT_THAT(row["encoder_ids"][0].get<std::string>(), HasSubstr("lexical/v1/"));
    ASSERT_EQ(row["dims"].size(), 4u);
    EXPECT_EQ(row["dims"][0], 70);
    EXPECT_FALSE(row["fitted_per_split"].get<bool>());
  }
  // Train and test sides of a split are disjoint and cover every participant.
  for (const auto& s : doc["splits"]["indices"]) {
    std::set<std::string> ids;
    for (const auto& p : s["train"]) ids.insert(p);
    for (const auto& p : s["test"]) EXPECT_TRUE(ids.insert(p).second);
    EXPECT_EQ(ids.size(), 30u);
  }
}

TEST_F(BaselinesTest, FittedEncodersRecordTheirPerSplitVocabulary) {
  BaselinesOptions o = Options();
  o.encoders[0].kind = "counts";
  o.classifiers = {"lr_l1"};
  BaselinesOptions two = o;
  two.threads = 2;
  o.threads = 1;
  auto r1 = RunBaselines(*corpus_, *catalogue_, o);
  auto r2 = RunBaselines(*corpus_, *catalogue_, two);
  ASSERT_TRUE(r1.ok() && r2.ok()) << r1.status().ToString();
  EXPECT_EQ(r1->ToJson(), r2->ToJson());
  auto row = nlohmann::json::parse(r1->ToJson())["results"][0];
  EXPECT_TRUE(row["fitted_per_split"].get<bool>());
  std::set<int> dims;
  for (const auto& d : row["dims"]) dims.insert(d.get<int>());
  std::set<std::string> ids;
  for (const auto& id : row["encoder_ids"]) ids.insert(id.get<std::string>());
  EXPECT_GT(ids.size(), 1u);  // each split fitted its own vocabulary
  EXPECT_GE(dims.size(), 1u);
}

TEST_F(BaselinesTest, ShuffledLabelsGiveChanceAuc) {
  // The same texts with labels permuted at random: nothing links text and
  // label, so the AUC over splits must sit near 0.5.
  Corpus shuffled = *corpus_;
  std::vector<std::optional<Label>> labels;
  for (const auto& p : shuffled.participants) labels.push_back(p.label);
  Rng rng(99);
  double sum = 0;
  int n = 0;
  for (int round = 0; round < 3; ++round) {
    rng.Shuffle(&labels);
    for (std::size_t i = 0; i < labels.size(); ++i) shuffled.participants[i].label = labels[i];
    BaselinesOptions o = Options();
    o.classifiers = {"lr_l1"};
    o.splits.splits = 10;
    o.splits.seed = 1000 + round;
    auto r = RunBaselines(shuffled, *catalogue_, o);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    sum += nlohmann::json::parse(r->ToJson())["results"][0]["mean"]["auc"].get<double>();
    ++n;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.12);
}

TEST_F(BaselinesTest, OneClassAndTinyClassCorporaGiveClearErrors) {
  Corpus one = *corpus_;
  for (auto& p : one.participants) p.label = Label::kNL;
  auto r = RunBaselines(one, *catalogue_, Options());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("no participant of class MCI"));
  Corpus tiny = one;
  tiny.participants[0].label = Label::kMCI;
  r = RunBaselines(tiny, *catalogue_, Options());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("class MCI has 1 participant"));
  Corpus none = *corpus_;
  for (auto& p : none.participants) p.label.reset();
  r = RunBaselines(none, *catalogue_, Options());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("no labelled participant"));
}

TEST_F(BaselinesTest, UnknownEncoderOrClassifierOrMissingModelIsAnError) {
  BaselinesOptions o = Options();
  o.classifiers = {"svm_rbf"};
  EXPECT_THAT(RunBaselines(*corpus_, *catalogue_, o).status().message(), HasSubstr("svm_rbf"));
  o = Options();
  o.encoders[0].kind = "bert";
  EXPECT_THAT(RunBaselines(*corpus_, *catalogue_, o).status().message(),
              HasSubstr("unknown encoder \"bert\""));
  o = Options();
  o.encoders[0].kind = "torchscript";
  EXPECT_THAT(RunBaselines(*corpus_, *catalogue_, o).status().message(), HasSubstr("--model"));
  o.encoders[0].torchscript_module = "/nonexistent/model.pt";
  o.encoders[0].torchscript_vocab = "/nonexistent/vocab.txt";
  auto r = RunBaselines(*corpus_, *catalogue_, o);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/"));
  o = Options();
  o.encoders[0].kind = "fasttext";
  o.encoders[0].fasttext_bin = "/nonexistent/vectors.bin";
  r = RunBaselines(*corpus_, *catalogue_, o);
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("/nonexistent/vectors.bin"));
}

}  // namespace
}  // namespace screener
