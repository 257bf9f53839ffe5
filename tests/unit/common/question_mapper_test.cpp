#include "common/question_mapper.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "common/corpus.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

class QuestionMapperTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    ASSERT_TRUE(cat.ok()) << cat.status().ToString();
    catalogue_ = new QuestionCatalogue(std::move(cat).value());
  }
  static void TearDownTestSuite() {
    delete catalogue_;
    catalogue_ = nullptr;
  }
  static const QuestionCatalogue& cat() { return *catalogue_; }
  static std::size_t Id(const std::string& id) { return *catalogue_->IndexOf(id); }

  // Top-1 accuracy of `mapper` on a labelled JSONL file.
  static double Accuracy(const QuestionMapper& mapper, const std::string& path, int* n) {
    auto text = ReadFile(path);
    EXPECT_TRUE(text.ok()) << path;
    int correct = 0;
    *n = 0;
    std::size_t pos = 0;
    while (text.ok() && pos < text->size()) {
      std::size_t end = text->find('\n', pos);
      if (end == std::string::npos) end = text->size();
      std::string line = text->substr(pos, end - pos);
      pos = end + 1;
      if (line.empty()) continue;
      auto j = nlohmann::json::parse(line);
      auto q = catalogue_->IndexOf(j["question_id"].get<std::string>());
      EXPECT_TRUE(q.has_value()) << line;
      ++*n;
      correct += mapper.Map(j["text"].get<std::string>()).question == q;
    }
    return *n ? static_cast<double>(correct) / *n : 0.0;
  }

  static QuestionCatalogue* catalogue_;
};
QuestionCatalogue* QuestionMapperTest::catalogue_ = nullptr;

TEST_F(QuestionMapperTest, DelexicalisesKnownSlotValuesLongestFirst) {
  QuestionMapper m(cat());
  // Every slot value of the catalogue is replaced by a placeholder of its type.
  for (const SlotType& st : cat().slot_types()) {
    const std::string d = m.Delexicalise("what about " + st.values.front() + " then");
    EXPECT_NE(d.find("<" + st.name + ">"), std::string::npos) << st.values.front() << " -> " << d;
  }
  EXPECT_EQ(m.Delexicalise("  So, WHAT did you   do?! "), "so what did you do");
}

TEST_F(QuestionMapperTest, EveryCanonicalTextAndParaphraseMapsToItsEntry) {
  QuestionMapper m(cat());
  for (std::size_t q = 0; q < cat().size(); ++q) {
    const Question& question = cat().question(q);
    if (question.category != Category::kUnspecified) {
      EXPECT_EQ(m.Map(question.text).question, q) << question.id << ": " << question.text;
    }
    for (const auto& p : question.paraphrases)
      EXPECT_EQ(m.Map(p).question, q) << question.id << ": " << p;
  }
}

TEST_F(QuestionMapperTest, OffCatalogueRemarkFallsBackToTheTopicsUnspecifiedComment) {
  QuestionMapper m(cat());
  // Nothing in it resembles a catalogue entry: the conversation's topic decides.
  QuestionMapping r = m.Map("zyxw qqqq vvvv", "occupational");
  EXPECT_TRUE(r.below_threshold);
  EXPECT_EQ(r.question, Id("unspecified.occupational"));
  EXPECT_EQ(m.Map("zyxw qqqq vvvv").question, Id("unspecified.general"));
  EXPECT_EQ(m.Map("").question, Id("unspecified.general"));
}

TEST_F(QuestionMapperTest, CachedMappingEqualsUncached) {
  QuestionMapperOptions o;
  o.cache_capacity = 4;  // force clears
  QuestionMapper m(cat(), o);
  for (int round = 0; round < 2; ++round) {
    for (std::size_t q = 0; q < cat().size(); ++q) {
      const std::string& t = cat().question(q).paraphrases[0];
      QuestionMapping a = m.Map(t, "picture"), b = m.MapCached(t, "picture");
      EXPECT_EQ(a.question, b.question);
      EXPECT_DOUBLE_EQ(a.score, b.score);
    }
  }
}

// The held-out set: hand-written interviewer utterances not in the catalogue
// (tests/fixtures/mapping/README.md). Never used to tune the threshold.
TEST_F(QuestionMapperTest, TopOneAccuracyOnHeldOutParaphrasesIsAtLeast90Percent) {
  QuestionMapper m(cat());
  int n = 0;
  const double acc = Accuracy(m, testing::SourcePath("tests/fixtures/mapping/test.jsonl"), &n);
  std::printf("mapping top-1 accuracy on test.jsonl: %.4f (%d items)\n", acc, n);
  EXPECT_GE(n, 300);
  EXPECT_GE(acc, 0.90);
}

}  // namespace
}  // namespace screener
