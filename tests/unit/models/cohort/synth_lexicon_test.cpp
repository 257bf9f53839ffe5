#include "models/cohort/synth_lexicon.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/unit/test_paths.h"

namespace screener::synth {
namespace {

using ::testing::HasSubstr;
using Json = nlohmann::json;

Json ShippedLexicon() {
  std::ifstream in(testing::SourcePath("models/cohort/lexicon.json"));
  std::stringstream ss;
  ss << in.rdbuf();
  return Json::parse(ss.str());
}

// Parses `doc` after `edit` and returns the error message ("" when it parsed).
template <typename F>
std::string ErrorAfter(F edit) {
  Json doc = ShippedLexicon();
  edit(doc);
  auto lex = ParseLexicon(doc.dump(), "lex.json");
  if (lex.ok()) return "";
  EXPECT_EQ(lex.status().code(), StatusCode::kInvalidArgument);
  return lex.status().message();
}

TEST(SynthLexicon, EmbeddedLexiconIsTheShippedFile) {
  auto embedded = EmbeddedLexicon();
  ASSERT_TRUE(embedded.ok()) << embedded.status().ToString();
  auto shipped = ParseLexicon(ShippedLexicon().dump(), "lexicon.json");
  ASSERT_TRUE(shipped.ok()) << shipped.status().ToString();
  const Lexicon& e = **embedded;
  ASSERT_EQ(e.intents.size(), shipped->intents.size());
  EXPECT_GT(e.intents.size(), 100u);
  for (std::size_t i = 0; i < e.intents.size(); ++i) {
    EXPECT_EQ(e.intents[i].key, shipped->intents[i].key);
    EXPECT_EQ(e.intents[i].weight, shipped->intents[i].weight);
    EXPECT_EQ(e.intents[i].main, shipped->intents[i].main);
    EXPECT_EQ(e.intents[i].more, shipped->intents[i].more);
  }
  EXPECT_EQ(e.words.stores, shipped->words.stores);
  EXPECT_EQ(e.pictures.size(), shipped->pictures.size());
}

TEST(SynthLexicon, RejectsInvalidJsonNamingTheSource) {
  auto lex = ParseLexicon("{\"format\": ", "broken.json");
  ASSERT_FALSE(lex.ok());
  EXPECT_THAT(lex.status().message(), HasSubstr("broken.json: not valid JSON"));
}

TEST(SynthLexicon, RejectsWrongFormatAndVersion) {
  EXPECT_THAT(ErrorAfter([](Json& d) { d["format"] = "screener-questions"; }),
              HasSubstr("lex.json:format: expected \"screener-synth-lexicon\""));
  EXPECT_THAT(ErrorAfter([](Json& d) { d["version"] = 2; }),
              HasSubstr("lex.json:version: expected 1, got 2"));
}

TEST(SynthLexicon, ErrorsNameTheFieldAndTheProblem) {
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][3]["weight"] = "high"; }),
            "lex.json:intents[3].weight: expected a number in [0.0, 1.0], got \"high\"");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][0]["weight"] = 1.5; }),
            "lex.json:intents[0].weight: expected a number in [0.0, 1.0], got 1.5");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][2]["recall"] = 1; }),
            "lex.json:intents[2].recall: expected true or false, got 1");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][5]["main"] = Json::array(); }),
            "lex.json:intents[5].main: expected a non-empty list of strings, got []");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["words"]["stores"][1] = ""; }),
            "lex.json:words.stores[1]: expected a non-empty string, got \"\"");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["pictures"][0]["objects"][1].erase("use"); }),
            "lex.json:pictures[0].objects[1].use: missing field");
  EXPECT_THAT(ErrorAfter([](Json& d) { d["pictures"][1]["year_hi"] = 1700; }),
              HasSubstr("lex.json:pictures[1].year_hi: expected an integer in ["));
  EXPECT_EQ(ErrorAfter([](Json& d) { d["occupations"][4].erase("tasks"); }),
            "lex.json:occupations[4].tasks: missing field");
}

TEST(SynthLexicon, RejectsUnknownFields) {
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][1]["wieght"] = 0.5; }),
            "lex.json:intents[1].wieght: unknown field");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["words"]["colours"] = Json::array({"red"}); }),
            "lex.json:words.colours: unknown field");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["extra"] = 1; }), "lex.json:extra: unknown field");
}

TEST(SynthLexicon, RejectsTemplatesThatDoNotCompile) {
  EXPECT_THAT(ErrorAfter([](Json& d) { d["intents"][7]["more"][0] = "i went {to nowhere_fact}"; }),
              HasSubstr("lex.json:intents[7].more[0]: template does not compile: "));
  EXPECT_THAT(ErrorAfter([](Json& d) { d["clauses"]["drift"][2] = "[unclosed|alternative"; }),
              HasSubstr("lex.json:clauses.drift[2]: template does not compile: "));
}

TEST(SynthLexicon, RejectsDuplicateKeysAndDanglingLikes) {
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][4]["key"] = d["intents"][1]["key"]; }),
            "lex.json:intents[4].key: duplicate key \"greetings.nice_to_see_you\"");
  EXPECT_EQ(ErrorAfter([](Json& d) { d["intents"][0]["like"] = "category:nothing"; }),
            "lex.json:intents[0].like: names no intent: \"category:nothing\"");
}

}  // namespace
}  // namespace screener::synth
