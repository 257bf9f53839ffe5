#include "common/catalogue.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <set>

#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

TEST(CatalogueShipped, LoadsAndHasTheMethodsShape) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok()) << cat.status().ToString();
  EXPECT_EQ(cat->size(), 107u);
  std::set<Category> seen;
  for (const Question& q : cat->questions()) {
    seen.insert(q.category);
    EXPECT_GE(q.paraphrases.size(), 2u) << q.id;
  }
  EXPECT_EQ(seen.size(), kCategoryCount);
  EXPECT_EQ(cat->question(cat->goodbye_index()).category, Category::kGoodbye);
  EXPECT_EQ(cat->content_hash().size(), 64u);
}

TEST(CatalogueShipped, ContainsThePapersQuotedQuestions) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  std::set<std::string> texts;
  for (const Question& q : cat->questions()) texts.insert(q.text);
  for (const char* t :
       {"when did you start working?", "so how long did you go out for?",
        "how many people do you think can fit in this?", "what is your opinion on <social_topic>?"})
    EXPECT_TRUE(texts.count(t)) << t;
  for (const char* topic : {"occupational", "picture", "tech", "general"})
    EXPECT_TRUE(cat->UnspecifiedFor(topic).has_value()) << topic;
}

TEST(CategoryNames, RoundTrip) {
  for (std::size_t i = 0; i < kCategoryCount; ++i) {
    auto c = static_cast<Category>(i);
    EXPECT_EQ(ParseCategory(CategoryName(c)), c);
  }
  EXPECT_FALSE(ParseCategory("weather").has_value());
}

// A minimal valid catalogue with one tweak applied by each case.
std::string Catalogue(const std::string& questions) {
  return R"({"format":"screener-questions","version":1,
    "slots":[{"name":"hobby","description":"","values":["golf","knitting"]}],
    "questions":[)" +
         questions + "]}";
}
const char* kGoodbye =
    R"({"id":"goodbye","category":"goodbye","text":"bye","slots":[],"paraphrases":["see you","take care"]})";

struct BadCase {
  const char* name;
  std::string questions;
  const char* expected;
};

class CatalogueValidation : public ::testing::TestWithParam<BadCase> {};

TEST_P(CatalogueValidation, RejectsWithAMessageNamingTheEntry) {
  auto cat = QuestionCatalogue::FromJson(Catalogue(GetParam().questions), "test.json");
  ASSERT_FALSE(cat.ok());
  EXPECT_EQ(cat.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(cat.status().message(), HasSubstr("test.json"));
  EXPECT_THAT(cat.status().message(), HasSubstr(GetParam().expected));
}

const std::string kHobby =
    R"({"id":"hobbies.kind","category":"hobbies","text":"what type of <hobby> do you do?","slots":["hobby"],"paraphrases":["which <hobby> do you like?","tell me about <hobby>"]})";

INSTANTIATE_TEST_SUITE_P(
    Cases, CatalogueValidation,
    ::testing::Values(
        BadCase{"duplicate_id", kHobby + "," + kHobby + "," + kGoodbye,
                "(hobbies.kind): duplicate id"},
        BadCase{
            "unknown_category",
            R"({"id":"x.y","category":"weather","text":"t","slots":[],"paraphrases":["a","b"]},)" +
                std::string(kGoodbye),
            "(x.y): unknown category \"weather\""},
        BadCase{"no_goodbye", kHobby, "exactly one goodbye entry, found 0"},
        BadCase{
            "two_goodbyes",
            std::string(kGoodbye) + "," +
                R"({"id":"goodbye.two","category":"goodbye","text":"bye","slots":[],"paraphrases":["a","b"]})",
            "exactly one goodbye entry, found 2"},
        BadCase{
            "unbalanced_slot",
            R"({"id":"h.a","category":"hobbies","text":"do you <hobby often?","slots":["hobby"],"paraphrases":["a","b"]},)" +
                std::string(kGoodbye),
            "(h.a): text: '<' without closing '>'"},
        BadCase{
            "slot_list_mismatch",
            R"({"id":"h.a","category":"hobbies","text":"do you <hobby>?","slots":[],"paraphrases":["a <hobby>","b <hobby>"]},)" +
                std::string(kGoodbye),
            "(h.a): \"slots\" does not list"},
        BadCase{
            "undeclared_slot",
            R"({"id":"h.a","category":"hobbies","text":"do you <pet>?","slots":["pet"],"paraphrases":["a <pet>","b <pet>"]},)" +
                std::string(kGoodbye),
            "(h.a): slot <pet> is not declared"},
        BadCase{
            "paraphrase_slots",
            R"({"id":"h.a","category":"hobbies","text":"do you <hobby>?","slots":["hobby"],"paraphrases":["a <hobby>","b"]},)" +
                std::string(kGoodbye),
            "(h.a): paraphrases[1] uses other slots"},
        BadCase{"one_paraphrase",
                R"({"id":"h.a","category":"hobbies","text":"t","slots":[],"paraphrases":["a"]},)" +
                    std::string(kGoodbye),
                "(h.a): needs at least two paraphrases"},
        BadCase{
            "bad_id",
            R"({"id":"Hobbies.A","category":"hobbies","text":"t","slots":[],"paraphrases":["a","b"]},)" +
                std::string(kGoodbye),
            "(Hobbies.A): id must match"},
        BadCase{
            "unspecified_text",
            R"({"id":"u.x","category":"unspecified","topic":"pet","text":"<pet comment>","slots":[],"paraphrases":["a","b"]},)" +
                std::string(kGoodbye),
            "(u.x): text must be \"<unspecified pet comment>\""},
        BadCase{
            "unknown_field",
            R"({"id":"h.a","category":"hobbies","text":"t","slots":[],"paraphrases":["a","b"],"colour":1},)" +
                std::string(kGoodbye),
            "(h.a): unknown field \"colour\""}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(CatalogueValidation, AcceptsTheMinimalCatalogue) {
  auto cat = QuestionCatalogue::FromJson(Catalogue(kHobby + "," + kGoodbye), "test.json");
  ASSERT_TRUE(cat.ok()) << cat.status().ToString();
  EXPECT_EQ(cat->size(), 2u);
  EXPECT_EQ(cat->IndexOf("goodbye"), 1u);
  EXPECT_EQ(cat->question(0).slots, std::vector<std::string>{"hobby"});
}

// A field of the wrong type is an error naming it, not an exception
// (tests/fuzz/catalogue_fuzzer.cpp found "format": 1 aborting the loader).
TEST(CatalogueValidation, RejectsFieldsOfTheWrongType) {
  auto format = QuestionCatalogue::FromJson(R"({"format": 1, "version": 1})", "f.json");
  EXPECT_EQ(format.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(format.status().message().find("\"format\""), std::string::npos);
  std::string doc = Catalogue(kHobby + "," + kGoodbye);
  doc.replace(doc.find(R"("description":"")"), 16, R"("description":3)");
  auto slot = QuestionCatalogue::FromJson(doc, "s.json");
  EXPECT_EQ(slot.status().code(), StatusCode::kInvalidArgument) << doc;
  EXPECT_NE(slot.status().message().find("description"), std::string::npos);
}

TEST(CatalogueValidation, RejectsMalformedJson) {
  auto cat = QuestionCatalogue::FromJson("{\"format\": ", "broken.json");
  ASSERT_FALSE(cat.ok());
  EXPECT_THAT(cat.status().message(), HasSubstr("broken.json: not valid JSON"));
}

// Found by tests/fuzz/catalogue_fuzzer.cpp: nlohmann-json throws out_of_range,
// not parse_error, for a number beyond double; it escaped as an exception.
TEST(CatalogueValidation, RejectsAnOutOfRangeNumberAsInvalidJson) {
  auto cat = QuestionCatalogue::FromJson("{\"format\": \"screener-questions\", \"version\": 1e400}",
                                         "huge.json");
  ASSERT_FALSE(cat.ok());
  EXPECT_EQ(cat.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(cat.status().message(), HasSubstr("huge.json: not valid JSON"));
}

TEST(CatalogueLoad, MissingFileIsNotFound) {
  auto cat = QuestionCatalogue::Load("/nonexistent/questions.json");
  ASSERT_FALSE(cat.ok());
  EXPECT_EQ(cat.status().code(), StatusCode::kNotFound);
}

}  // namespace
}  // namespace screener
