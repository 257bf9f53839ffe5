#include "models/text/counts_encoder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "common/corpus.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

const std::vector<std::string> kTraining = {"the cat sat", "The cat ran.", "a dog ran"};

std::unique_ptr<CountsEncoder> FitOrDie(const std::vector<std::string>& texts,
                                        CountsOptions o = {}) {
  auto r = CountsEncoder::Fit(texts, o);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? std::move(r).value() : nullptr;
}

std::vector<float> EncodeOrDie(const Encoder& e, std::string_view text) {
  std::vector<float> v(e.dim(), -1.0f);
  Status s = e.Encode(text, v.data());
  EXPECT_TRUE(s.ok()) << s.ToString();
  return v;
}

TEST(CountsEncoderFit, VocabularyIsWordsReachingMinDfSorted) {
  // Document frequencies: the 2, cat 2, ran 2, sat 1, a 1, dog 1.
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  EXPECT_THAT(enc->words(), ElementsAre("cat", "ran", "the"));
  EXPECT_EQ(enc->dim(), 3u);
  EXPECT_THAT(enc->dimension_names(), ElementsAre("w:cat", "w:ran", "w:the"));
}

TEST(CountsEncoderEncode, HandComputedRelativeFrequencies) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  // Tokens: the, cat, the, dog (4; "dog" is out of vocabulary but counts).
  EXPECT_THAT(EncodeOrDie(*enc, "The cat, the DOG!"), ElementsAre(0.25f, 0.0f, 0.5f));
  // Tokens: ran, ran, ran, sat, sat (5).
  EXPECT_THAT(EncodeOrDie(*enc, "ran ran ran sat sat"), ElementsAre(0.0f, 0.6f, 0.0f));
  // Every token in the vocabulary: a full distribution summing to 1.
  auto v = EncodeOrDie(*enc, "cat ran the the");
  EXPECT_THAT(v, ElementsAre(0.25f, 0.25f, 0.5f));
  EXPECT_FLOAT_EQ(std::accumulate(v.begin(), v.end(), 0.0f), 1.0f);
}

TEST(CountsEncoderEncode, EmptyAndTokenlessTextAreZeros) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  EXPECT_THAT(EncodeOrDie(*enc, ""), ElementsAre(0.0f, 0.0f, 0.0f));
  EXPECT_THAT(EncodeOrDie(*enc, " ... ?! "), ElementsAre(0.0f, 0.0f, 0.0f));
}

TEST(CountsEncoderFit, WordOnlyInTestTextsIsNotADimension) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  const auto& w = enc->words();
  EXPECT_EQ(std::find(w.begin(), w.end(), "zebra"), w.end());
  EXPECT_THAT(EncodeOrDie(*enc, "zebra zebra zebra"), ElementsAre(0.0f, 0.0f, 0.0f));
}

TEST(CountsEncoderFit, MinDfControlsVocabulary) {
  CountsOptions o;
  o.min_df = 1;
  auto all = FitOrDie(kTraining, o);
  ASSERT_NE(all, nullptr);
  EXPECT_THAT(all->words(), ElementsAre("a", "cat", "dog", "ran", "sat", "the"));

  o.min_df = 3;
  auto none = CountsEncoder::Fit(kTraining, o);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(none.status().message(), HasSubstr("min_df=3"));
}

TEST(CountsEncoderFit, RepeatsWithinOneTextCountOnceForDocumentFrequency) {
  // "um" has df 1 < 2 however often it is said: empty vocabulary, an error.
  EXPECT_FALSE(CountsEncoder::Fit({"um um um um", "well"}).ok());
  auto ok = FitOrDie({"um um", "um well", "well"});
  ASSERT_NE(ok, nullptr);
  EXPECT_THAT(ok->words(), ElementsAre("um", "well"));
}

TEST(CountsEncoderFit, MaxVocabKeepsHighestDfThenAlphabetical) {
  // df: b 3, a 2, c 2, d 2, e 1.
  const std::vector<std::string> texts = {"a b c d e", "b a c d", "b"};
  CountsOptions o;
  o.max_vocab = 3;
  auto enc = FitOrDie(texts, o);
  ASSERT_NE(enc, nullptr);
  EXPECT_THAT(enc->words(), ElementsAre("a", "b", "c"));  // d loses the tie to a, c
}

TEST(CountsEncoderFit, OptionsOutOfRange) {
  for (CountsOptions o : {CountsOptions{0, 10}, CountsOptions{2, 0}, CountsOptions{-1, -1}}) {
    auto r = CountsEncoder::Fit(kTraining, o);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  }
}

TEST(CountsEncoderFit, DeterministicAndOrderIndependent) {
  auto a = FitOrDie(kTraining);
  std::vector<std::string> reversed(kTraining.rbegin(), kTraining.rend());
  auto b = FitOrDie(reversed);
  ASSERT_NE(a, nullptr);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(a->id(), b->id());
  EXPECT_EQ(a->words(), b->words());
}

TEST(CountsEncoderId, FormatAndSensitivity) {
  auto a = FitOrDie(kTraining);
  ASSERT_NE(a, nullptr);
  const std::string& id = a->id();
  ASSERT_EQ(id.size(), std::string("counts/v1/").size() + 12);
  EXPECT_EQ(id.substr(0, 10), "counts/v1/");
  EXPECT_EQ(id.find_first_not_of("0123456789abcdef", 10), std::string::npos);

  auto other_vocab = FitOrDie({"x y", "x y"});
  CountsOptions o;
  o.max_vocab = 1000;  // same vocabulary, other options
  auto other_opts = FitOrDie(kTraining, o);
  ASSERT_NE(other_vocab, nullptr);
  ASSERT_NE(other_opts, nullptr);
  EXPECT_EQ(other_opts->words(), a->words());
  EXPECT_NE(other_vocab->id(), id);
  EXPECT_NE(other_opts->id(), id);
}

TEST(CountsEncoderSaveLoad, RoundTripThroughFile) {
  testing::TempDir dir;
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  const std::string path = dir.File("vocab.json");
  ASSERT_TRUE(enc->Save(path).ok());
  auto loaded = CountsEncoder::Load(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ((*loaded)->id(), enc->id());
  EXPECT_EQ((*loaded)->words(), enc->words());
  EXPECT_EQ((*loaded)->options().min_df, 2);
  EXPECT_EQ((*loaded)->options().max_vocab, 2000);
  for (const char* t : {"the cat, the dog", "", "ran"})
    EXPECT_EQ(EncodeOrDie(**loaded, t), EncodeOrDie(*enc, t));
  // The document is what the header says.
  auto text = ReadFile(path);
  ASSERT_TRUE(text.ok());
  EXPECT_THAT(*text, HasSubstr("\"format\": \"screener-counts-vocabulary\""));
  EXPECT_THAT(*text, HasSubstr("\"version\": 1"));
}

TEST(CountsEncoderSaveLoad, NonAsciiWordsSurvive) {
  auto enc = FitOrDie({"café naïve", "café naïve x"});
  ASSERT_NE(enc, nullptr);
  EXPECT_THAT(enc->words(), ElementsAre("café", "naïve"));
  auto loaded = CountsEncoder::LoadFromString(enc->SaveToString());
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ((*loaded)->id(), enc->id());
}

TEST(CountsEncoderSaveLoad, RejectsBadDocuments) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  const std::string good = enc->SaveToString();
  auto expect_bad = [](const std::string& doc, const std::string& what) {
    auto r = CountsEncoder::LoadFromString(doc);
    ASSERT_FALSE(r.ok()) << doc;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(r.status().message(), HasSubstr(what)) << doc;
  };
  expect_bad("{", "malformed JSON");
  expect_bad("[]", "object");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string d = good;
    const auto p = d.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    if (p != std::string::npos) d.replace(p, from.size(), to);
    return d;
  };
  expect_bad(with("screener-counts-vocabulary", "something-else"), "format");
  expect_bad(with("\"version\": 1", "\"version\": 2"), "unsupported version");
  expect_bad(with("\"min_df\": 2", "\"min_df\": 0"), "min_df");
  expect_bad(with("\"cat\"", "\"zzz\""), "out of order");
  expect_bad(with("\"cat\"", "\"ran\""), "duplicated");
  expect_bad(with("\"cat\"", "\"Cat\""), "normalised token");
  expect_bad(with("\"cat\"", "\"two words\""), "normalised token");
  expect_bad(with("\"max_vocab\": 2000", "\"max_vocab\": 2"), "more than max_vocab");
}

TEST(CountsEncoderLoad, MissingFile) {
  auto r = CountsEncoder::Load("/nonexistent/vocab.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

TEST(CountsEncoderEncode, BadInput) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  std::vector<float> v(enc->dim());
  Status s = enc->Encode("the cat \xC3\x28", v.data());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("invalid UTF-8 at byte 8"));

  // 100 KB response: finite, a sub-distribution.
  std::string big;
  while (big.size() < std::size_t{100} * 1024) big += "the cat sat on the mat near a dog ";
  auto vb = EncodeOrDie(*enc, big);
  float sum = 0;
  for (float x : vb) {
    EXPECT_TRUE(std::isfinite(x));
    EXPECT_GE(x, 0.0f);
    sum += x;
  }
  EXPECT_LE(sum, 1.0f + 1e-5f);
  EXPECT_GT(sum, 0.0f);

  // Non-ASCII text and U+2019 apostrophes tokenise without error.
  auto vn = EncodeOrDie(*enc, "Ça va, the cat’s naïve — 日本語");
  for (float x : vn) EXPECT_TRUE(std::isfinite(x));
  EXPECT_GT(vn[2], 0.0f);  // "the"
}

TEST(CountsEncoderFit, InvalidUtf8TrainingTextNamesIndex) {
  auto r = CountsEncoder::Fit({"fine", "also fine", "bad \xFF"});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("training text 2"));
}

TEST(CountsEncoderEncode, BatchMatchesSingle) {
  auto enc = FitOrDie(kTraining);
  ASSERT_NE(enc, nullptr);
  std::vector<std::string_view> texts = {"the cat", "", "ran ran dog"};
  std::vector<float> batch;
  ASSERT_TRUE(enc->EncodeBatch(texts, &batch).ok());
  ASSERT_EQ(batch.size(), texts.size() * enc->dim());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    auto v = EncodeOrDie(*enc, texts[i]);
    EXPECT_TRUE(std::equal(v.begin(), v.end(), batch.begin() + i * enc->dim()));
  }
}

}  // namespace
}  // namespace screener
