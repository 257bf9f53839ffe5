#include "common/corpus.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/catalogue.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(TranscriptLine, ParsesAllFields) {
  auto l = ParseTranscriptLine(
      R"({"participant":"P001","conversation":"P001-C1","turn":3,"speaker":"interviewer","text":"so what did you do?","question_id":"activity_check.yesterday"})");
  ASSERT_TRUE(l.ok()) << l.status().ToString();
  EXPECT_EQ(l->participant, "P001");
  EXPECT_EQ(l->conversation, "P001-C1");
  EXPECT_EQ(l->turn, 3);
  EXPECT_EQ(l->speaker, Speaker::kInterviewer);
  EXPECT_EQ(l->text, "so what did you do?");
  EXPECT_EQ(l->question_id, "activity_check.yesterday");
}

TEST(TranscriptLine, FormatRoundTripsEscapesAndUnicode) {
  TranscriptLine l{"P\"1", "C\\1", 7, Speaker::kParticipant, "line\nbreak\t tab \x01 café ☕", ""};
  const std::string text = FormatTranscriptLine(l);
  EXPECT_EQ(text.find('\n'), std::string::npos);
  auto back = ParseTranscriptLine(text);
  ASSERT_TRUE(back.ok()) << back.status().ToString();
  EXPECT_EQ(back->participant, l.participant);
  EXPECT_EQ(back->conversation, l.conversation);
  EXPECT_EQ(back->text, l.text);
  EXPECT_EQ(back->turn, 7);
  EXPECT_EQ(FormatTranscriptLine(*back), text);
}

TEST(TranscriptLine, FastAndExactReadersAgreeOnValidLines) {
  // Lines of the common shape take the fast path; escapes, spacing and key
  // order variants exercise both paths. All must read the same.
  const char* lines[] = {
      R"({"participant":"P1","conversation":"C1","turn":0,"speaker":"participant","text":""})",
      R"( { "text" : "so, um, what?" , "turn" : 12 , "speaker" : "interviewer" , "conversation" : "C1" , "participant" : "P1" } )",
      R"({"participant":"P1","conversation":"C1","turn":3,"speaker":"interviewer","text":"a \"quoted\" word\n","question_id":"goodbye"})",
      R"({"participant":"P1","conversation":"C1","turn":3,"speaker":"participant","text":"caf\u00e9 ☕"})",
  };
  for (const char* l : lines) {
    auto a = ParseTranscriptLine(l);
    ASSERT_TRUE(a.ok()) << l << ": " << a.status().ToString();
    auto b = ParseTranscriptLine(FormatTranscriptLine(*a));
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(FormatTranscriptLine(*a), FormatTranscriptLine(*b)) << l;
  }
  auto esc = ParseTranscriptLine(lines[2]);
  EXPECT_EQ(esc->text, "a \"quoted\" word\n");
  EXPECT_EQ(ParseTranscriptLine(lines[3])->text, "caf\xC3\xA9 \xE2\x98\x95");
  EXPECT_EQ(ParseTranscriptLine(lines[1])->turn, 12);
}

struct BadLine {
  const char* name;
  const char* line;
  const char* expected;
};
class TranscriptLineErrors : public ::testing::TestWithParam<BadLine> {};
TEST_P(TranscriptLineErrors, SaysWhatIsWrong) {
  auto l = ParseTranscriptLine(GetParam().line);
  ASSERT_FALSE(l.ok());
  EXPECT_EQ(l.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(l.status().message(), HasSubstr(GetParam().expected));
}
INSTANTIATE_TEST_SUITE_P(
    Cases, TranscriptLineErrors,
    ::testing::Values(
        BadLine{"malformed", R"({"participant":"P1",)", "malformed JSON"},
        BadLine{"not_object", R"(["a"])", "must be a JSON object"},
        BadLine{"unknown_speaker",
                R"({"participant":"P","conversation":"C","turn":1,"speaker":"doctor","text":"x"})",
                "unknown speaker \"doctor\""},
        BadLine{
            "unknown_field",
            R"({"participant":"P","conversation":"C","turn":1,"speaker":"interviewer","text":"x","mood":"ok"})",
            "unknown field \"mood\""},
        BadLine{
            "turn_string",
            R"({"participant":"P","conversation":"C","turn":"1","speaker":"interviewer","text":"x"})",
            "\"turn\" must be an integer"},
        BadLine{
            "turn_negative",
            R"({"participant":"P","conversation":"C","turn":-1,"speaker":"interviewer","text":"x"})",
            "\"turn\" must be >= 0"},
        BadLine{"missing_text",
                R"({"participant":"P","conversation":"C","turn":1,"speaker":"interviewer"})",
                "missing field \"text\""},
        BadLine{
            "text_number",
            R"({"participant":"P","conversation":"C","turn":1,"speaker":"interviewer","text":5})",
            "only \"turn\" may be a number"},
        BadLine{
            "id_on_participant",
            R"({"participant":"P","conversation":"C","turn":1,"speaker":"participant","text":"x","question_id":"goodbye"})",
            "only allowed on interviewer lines"},
        BadLine{
            "empty_participant",
            R"({"participant":"","conversation":"C","turn":1,"speaker":"participant","text":"x"})",
            "empty \"participant\""},
        BadLine{"nested", R"({"participant":{"a":1}})", "nested"},
        BadLine{
            "duplicate_key",
            R"({"participant":"P","participant":"Q","conversation":"C","turn":1,"speaker":"participant","text":"x"})",
            "duplicate field"},
        BadLine{
            "fraction_turn",
            R"({"participant":"P","conversation":"C","turn":1.5,"speaker":"participant","text":"x"})",
            "wrong type"},
        BadLine{
            "trailing_garbage",
            R"({"participant":"P","conversation":"C","turn":1,"speaker":"participant","text":"x"} x)",
            "malformed JSON"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Utf8, AcceptsValidAndFindsTheFirstBadByte) {
  EXPECT_TRUE(IsValidUtf8("plain ascii"));
  EXPECT_TRUE(IsValidUtf8("caf\xC3\xA9 \xE2\x98\x95 \xF0\x9F\x98\x80"));
  std::size_t bad = 0;
  EXPECT_FALSE(IsValidUtf8("ok \xFF then", &bad));
  EXPECT_EQ(bad, 3u);
  EXPECT_FALSE(IsValidUtf8("\xC0\xAF", &bad));      // overlong '/'
  EXPECT_FALSE(IsValidUtf8("\xED\xA0\x80", &bad));  // surrogate
  EXPECT_FALSE(IsValidUtf8("trunc \xE2\x98", &bad));
  EXPECT_EQ(bad, 6u);
}

TEST(Labels, ReadsAndFormats) {
  testing::TempDir dir;
  WriteText(dir.File("labels.csv"), "participant,label\r\nP2,NL\nP1,MCI\n\n");
  auto labels = ReadLabels(dir.File("labels.csv"));
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  EXPECT_EQ(labels->size(), 2u);
  EXPECT_EQ(labels->at("P1"), Label::kMCI);
  EXPECT_EQ(FormatLabels(*labels), "participant,label\nP1,MCI\nP2,NL\n");
}

TEST(Labels, ErrorsNameFileAndLine) {
  testing::TempDir dir;
  struct Case {
    std::string text, expected;
  } cases[] = {
      {"", "labels.csv: empty labels file"},
      {"id,diagnosis\nP1,MCI\n", "labels.csv:1: header must be"},
      {"participant,label\nP1,AD\n", "labels.csv:2: unknown label \"AD\""},
      {"participant,label\nP1,\n", "labels.csv:2: missing label for participant P1"},
      {"participant,label\nP1,MCI\nP1,NL\n", "labels.csv:3: duplicate participant P1"},
      {"participant,label\n", "no labels after the header"},
  };
  for (const auto& c : cases) {
    WriteText(dir.File("labels.csv"), c.text);
    auto labels = ReadLabels(dir.File("labels.csv"));
    ASSERT_FALSE(labels.ok()) << c.text;
    EXPECT_THAT(labels.status().message(), HasSubstr(c.expected));
  }
}

TEST(Labels, ParsesTextAsReadLabelsReadsTheFile) {
  std::vector<std::pair<std::size_t, std::string>> skipped;
  auto labels = ParseLabels("participant,label\nP1,MCI\nP1,NL\nP2,NL\n", "mem", &skipped);
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  EXPECT_EQ(labels->size(), 2u);
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_EQ(skipped[0].first, 3u);
  auto strict = ParseLabels("participant,label\nP1,AD\n", "mem");
  ASSERT_FALSE(strict.ok());
  EXPECT_THAT(strict.status().message(), HasSubstr("mem:2: unknown label"));
}

TEST(AtomicWrite, ReplacesWholeAndLeavesNoTemporaries) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir.File("a.txt"), "first").ok());
  ASSERT_TRUE(WriteFileAtomically(dir.File("a.txt"), "second").ok());
  EXPECT_EQ(*ReadFile(dir.File("a.txt")), "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(AtomicWrite, FailureLeavesEveryTargetUntouched) {
  testing::TempDir dir;
  ASSERT_TRUE(WriteFileAtomically(dir.File("keep.txt"), "original").ok());
  // The second target's directory does not exist: nothing may be replaced.
  Status s =
      WriteFilesAtomically({{dir.File("keep.txt"), "new"}, {dir.File("missing/other.txt"), "x"}});
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code(), StatusCode::kIOError);
  EXPECT_EQ(*ReadFile(dir.File("keep.txt")), "original");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);
}

TEST(LoadCorpus, PairsQuestionsWithResponses) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  const std::string greet = cat->question(0).id;
  testing::TempDir dir;
  WriteText(
      dir.File("transcripts.jsonl"),
      FormatTranscriptLine({"P1", "P1-C1", 1, Speaker::kInterviewer, "hi", greet}) + "\n" +
          FormatTranscriptLine({"P1", "P1-C1", 2, Speaker::kParticipant, "hello", ""}) + "\n" +
          FormatTranscriptLine({"P1", "P1-C1", 3, Speaker::kInterviewer, "bye", "goodbye"}) + "\n" +
          FormatTranscriptLine({"P2", "P2-C1", 1, Speaker::kInterviewer, "hi", greet}) + "\n");
  WriteText(dir.File("labels.csv"), "participant,label\nP1,MCI\n");
  auto corpus = LoadCorpus(dir.path(), *cat);
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  ASSERT_EQ(corpus->participants.size(), 2u);
  const auto& p1 = corpus->participants[0];
  EXPECT_EQ(p1.label, Label::kMCI);
  ASSERT_EQ(p1.conversations.size(), 1u);
  ASSERT_EQ(p1.conversations[0].turns.size(), 2u);
  EXPECT_EQ(p1.conversations[0].turns[0].response, "hello");
  EXPECT_TRUE(p1.conversations[0].turns[0].answered);
  EXPECT_FALSE(p1.conversations[0].turns[1].answered);
  EXPECT_EQ(p1.conversations[0].turns[1].question, cat->goodbye_index());
  EXPECT_FALSE(corpus->participants[1].label.has_value());
}

TEST(LoadCorpus, ReadsTheSourceTheImportRecorded) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  testing::TempDir dir;
  WriteText(
      dir.File("transcripts.jsonl"),
      FormatTranscriptLine({"P1", "P1-C1", 1, Speaker::kInterviewer, "hi", cat->question(0).id}) +
          "\n");
  EXPECT_EQ(LoadCorpus(dir.path(), *cat)->source, "unrecorded");  // no report
  WriteText(dir.File("import-report.json"), R"({"format":"screener-import-report"})");
  EXPECT_EQ(LoadCorpus(dir.path(), *cat)->source, "unrecorded");  // a report without it
  WriteText(dir.File("import-report.json"), R"({"source":"synthetic"})");
  EXPECT_EQ(LoadCorpus(dir.path(), *cat)->source, "synthetic");
  WriteText(dir.File("import-report.json"), R"({"source":"probably real"})");
  auto bad = LoadCorpus(dir.path(), *cat);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("import-report.json: \"source\" must be"));
  WriteText(dir.File("import-report.json"), "[1,2");
  EXPECT_FALSE(LoadCorpus(dir.path(), *cat).ok());
}

TEST(LoadCorpus, RefusesUnmappedInterviewerLines) {
  auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
  ASSERT_TRUE(cat.ok());
  testing::TempDir dir;
  WriteText(dir.File("transcripts.jsonl"),
            FormatTranscriptLine({"P1", "P1-C1", 1, Speaker::kInterviewer, "hi", ""}) + "\n");
  auto corpus = LoadCorpus(dir.path(), *cat);
  ASSERT_FALSE(corpus.ok());
  EXPECT_THAT(corpus.status().message(),
              HasSubstr("transcripts.jsonl:1: interviewer line without question_id"));
}

}  // namespace
}  // namespace screener
