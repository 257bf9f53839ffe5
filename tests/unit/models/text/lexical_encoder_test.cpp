#include "models/text/lexical_encoder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "common/corpus.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string ShippedPath() { return testing::SourcePath("schema/lexical-categories.json"); }

const LexicalEncoder& Shipped() {
  static const std::unique_ptr<LexicalEncoder> enc = [] {
    auto r = LexicalEncoder::Load(ShippedPath());
    if (!r.ok()) {
      ADD_FAILURE() << r.status().ToString();
      std::abort();
    }
    return std::move(r).value();
  }();
  return *enc;
}

std::vector<float> Encode(const LexicalEncoder& enc, std::string_view text) {
  std::vector<float> v(enc.dim(), -1.0f);
  Status s = enc.Encode(text, v.data());
  EXPECT_TRUE(s.ok()) << s.ToString();
  return v;
}

// Value of dimension `name` of `text` under the shipped categories.
double Dim(std::string_view text, std::string_view name) {
  const auto& enc = Shipped();
  auto idx = enc.DimensionIndex(name);
  EXPECT_TRUE(idx.has_value()) << "no dimension " << name;
  if (!idx) return NAN;
  return Encode(enc, text)[*idx];
}

void ExpectAllFinite(const std::vector<float>& v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_TRUE(std::isfinite(v[i])) << "dimension " << Shipped().dimension_names()[i];
}

constexpr double kTol = 1e-5;

// --- Layout ------------------------------------------------------------------

TEST(LexicalEncoderLayout, DimensionCountAndNames) {
  const auto& enc = Shipped();
  EXPECT_EQ(enc.category_count(), 59u);
  EXPECT_EQ(enc.dim(), kLexicalMeasureCount + enc.category_count());
  EXPECT_EQ(enc.dim(), 70u);
  const auto names = enc.dimension_names();
  ASSERT_EQ(names.size(), enc.dim());
  EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
  const auto& measures = LexicalEncoder::MeasureNames();
  ASSERT_EQ(measures.size(), kLexicalMeasureCount);
  for (std::size_t i = 0; i < measures.size(); ++i) EXPECT_EQ(names[i], measures[i]);
  EXPECT_EQ(names[0], "log_tokens");
  EXPECT_EQ(names[kLexicalMeasureCount], "pronoun_i");  // first category of the file
  for (const char* n : {"ttr",
                        "mattr",
                        "brunet_w",
                        "honore_r",
                        "repeat_immediate",
                        "repeat_bigram",
                        "um_share",
                        "pronoun_we",
                        "pronoun_you",
                        "pronoun_shehe",
                        "pronoun_they",
                        "pronoun_impersonal",
                        "article",
                        "filler",
                        "filler_um",
                        "filler_uh",
                        "negation",
                        "quantifier",
                        "number",
                        "time",
                        "space",
                        "cogproc",
                        "certainty",
                        "tentative",
                        "indefinite",
                        "social",
                        "family",
                        "friend",
                        "posemo",
                        "negemo",
                        "anxiety",
                        "sadness",
                        "body",
                        "health",
                        "work",
                        "leisure",
                        "home",
                        "money",
                        "religion",
                        "death",
                        "focus_past",
                        "focus_present",
                        "focus_future",
                        "preposition",
                        "conjunction",
                        "auxverb",
                        "adverb",
                        "interrogative",
                        "swear",
                        "assent",
                        "nonfluency",
                        "selfcorrect",
                        "discrepancy",
                        "perception",
                        "motion",
                        "achievement"})
    EXPECT_TRUE(enc.DimensionIndex(n).has_value()) << n;
  EXPECT_FALSE(enc.DimensionIndex("no_such_dimension").has_value());
}

TEST(LexicalEncoderLayout, IdHashesTheFile) {
  const auto& enc = Shipped();
  EXPECT_THAT(enc.id(), StartsWith("lexical/v1/"));
  EXPECT_EQ(enc.id().size(), std::string("lexical/v1/").size() + 12);
  auto text = ReadFile(ShippedPath());
  ASSERT_TRUE(text.ok());
  auto again = LexicalEncoder::FromJson(*text, "copy");
  ASSERT_TRUE(again.ok()) << again.status().ToString();
  EXPECT_EQ((*again)->id(), enc.id());
}

// --- Known values ---------------------------------------------------------------

// "i think i know the the thing": N = 7, types {i, think, know, the, thing}
// (V = 5), words seen once {think, know, thing} (V1 = 3).
TEST(LexicalEncoderValues, HandComputedSentence) {
  const std::string t = "i think i know the the thing";
  const auto& enc = Shipped();
  const auto v = Encode(enc, t);
  auto at = [&](const char* n) { return v[*enc.DimensionIndex(n)]; };
  EXPECT_NEAR(at("log_tokens"), std::log1p(7.0), kTol);
  EXPECT_NEAR(at("mean_word_length"), 22.0 / 7.0, kTol);
  EXPECT_NEAR(at("long_word_rate"), 0.0, kTol);
  EXPECT_NEAR(at("dict_coverage"), 1.0, kTol);
  EXPECT_NEAR(at("ttr"), 5.0 / 7.0, kTol);
  EXPECT_NEAR(at("mattr"), 5.0 / 7.0, kTol);  // N <= window: equals TTR
  EXPECT_NEAR(at("brunet_w"), std::pow(7.0, std::pow(5.0, -0.165)), kTol);
  EXPECT_NEAR(at("honore_r"), 100.0 * std::log(7.0) / (1.0 - 3.0 / 5.0), 1e-3);
  EXPECT_NEAR(at("repeat_immediate"), 1.0 / 7.0, kTol);
  EXPECT_NEAR(at("repeat_bigram"), 0.0, kTol);
  EXPECT_NEAR(at("pronoun_i"), 2.0 / 7.0, kTol);
  EXPECT_NEAR(at("pronoun"), 2.0 / 7.0, kTol);
  EXPECT_NEAR(at("article"), 2.0 / 7.0, kTol);
  EXPECT_NEAR(at("insight"), 2.0 / 7.0, kTol);
  EXPECT_NEAR(at("cogproc"), 2.0 / 7.0, kTol);
  EXPECT_NEAR(at("indefinite"), 1.0 / 7.0, kTol);  // via "thing*"
  EXPECT_NEAR(at("function"), 4.0 / 7.0, kTol);    // i, i, the, the
  EXPECT_NEAR(at("social"), 0.0, kTol);
  EXPECT_NEAR(at("filler"), 0.0, kTol);
  EXPECT_NEAR(at("um_share"), 0.0, kTol);
}

TEST(LexicalEncoderValues, RepeatedBigramsAndHonoreWithoutHapax) {
  // 10 tokens, 9 bigrams of which 5 distinct -> 4 repeats; V = 5, V1 = 0.
  const std::string t = "i went to the store i went to the store";
  EXPECT_NEAR(Dim(t, "repeat_bigram"), 4.0 / 9.0, kTol);
  EXPECT_NEAR(Dim(t, "repeat_immediate"), 0.0, kTol);
  EXPECT_NEAR(Dim(t, "ttr"), 0.5, kTol);
  EXPECT_NEAR(Dim(t, "mattr"), 0.5, kTol);
  EXPECT_NEAR(Dim(t, "honore_r"), 100.0 * std::log(10.0), 1e-3);
}

TEST(LexicalEncoderValues, HonoreWhenEveryWordOccursOnce) {
  // V1 == V = 3: V1 - 1 = 2 is used, R = 100 ln 3 / (1 - 2/3).
  EXPECT_NEAR(Dim("apples grow slowly", "honore_r"), 300.0 * std::log(3.0), 1e-3);
  EXPECT_NEAR(Dim("hello", "honore_r"), 0.0, kTol);  // ln 1 = 0
  EXPECT_NEAR(Dim("hello", "brunet_w"), 1.0, kTol);
}

TEST(LexicalEncoderValues, MattrUsesSlidingWindows) {
  // 12 tokens; each 10-token window has 3 types -> 0.3; TTR = 3/12.
  const std::string t = "the cat the dog the cat the dog the cat the dog";
  EXPECT_NEAR(Dim(t, "mattr"), 0.3, kTol);
  EXPECT_NEAR(Dim(t, "ttr"), 0.25, kTol);
  EXPECT_NEAR(Dim(t, "repeat_bigram"), 7.0 / 11.0, kTol);
  // Windows over 12 distinct-then-repeating tokens: every window has 10 types.
  EXPECT_NEAR(Dim("one two three four five six seven eight nine ten one two", "mattr"), 1.0, kTol);
}

TEST(LexicalEncoderValues, FillersKeepUmAndUhApart) {
  const std::string t = "um well uh uh um ummm";
  EXPECT_NEAR(Dim(t, "filler"), 5.0 / 6.0, kTol);
  EXPECT_NEAR(Dim(t, "filler_um"), 3.0 / 6.0, kTol);  // um, um, ummm (umm*)
  EXPECT_NEAR(Dim(t, "filler_uh"), 2.0 / 6.0, kTol);
  EXPECT_NEAR(Dim(t, "um_share"), 3.0 / 5.0, kTol);
  EXPECT_NEAR(Dim(t, "repeat_immediate"), 1.0 / 6.0, kTol);  // uh uh
  EXPECT_NEAR(Dim("uh uh", "um_share"), 0.0, kTol);
  EXPECT_NEAR(Dim("um", "um_share"), 1.0, kTol);
}

TEST(LexicalEncoderValues, LengthsCountCodePoints) {
  EXPECT_NEAR(Dim("café", "mean_word_length"), 4.0, kTol);
  EXPECT_NEAR(Dim("wonderful day", "long_word_rate"), 0.5, kTol);  // 9 > 6, 3 <= 6
  EXPECT_NEAR(Dim("Well, I-I don't KNOW.", "log_tokens"), std::log1p(5.0), kTol);
}

// --- Matching -------------------------------------------------------------------

TEST(LexicalEncoderMatching, WildcardsSuffixesDigitsAndExceptions) {
  const std::string t = "remembered remembering forgetful";
  EXPECT_NEAR(Dim(t, "memory"), 1.0, kTol);          // remember*, forget*
  EXPECT_NEAR(Dim(t, "cogproc"), 1.0, kTol);         // includes memory
  EXPECT_NEAR(Dim(t, "focus_past"), 1.0 / 3, kTol);  // -ed rule
  EXPECT_NEAR(Dim("thingy", "indefinite"), 1.0, kTol);
  EXPECT_NEAR(Dim("remember", "memory"), 1.0, kTol);  // a prefix matches itself
  // Exceptions win over the rules of their category only.
  EXPECT_NEAR(Dim("memorial", "memory"), 0.0, kTol);
  EXPECT_NEAR(Dim("memorial", "death"), 1.0, kTol);
  EXPECT_NEAR(Dim("hundred", "focus_past"), 0.0, kTol);
  EXPECT_NEAR(Dim("hundred", "number"), 1.0, kTol);
  EXPECT_NEAR(Dim("need", "focus_past"), 0.0, kTol);
  EXPECT_NEAR(Dim("walked", "focus_past"), 1.0, kTol);
  EXPECT_NEAR(Dim("walked", "motion"), 1.0, kTol);
  EXPECT_NEAR(Dim("bed", "focus_past"), 0.0, kTol);  // stem shorter than min_stem
  EXPECT_NEAR(Dim("slowly", "adverb"), 1.0, kTol);
  EXPECT_NEAR(Dim("family", "adverb"), 0.0, kTol);
  EXPECT_NEAR(Dim("in 1962 and 3rd", "number"), 2.0 / 4, kTol);
  EXPECT_NEAR(Dim("easter", "space"), 0.0, kTol);
  EXPECT_NEAR(Dim("eastern", "space"), 1.0, kTol);
  EXPECT_NEAR(Dim("zzyzx", "dict_coverage"), 0.0, kTol);
}

TEST(LexicalEncoderMatching, MultiWordEntriesConsumeTheirTokens) {
  const std::string t = "you know i mean it";
  EXPECT_NEAR(Dim(t, "nonfluency"), 2.0 / 5, kTol);
  EXPECT_NEAR(Dim(t, "selfcorrect"), 1.0 / 5, kTol);  // "i mean" is in both
  EXPECT_NEAR(Dim(t, "pronoun_you"), 0.0, kTol);
  EXPECT_NEAR(Dim(t, "pronoun_i"), 0.0, kTol);
  EXPECT_NEAR(Dim(t, "insight"), 0.0, kTol);
  EXPECT_NEAR(Dim(t, "pronoun_impersonal"), 1.0 / 5, kTol);
  EXPECT_NEAR(Dim(t, "dict_coverage"), 1.0, kTol);
  // A phrase cut off at the end of the text does not match.
  EXPECT_NEAR(Dim("well you", "pronoun_you"), 0.5, kTol);
  // "uh huh" is assent, not a filler.
  EXPECT_NEAR(Dim("uh huh", "assent"), 0.5, kTol);
  EXPECT_NEAR(Dim("uh huh", "filler_uh"), 0.0, kTol);
  // Longest match first: "what i mean is" (selfcorrect) beats "i mean".
  const std::string u = "what i mean is that";
  EXPECT_NEAR(Dim(u, "selfcorrect"), 1.0 / 5, kTol);
  EXPECT_NEAR(Dim(u, "nonfluency"), 0.0, kTol);
  EXPECT_NEAR(Dim(u, "interrogative"), 0.0, kTol);
  EXPECT_NEAR(Dim(u, "pronoun_impersonal"), 1.0 / 5, kTol);
}

TEST(LexicalEncoderMatching, IncludedCategoriesCountEachTokenOnce) {
  const std::string t = "i we you he they it";
  EXPECT_NEAR(Dim(t, "pronoun"), 1.0, kTol);
  EXPECT_NEAR(Dim(t, "social"), 4.0 / 6, kTol);  // not i, not it
  EXPECT_NEAR(Dim(t, "function"), 1.0, kTol);
  // "worried" is anxiety (and -ed past); negemo and affect include it once.
  EXPECT_NEAR(Dim("worried", "negemo"), 1.0, kTol);
  EXPECT_NEAR(Dim("worried", "affect"), 1.0, kTol);
  // A rule-matched word reaching a union by two paths counts once.
  EXPECT_NEAR(Dim("sorrowful", "affect"), 1.0, kTol);
}

// --- Edge inputs ----------------------------------------------------------------

TEST(LexicalEncoderEdges, EmptyTextIsAllZeros) {
  for (const char* t : {"", "   ", "... ,!? --", "'''"}) {
    const auto v = Encode(Shipped(), t);
    for (float x : v) EXPECT_EQ(x, 0.0f) << "text '" << t << "'";
  }
}

TEST(LexicalEncoderEdges, LargeInputsStayFinite) {
  std::string varied;
  for (int i = 0; varied.size() < std::size_t{100} * 1024; ++i)
    varied += "well i think um the thing " + std::to_string(i) + " was remembered, uh, there ";
  ExpectAllFinite(Encode(Shipped(), varied));
  ExpectAllFinite(Encode(Shipped(), std::string(std::size_t{100} * 1024, 'a')));  // one huge token
  std::string same;
  while (same.size() < std::size_t{100} * 1024) same += "the ";
  const auto v = Encode(Shipped(), same);
  ExpectAllFinite(v);
  EXPECT_NEAR(v[*Shipped().DimensionIndex("article")], 1.0, kTol);
  // Small text after a large one (scratch buffers are reused).
  EXPECT_NEAR(Dim("i think i know the the thing", "pronoun_i"), 2.0 / 7.0, kTol);
}

TEST(LexicalEncoderEdges, NonAsciiTextIsFinite) {
  ExpectAllFinite(Encode(Shipped(), "café naïve 日本語のテキスト 😀😀 señor Straße — ok’ done"));
  ExpectAllFinite(Encode(Shipped(), "\xF0\x9F\x98\x80"));
  EXPECT_NEAR(Dim("don’t", "negation"), 1.0, kTol);  // U+2019 folds to '
}

TEST(LexicalEncoderEdges, InvalidUtf8IsAnError) {
  const auto& enc = Shipped();
  std::vector<float> v(enc.dim(), 7.0f);
  Status s = enc.Encode("hello \xFF\xFE world", v.data());
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("UTF-8"));
  EXPECT_THAT(s.message(), HasSubstr("byte 6"));
  for (float x : v) EXPECT_EQ(x, 0.0f);
  std::vector<float> batch;
  EXPECT_FALSE(enc.EncodeBatch({"fine", "\xC3"}, &batch).ok());
}

TEST(LexicalEncoderEdges, BatchMatchesSingleAndThreadsAgree) {
  const auto& enc = Shipped();
  const std::vector<std::string_view> texts = {"i think i know the the thing", "",
                                               "you know i mean it", "um uh well"};
  std::vector<float> batch;
  ASSERT_TRUE(enc.EncodeBatch(texts, &batch).ok());
  ASSERT_EQ(batch.size(), texts.size() * enc.dim());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    const auto v = Encode(enc, texts[i]);
    for (std::size_t d = 0; d < enc.dim(); ++d) EXPECT_EQ(batch[i * enc.dim() + d], v[d]);
  }
  std::vector<std::vector<float>> results(4);
  std::vector<std::thread> threads;
  threads.reserve(results.size());
  for (std::vector<float>& result : results)
    threads.emplace_back([&] {
      std::vector<float> v(enc.dim());
      for (int rep = 0; rep < 200; ++rep)
        if (!enc.Encode(texts[rep % texts.size()], v.data()).ok()) return;
      result = v;  // last text: rep 199 -> texts[3]
    });
  for (auto& th : threads) th.join();
  const auto expected = Encode(enc, texts[3]);
  for (const auto& r : results) EXPECT_EQ(r, expected);
}

// --- The data file --------------------------------------------------------------

class LexicalEncoderFile : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string tmpl =
        (std::filesystem::temp_directory_path() / "lexical-encoder-test-XXXXXX").string();
    ASSERT_NE(mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string Write(const std::string& name, const std::string& text) {
    std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  std::string dir_;
};

TEST_F(LexicalEncoderFile, IdChangesWhenTheFileChanges) {
  auto text = ReadFile(ShippedPath());
  ASSERT_TRUE(text.ok());
  std::string edited = *text;
  const std::string needle = "\"i\", \"me\",";
  const auto pos = edited.find(needle);
  ASSERT_NE(pos, std::string::npos);
  edited.replace(pos, needle.size(), "\"i\", \"me\", \"meself\",");
  auto a = LexicalEncoder::Load(Write("same.json", *text));
  auto b = LexicalEncoder::Load(Write("edited.json", edited));
  ASSERT_TRUE(a.ok()) << a.status().ToString();
  ASSERT_TRUE(b.ok()) << b.status().ToString();
  EXPECT_EQ((*a)->id(), Shipped().id());
  EXPECT_NE((*b)->id(), Shipped().id());
  std::vector<float> v((*b)->dim());
  ASSERT_TRUE((*b)->Encode("meself", v.data()).ok());
  EXPECT_EQ(v[*(*b)->DimensionIndex("pronoun_i")], 1.0f);
}

TEST_F(LexicalEncoderFile, LoadErrorsNameTheFile) {
  auto missing = LexicalEncoder::Load(dir_ + "/nope.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("nope.json"));
  const std::string bad = Write("bad.json", "{\"format\": ");
  auto r = LexicalEncoder::Load(bad);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), StartsWith(bad + ": not valid JSON"));
}

TEST_F(LexicalEncoderFile, DefaultPathFollowsTheEnvironment) {
  const char* old = std::getenv("SCREENER_SCHEMA_DIR");
  const std::string saved = old ? old : "";
  unsetenv("SCREENER_SCHEMA_DIR");
  const std::string def = LexicalEncoder::DefaultCategoriesPath();
  EXPECT_EQ(std::filesystem::path(def).filename(), "lexical-categories.json");
  EXPECT_TRUE(std::filesystem::equivalent(def, ShippedPath())) << def;
  setenv("SCREENER_SCHEMA_DIR", dir_.c_str(), 1);
  EXPECT_EQ(LexicalEncoder::DefaultCategoriesPath(), dir_ + "/lexical-categories.json");
  if (old)
    setenv("SCREENER_SCHEMA_DIR", saved.c_str(), 1);
  else
    unsetenv("SCREENER_SCHEMA_DIR");
}

// A valid file: the two required categories plus `extra` (a JSON fragment of
// further categories, or "").
std::string Doc(const std::string& extra) {
  std::string cats =
      R"({"name": "filler_um", "description": "d", "source": "s", "words": ["um"]},
         {"name": "filler_uh", "description": "d", "source": "s", "words": ["uh"]})";
  if (!extra.empty()) cats += ", " + extra;
  return R"({"format": "screener-lexical-categories", "version": 1, "categories": [)" + cats + "]}";
}

std::string Cat(const std::string& name, const std::string& fields) {
  return R"({"name": ")" + name + R"(", "description": "d", "source": "s", )" + fields + "}";
}

struct BadCase {
  const char* what;
  std::string json;
  const char* message;  // expected substring
};

TEST(LexicalEncoderFileErrors, EveryErrorIsReportedWithItsCategory) {
  ASSERT_TRUE(LexicalEncoder::FromJson(Doc(""), "t.json").ok());
  const std::vector<BadCase> cases = {
      {"bad json", "{", "t.json: not valid JSON"},
      {"not an object", "[1, 2]", "top level must be an object"},
      {"format", R"({"format": "x", "version": 1, "categories": []})", "\"format\" must be"},
      {"version type", R"({"format": "screener-lexical-categories", "version": "1"})",
       "\"version\" must be an integer"},
      {"version", R"({"format": "screener-lexical-categories", "version": 2, "categories": []})",
       "unsupported version 2"},
      {"unknown top field",
       R"({"format": "screener-lexical-categories", "version": 1, "categories": [], "x": 1})",
       "unknown field \"x\""},
      {"no categories",
       R"({"format": "screener-lexical-categories", "version": 1, "categories": []})",
       "\"categories\" must be a non-empty array"},
      {"category not object", Doc("3"), "category 2: must be an object"},
      {"no name", Doc(R"({"words": ["a"]})"), "category 2: needs a string \"name\""},
      {"bad name", Doc(Cat("Pronoun", R"("words": ["he"])")), "name must match"},
      {"reserved name", Doc(Cat("ttr", R"("words": ["he"])")),
       "category 2 'ttr': name is reserved"},
      {"duplicate category", Doc(Cat("filler_um", R"("words": ["umm"])")),
       "category 2 'filler_um': duplicate category name"},
      {"unknown field", Doc(Cat("x", R"("words": ["he"], "wordz": [])")),
       "category 2 'x': unknown field \"wordz\""},
      {"no description", Doc(R"({"name": "x", "source": "s", "words": ["he"]})"),
       "category 2 'x': needs a non-empty string \"description\""},
      {"no source", Doc(R"({"name": "x", "description": "d", "words": ["he"]})"),
       "needs a non-empty string \"source\""},
      {"no words", Doc(Cat("x", R"("digits": true)")), "category 2 'x': needs a \"words\" array"},
      {"words not strings", Doc(Cat("x", R"("words": [1])")),
       "\"words\" must be an array of strings"},
      {"empty list", Doc(Cat("x", R"("words": [])")), "category 2 'x': empty word list"},
      {"empty entry", Doc(Cat("x", R"("words": [""])")), "empty entry"},
      {"duplicate entry", Doc(Cat("x", R"("words": ["he", "he"])")),
       "category 2 'x': duplicate entry 'he'"},
      {"lone star", Doc(Cat("x", R"("words": ["*"])")), "bad wildcard '*'"},
      {"inner star", Doc(Cat("x", R"("words": ["re*member"])")),
       "bad wildcard 're*member': '*' is allowed only once, at the end"},
      {"leading star", Doc(Cat("x", R"("words": ["*ing"])")), "bad wildcard '*ing'"},
      {"double star", Doc(Cat("x", R"("words": ["remember**"])")), "bad wildcard 'remember**'"},
      {"short prefix", Doc(Cat("x", R"("words": ["r*"])")),
       "bad wildcard 'r*': the prefix needs at least 2 characters"},
      {"phrase star", Doc(Cat("x", R"("words": ["you kn*"])")),
       "bad wildcard 'you kn*': not allowed in a multi-word entry"},
      {"upper-case prefix", Doc(Cat("x", R"("words": ["Remember*"])")), "bad wildcard 'Remember*'"},
      {"upper case", Doc(Cat("x", R"("words": ["Hello"])")),
       "entry 'Hello' is not in tokenizer form"},
      {"punctuation", Doc(Cat("x", R"("words": ["hi!"])")), "entry 'hi!' is not in tokenizer form"},
      {"double space", Doc(Cat("x", R"("words": ["you  know"])")), "not in tokenizer form"},
      {"unknown include", Doc(Cat("x", R"("words": [], "includes": ["nope"])")),
       "category 2 'x': includes 'nope', which is not a category defined earlier"},
      {"later include",
       Doc(Cat("x", R"("words": [], "includes": ["y"])") + ", " + Cat("y", R"("words": ["a"])")),
       "includes 'y', which is not a category defined earlier"},
      {"self include", Doc(Cat("x", R"("words": ["a"], "includes": ["x"])")), "includes 'x'"},
      {"include twice", Doc(Cat("x", R"("words": [], "includes": ["filler_um", "filler_um"])")),
       "includes 'filler_um' twice"},
      {"bad suffix", Doc(Cat("x", R"("words": ["a"], "suffixes": ["*ed"])")), "bad suffix '*ed'"},
      {"bad min_stem", Doc(Cat("x", R"("words": ["a"], "suffixes": ["ed"], "min_stem": 0)")),
       "\"min_stem\" must be an integer"},
      {"bad digits", Doc(Cat("x", R"("words": ["a"], "digits": "yes")")),
       "\"digits\" must be true or false"},
      {"wildcard except", Doc(Cat("x", R"("words": ["re*"], "except": ["rem*"])")),
       "bad \"except\" entry 'rem*'"},
      {"phrase except", Doc(Cat("x", R"("words": ["re*"], "except": ["re do"])")),
       "bad \"except\" entry 're do'"},
      {"listed and excepted", Doc(Cat("x", R"("words": ["red"], "except": ["red"])")),
       "category 2 'x': 'red' is both in \"words\" and in \"except\""},
      {"duplicate except", Doc(Cat("x", R"("words": ["re*"], "except": ["red", "red"])")),
       "duplicate \"except\" entry 'red'"},
      {"missing filler_um",
       R"({"format": "screener-lexical-categories", "version": 1, "categories": [)" +
           Cat("filler_uh", R"("words": ["uh"])") + "]}",
       "missing category 'filler_um'"},
  };
  for (const auto& c : cases) {
    auto r = LexicalEncoder::FromJson(c.json, "t.json");
    ASSERT_FALSE(r.ok()) << c.what;
    EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument) << c.what;
    EXPECT_THAT(r.status().message(), StartsWith("t.json: ")) << c.what;
    EXPECT_THAT(r.status().message(), HasSubstr(c.message)) << c.what;
  }
}

TEST(LexicalEncoderFileErrors, MinimalFileWorks) {
  // Includes of includes, prefix chains, suffix rules and digits together.
  const std::string doc =
      Doc(Cat("a", R"("words": ["re*", "rem*", "go on"], "except": ["red"])") + ", " +
          Cat("b", R"("words": ["remember*"], "suffixes": ["ed"], "min_stem": 3)") + ", " +
          Cat("ab", R"("words": [], "includes": ["a", "b"])") + ", " +
          Cat("top", R"("words": ["zz"], "includes": ["ab", "filler_um"], "digits": true)"));
  auto r = LexicalEncoder::FromJson(doc, "t.json");
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  const auto& enc = **r;
  EXPECT_EQ(enc.dim(), kLexicalMeasureCount + 6);
  auto get = [&](std::string_view text, const char* name) {
    std::vector<float> v(enc.dim());
    EXPECT_TRUE(enc.Encode(text, v.data()).ok());
    return v[*enc.DimensionIndex(name)];
  };
  EXPECT_EQ(get("rememberable", "a"), 1.0f);   // via re* and rem*, counted once
  EXPECT_EQ(get("rememberable", "b"), 1.0f);   // remember*
  EXPECT_EQ(get("rememberable", "ab"), 1.0f);  // once, not twice
  EXPECT_EQ(get("rememberable", "top"), 1.0f);
  EXPECT_EQ(get("red", "a"), 0.0f);   // excepted from a ...
  EXPECT_EQ(get("red", "b"), 0.0f);   // ... stem too short for b
  EXPECT_EQ(get("reed", "b"), 0.0f);  // stem "re" < 3
  EXPECT_EQ(get("hunted", "b"), 1.0f);
  EXPECT_EQ(get("hunted", "top"), 1.0f);
  EXPECT_EQ(get("42", "top"), 1.0f);
  EXPECT_EQ(get("um", "top"), 1.0f);
  EXPECT_EQ(get("go on", "a"), 0.5f);  // one phrase over two tokens
  EXPECT_EQ(get("go", "a"), 0.0f);
  EXPECT_EQ(get("um um uh x", "um_share"), 2.0f / 3.0f);
}

}  // namespace
}  // namespace screener
