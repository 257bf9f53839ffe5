// The writer's text is byte for byte nlohmann::ordered_json's dump() of the
// same document: every body of common/api/v1.h read back by nlohmann and
// written again by it comes out the same, over strings and numbers that
// exercise escaping and number formatting.
#include "common/api/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/api/v1.h"

namespace screener::api {
namespace {

using ordered = nlohmann::ordered_json;

std::string Redumped(const std::string& text) { return ordered::parse(text).dump(); }

const std::vector<std::string> kStrings = {"",
                                           "plain",
                                           "quote \" and backslash \\",
                                           "tab\tnew\nline\rcr",
                                           "\b\f",
                                           std::string("\x01\x1f\x7f", 3),
                                           "caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80",
                                           "/slash",
                                           std::string("nul\0in", 6)};
const std::vector<double> kDoubles = {0.0,       -0.0,
                                      1.0,       0.5,
                                      1.0 / 3.0, 1e-5,
                                      1e-4,      123456789012345678.0,
                                      1e300,     -2.5e-300,
                                      0.1 + 0.2, 100.0,
                                      0.761,     4.9406564584124654e-324};

TEST(JsonWriterTest, ScalarsAreWrittenAsNlohmannDumpsThem) {
  for (const std::string& s : kStrings) {
    EXPECT_EQ(JsonWriter().String(s).Take(), ordered(s).dump()) << s;
  }
  for (double d : kDoubles) {
    EXPECT_EQ(JsonWriter().Double(d).Take(), ordered(d).dump()) << d;
  }
  for (std::int64_t i :
       {std::int64_t{0}, std::int64_t{-7}, std::numeric_limits<std::int64_t>::max(),
        std::numeric_limits<std::int64_t>::min()}) {
    EXPECT_EQ(JsonWriter().Int(i).Take(), ordered(i).dump());
  }
  EXPECT_EQ(JsonWriter().Double(std::nan("")).Take(), "null");
  EXPECT_EQ(JsonWriter().Double(INFINITY).Take(), "null");
  EXPECT_EQ(JsonWriter().Bool(true).Take(), "true");
}

TEST(JsonWriterTest, NestingAndSeparators) {
  JsonWriter w;
  w.BeginObject().Key("a").BeginArray().Int(1).BeginObject().EndObject().BeginArray().EndArray();
  w.String("x").EndArray().Field("b", true).Key("c").BeginObject().Field("d", 2.5).EndObject();
  EXPECT_EQ(w.EndObject().Take(), R"({"a":[1,{},[],"x"],"b":true,"c":{"d":2.5}})");
}

TEST(JsonWriterTest, BytesThatAreNotUtf8AreReplacedAsNlohmannReplacesThem) {
  const std::string bad =
      "a\xff"
      "b\xc3";
  EXPECT_EQ(JsonWriter().String(bad).Take(),
            ordered(bad).dump(-1, ' ', false, ordered::error_handler_t::replace));
}

TEST(JsonWriterTest, EveryBodyIsWhatTheDocumentWouldDump) {
  int k = 0;
  auto str = [&] { return kStrings[static_cast<std::size_t>(k++) % kStrings.size()]; };
  auto num = [&] { return kDoubles[static_cast<std::size_t>(k++) % kDoubles.size()]; };
  for (int round = 0; round < 12; ++round) {
    NextQuestionBody next;
    next.done = round % 5 == 4;
    next.turn = round;
    next.question = {str(), str(), str()};
    next.policy = str();
    next.value_kind = str();
    for (int i = 0; i < round % 4; ++i) next.candidates.push_back({str(), num()});
    for (int i = 0; i < round % 3; ++i) next.masked_categories.push_back(str());
    PredictionBody pred;
    pred.turns = round;
    pred.label = round % 3 == 0 ? "" : "MCI";
    pred.p_mci = num();
    pred.p_nl = num();
    pred.p_mci_low = num();
    pred.p_mci_high = num();
    pred.early_stop = round % 2 == 1;
    SessionSummaryBody summary{str(),
                               str(),
                               str(),
                               round % 2 ? str() : "",
                               round,
                               "open",
                               str(),
                               1700000000000 + round,
                               static_cast<std::size_t>(round)};
    SessionDetailBody detail{summary, {}, std::nullopt, std::nullopt, round % 2 ? "" : str()};
    for (int i = 0; i < round % 3; ++i)
      detail.transcript.push_back({i + 1, str(), str(), str(), num(), i, str()});
    if (round % 2) detail.prediction = pred;
    if (round % 3) detail.next_question = next;
    SessionListBody list;
    for (int i = 0; i < round % 3; ++i)
      list.sessions.push_back({str(), str(), str(), "ended", i, str(), 17 + i});
    list.next = round % 2 ? str() : "";
    EpisodeBody episode{str(), str(), str(), {{1, str(), num(), 0, str()}}, pred, str()};
    for (const std::string& text :
         {ToJson(next), ToJson(pred), ToJson(SessionCreatedBody{summary, next}), ToJson(detail),
          ToJson(TurnResultBody{round, pred, next}), ToJson(SessionEndedBody{summary, pred}),
          ToJson(list), ToJson(QuestionListBody{{next.question, next.question}}),
          ToJson(HealthBody{}), ToJson(ReadyBody{str()}), ToJson(ParticipantDeletedBody{1, 2, 3}),
          ToJson(episode), ToJson(ProblemBody{str(), str(), 409, str()}),
          ToJson(TurnRequest{round, str(), str(), str(), str()})}) {
      EXPECT_EQ(text, Redumped(text));
    }
  }
}

}  // namespace
}  // namespace screener::api
