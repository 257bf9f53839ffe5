#include "common/importer.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/corpus.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

void WriteInputFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string Line(const std::string& p, const std::string& c, int turn, const std::string& speaker,
                 const std::string& text) {
  return R"({"participant":")" + p + R"(","conversation":")" + c + R"(","turn":)" +
         std::to_string(turn) + R"(,"speaker":")" + speaker + R"(","text":")" + text + "\"}\n";
}

class ImporterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto cat = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    ASSERT_TRUE(cat.ok()) << cat.status().ToString();
    cat_.emplace(std::move(cat).value());
    good_ = Line("P1", "P1-C1", 1, "interviewer", "hi there, how are you doing today?") +
            Line("P1", "P1-C1", 2, "participant", "oh i'm fine") +
            Line("P1", "P1-C1", 3, "participant", "thank you") +
            Line("P1", "P1-C1", 4, "interviewer", "so what did you do yesterday?") +
            Line("P1", "P1-C1", 5, "participant", "i went to the store, uh, with my daughter") +
            Line("P2", "P2-C1", 1, "interviewer", "when did you start working?") +
            Line("P2", "P2-C1", 2, "participant", "in nineteen fifty two");
    WriteInputFile(dir_.File("in.jsonl"), good_);
    WriteInputFile(dir_.File("labels.csv"), "participant,label\nP1,MCI\nP2,NL\n");
  }

  ImportOptions Options(const std::string& input) {
    ImportOptions o;
    o.inputs = {dir_.File(input)};
    o.labels_path = dir_.File("labels.csv");
    return o;
  }
  std::string Out() const { return dir_.File("out"); }
  bool OutputExists() const { return fs::exists(Out() + "/transcripts.jsonl"); }

  testing::TempDir dir_;
  std::optional<QuestionCatalogue> cat_;
  std::string good_;
};

TEST_F(ImporterTest, JsonlMergesPairsAndMapsEveryInterviewerLine) {
  auto report = ImportCorpus(*cat_, Options("in.jsonl"), Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->participants, 2);
  EXPECT_EQ(report->conversations, 2);
  EXPECT_EQ(report->turns, 3);
  EXPECT_EQ(report->answered_turns, 3);
  EXPECT_EQ(report->merged, 1);
  auto corpus = LoadCorpus(Out(), *cat_);
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  const auto& c1 = corpus->participants[0].conversations[0];
  ASSERT_EQ(c1.turns.size(), 2u);
  EXPECT_EQ(c1.turns[0].response, "oh i'm fine thank you");
  EXPECT_EQ(cat_->question(c1.turns[0].question).category, Category::kGreetings);
  EXPECT_EQ(cat_->question(c1.turns[1].question).category, Category::kActivityCheck);
  EXPECT_EQ(cat_->question(corpus->participants[1].conversations[0].turns[0].question).text,
            "when did you start working?");
  EXPECT_EQ(corpus->participants[0].label, Label::kMCI);
  // The report is valid JSON with counts per category.
  auto rep = nlohmann::json::parse(*ReadFile(Out() + "/import-report.json"));
  EXPECT_EQ(rep["counts"]["turns"], 3);
  EXPECT_EQ(rep["mapping"]["per_category"]["greetings"], 1);
}

TEST_F(ImporterTest, OutputImportsAgainToTheSameBytes) {
  ASSERT_TRUE(ImportCorpus(*cat_, Options("in.jsonl"), Out()).ok());
  const std::string first = *ReadFile(Out() + "/transcripts.jsonl");
  ImportOptions o = Options("in.jsonl");
  o.inputs = {Out() + "/transcripts.jsonl"};
  ASSERT_TRUE(ImportCorpus(*cat_, o, dir_.File("out2")).ok());
  EXPECT_EQ(*ReadFile(dir_.File("out2") + "/transcripts.jsonl"), first);
}

struct BadInput {
  const char* name;
  std::string contents;  // of bad.jsonl
  const char* expected;  // substring of the error
};

void PrintTo(const BadInput& b, std::ostream* os) { *os << b.name; }

class ImporterBadInput : public ImporterTest, public ::testing::WithParamInterface<BadInput> {};

TEST_P(ImporterBadInput, FailsNamingFileAndLineAndWritesNothing) {
  WriteInputFile(dir_.File("bad.jsonl"), GetParam().contents);
  auto report = ImportCorpus(*cat_, Options("bad.jsonl"), Out());
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(report.status().message(), HasSubstr(GetParam().expected));
  EXPECT_FALSE(OutputExists());
}

TEST_P(ImporterBadInput, SkipBadImportsTheRestAndReportsTheSkip) {
  WriteInputFile(dir_.File("bad.jsonl"), GetParam().contents);
  ImportOptions o = Options("bad.jsonl");
  o.inputs.push_back(dir_.File("in.jsonl"));
  o.skip_bad = true;
  auto report = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_FALSE(report->skipped.empty());
  const ImportProblem& p = report->skipped.front();
  const std::string where = p.line ? p.file + ":" + std::to_string(p.line) : p.file;
  EXPECT_THAT(where + ": " + p.problem, HasSubstr(GetParam().expected));
  EXPECT_TRUE(OutputExists());
  EXPECT_GE(report->turns, 3);
}

const std::string kP1 = Line("P1", "X-C1", 1, "interviewer", "hello");

INSTANTIATE_TEST_SUITE_P(
    Cases, ImporterBadInput,
    ::testing::Values(
        BadInput{"malformed_json", kP1 + "{\"participant\": \"P1\", \n",
                 "bad.jsonl:2: malformed JSON"},
        BadInput{
            "unknown_speaker",
            kP1 +
                R"({"participant":"P1","conversation":"X-C1","turn":2,"speaker":"nurse","text":"hi"})"
                "\n",
            "bad.jsonl:2: unknown speaker \"nurse\""},
        BadInput{"duplicate_turn", kP1 + Line("P1", "X-C1", 1, "participant", "hi"),
                 "bad.jsonl:2: duplicate turn 1 in conversation \"X-C1\""},
        BadInput{"non_utf8", kP1 + Line("P1", "X-C1", 2, "participant", "caf\xE9"),
                 "bad.jsonl:2: invalid UTF-8 at column"},
        BadInput{"empty_file", "", "bad.jsonl: empty file"},
        BadInput{
            "unknown_question_id",
            kP1 +
                R"({"participant":"P1","conversation":"X-C1","turn":2,"speaker":"interviewer","text":"hi","question_id":"nope"})"
                "\n",
            "bad.jsonl:2: unknown question_id \"nope\""},
        BadInput{"conversation_owner", kP1 + Line("P9", "X-C1", 2, "participant", "hi"),
                 "bad.jsonl:2: conversation \"X-C1\" belongs to participant \"P1\""}),
    [](const auto& info) { return std::string(info.param.name); });

TEST_F(ImporterTest, MissingLabelFailsOrDropsTheParticipant) {
  WriteInputFile(dir_.File("labels.csv"), "participant,label\nP1,MCI\n");
  auto report = ImportCorpus(*cat_, Options("in.jsonl"), Out());
  ASSERT_FALSE(report.ok());
  EXPECT_THAT(report.status().message(),
              HasSubstr("labels.csv: missing label for participant \"P2\""));
  EXPECT_FALSE(OutputExists());
  ImportOptions o = Options("in.jsonl");
  o.skip_bad = true;
  report = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->participants, 1);
  EXPECT_EQ(*ReadFile(Out() + "/labels.csv"), "participant,label\nP1,MCI\n");
}

TEST_F(ImporterTest, SkipBadSkipsABadLabelRowAndThenTheUnlabelledParticipant) {
  WriteInputFile(dir_.File("labels.csv"), "participant,label\nP1,MCI\nP2,XX\n");
  ImportOptions o = Options("in.jsonl");
  o.skip_bad = true;
  auto report = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  ASSERT_EQ(report->skipped.size(), 2u);
  EXPECT_EQ(report->skipped[0].line, 3u);
  EXPECT_THAT(report->skipped[0].problem, HasSubstr("unknown label \"XX\""));
  EXPECT_THAT(report->skipped[1].problem, HasSubstr("missing label for participant \"P2\""));
  EXPECT_EQ(report->participants, 1);
}

TEST_F(ImporterTest, UnknownLabelIsAnErrorNamingTheLine) {
  WriteInputFile(dir_.File("labels.csv"), "participant,label\nP1,MCI\nP2,dementia\n");
  auto report = ImportCorpus(*cat_, Options("in.jsonl"), Out());
  ASSERT_FALSE(report.ok());
  EXPECT_THAT(report.status().message(), HasSubstr("labels.csv:3: unknown label \"dementia\""));
}

TEST_F(ImporterTest, FailedImportLeavesEarlierOutputIntact) {
  ASSERT_TRUE(ImportCorpus(*cat_, Options("in.jsonl"), Out()).ok());
  const std::string before = *ReadFile(Out() + "/transcripts.jsonl");
  WriteInputFile(dir_.File("bad.jsonl"), "{not json}\n");
  ASSERT_FALSE(ImportCorpus(*cat_, Options("bad.jsonl"), Out()).ok());
  EXPECT_EQ(*ReadFile(Out() + "/transcripts.jsonl"), before);
}

TEST_F(ImporterTest, RefusesAnOutputDirectoryHoldingOtherFiles) {
  fs::create_directories(Out());
  WriteInputFile(Out() + "/notes.txt", "mine");
  auto report = ImportCorpus(*cat_, Options("in.jsonl"), Out());
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(*ReadFile(Out() + "/notes.txt"), "mine");
}

TEST_F(ImporterTest, UnsupportedFileTypeAndMissingInput) {
  WriteInputFile(dir_.File("x.txt"), "hi");
  ImportOptions o = Options("x.txt");
  auto r = ImportCorpus(*cat_, o, Out());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("unsupported file type \".txt\""));
  o.inputs = {dir_.File("nope.jsonl")};
  r = ImportCorpus(*cat_, o, Out());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
}

// --- CHAT ---------------------------------------------------------------

const char* kChat =
    "@UTF8\n@Begin\n@Languages:\teng\n@Participants:\tPAR Participant, INV Investigator\n"
    "@ID:\teng|Test|PAR|72;|female|MCI||Participant|||\n"
    "@ID:\teng|Test|INV|||||Investigator|||\n"
    "*INV:\tso &-um what did you do yesterday ?\n%com:\tlooks away\n"
    "*PAR:\t&-uh I went <to the> [/] to the (.) shop .\n"
    "*PAR:\twith my daughter .\n"
    "@Comment:\tpicture shown\n"
    "*INV:\twhat do you see in this picture ?\n"
    "*PAR:\ta dog [: cat] on a sofa . [+ exc]\n@End\n";

TEST_F(ImporterTest, ChatFileBecomesTurnsWithFillersKept) {
  WriteInputFile(dir_.File("S01-1.cha"), kChat);
  ImportOptions o;
  o.inputs = {dir_.File("S01-1.cha")};
  o.participant_pattern = "^([A-Z0-9]+)-";
  auto report = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->excluded_lines, 1);
  auto corpus = LoadCorpus(Out(), *cat_);
  ASSERT_TRUE(corpus.ok()) << corpus.status().ToString();
  ASSERT_EQ(corpus->participants.size(), 1u);
  EXPECT_EQ(corpus->participants[0].id, "S01");
  const auto& turns = corpus->participants[0].conversations[0].turns;
  ASSERT_EQ(turns.size(), 2u);
  EXPECT_EQ(turns[0].response, "uh I went to the shop with my daughter");
  EXPECT_EQ(cat_->question(turns[1].question).text, "what do you see in this picture?");
  EXPECT_EQ(turns[1].response, "a cat on a sofa");
}

TEST_F(ImporterTest, ChatFilesWithOneStemInTwoFoldersStayTwoConversations) {
  fs::create_directories(dir_.File("cookie"));
  fs::create_directories(dir_.File("recall"));
  WriteInputFile(dir_.File("cookie/S01-1.cha"), kChat);
  WriteInputFile(dir_.File("recall/S01-1.cha"), kChat);
  ImportOptions o;
  o.inputs = {dir_.File("cookie"), dir_.File("recall")};
  o.participant_pattern = "^([A-Z0-9]+)-";
  auto report = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(report.ok()) << report.status().ToString();
  EXPECT_EQ(report->conversations, 2);
  EXPECT_EQ(report->participants, 1);
  auto corpus = LoadCorpus(Out(), *cat_);
  ASSERT_TRUE(corpus.ok());
  ASSERT_EQ(corpus->participants[0].conversations.size(), 2u);
  EXPECT_EQ(corpus->participants[0].conversations[0].id, "cookie/S01-1");
  EXPECT_EQ(corpus->participants[0].conversations[1].id, "recall/S01-1");
  EXPECT_EQ(corpus->participants[0].conversations[1].turns.size(), 2u);
}

TEST_F(ImporterTest, ChatUnknownSpeakerAndMissingBeginNameFileAndLine) {
  WriteInputFile(dir_.File("eve.cha"),
                 *ReadFile(testing::SourcePath("tests/fixtures/chat/eve.cha")));
  ImportOptions o;
  o.inputs = {dir_.File("eve.cha")};
  o.strict_speakers = true;
  auto r = ImportCorpus(*cat_, o, Out());  // default roles: INV/PAR only
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("eve.cha:"));
  EXPECT_THAT(r.status().message(), HasSubstr("unknown speaker \""));
  // Not strict (the default): the speakers --speakers does not map are
  // dropped and counted per code.
  o.strict_speakers = false;
  ASSERT_TRUE(ParseSpeakerRoles("MOT=interviewer,CHI=participant", &o.speakers).ok());
  r = ImportCorpus(*cat_, o, dir_.File("eve-out"));
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_GT(r->unmapped_speakers["COL"], 0);
  EXPECT_EQ(r->unmapped_speakers.count("MOT"), 0u);
  EXPECT_GT(r->UnmappedLines(), 0);
  // An earlier import is replaced only with force.
  r = ImportCorpus(*cat_, o, dir_.File("eve-out"));
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("pass --force"));
  o.force = true;
  EXPECT_TRUE(ImportCorpus(*cat_, o, dir_.File("eve-out")).ok());
  o = ImportOptions{};
  o.strict_speakers = true;

  std::string no_begin = kChat;
  no_begin.erase(no_begin.find("@Begin\n"), 7);
  WriteInputFile(dir_.File("nobegin.cha"), no_begin);
  o.inputs = {dir_.File("nobegin.cha")};
  r = ImportCorpus(*cat_, o, Out());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("nobegin.cha:"));
  EXPECT_THAT(r.status().message(), HasSubstr("@Begin"));
  EXPECT_FALSE(OutputExists());
}

TEST_F(ImporterTest, EveImportsWithZeroErrorsUnderAChosenSpeakerMapping) {
  ImportOptions o;
  o.inputs = {testing::SourcePath("tests/fixtures/chat/eve.cha")};
  ASSERT_TRUE(
      ParseSpeakerRoles("MOT=interviewer,CHI=participant,COL=other,RIC=other", &o.speakers).ok());
  auto r = ImportCorpus(*cat_, o, Out());
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_TRUE(r->skipped.empty());
  EXPECT_GT(r->turns, 100);
  EXPECT_GT(r->answered_turns, 100);
  EXPECT_GT(r->other_speaker_lines, 0);
  EXPECT_TRUE(LoadCorpus(Out(), *cat_).ok());
}

TEST(SpeakerRoles, ParsesAndRejects) {
  std::map<std::string, SpeakerRole> roles;
  ASSERT_TRUE(ParseSpeakerRoles("MOT=interviewer,CHI=participant,COL=other", &roles).ok());
  EXPECT_EQ(roles.size(), 3u);
  EXPECT_EQ(roles["COL"], SpeakerRole::kOther);
  EXPECT_THAT(ParseSpeakerRoles("MOT=doctor", &roles).message(),
              HasSubstr("unknown role \"doctor\""));
  EXPECT_THAT(ParseSpeakerRoles("MOT", &roles).message(), HasSubstr("is not CODE=role"));
  EXPECT_THAT(ParseSpeakerRoles("A=other,A=participant", &roles).message(),
              HasSubstr("given twice"));
}

}  // namespace
}  // namespace screener
