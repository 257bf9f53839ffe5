#include "models/cohort/synthetic_cohort.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "common/hash.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

// ---------------------------------------------------------------------------
// Golden hashes.
//
// kGoldenEmbedded is the SHA-256 of transcripts.jsonl generated with default
// SynthOptions from kEmbeddedCatalogue below (a small catalogue fixed in this
// file, so that edits to schema/questions.json do not move it). It changes
// only when the generator's output changes, i.e. together with a bump of
// kSyntheticCohortVersion (and, in principle, with a libm that rounds
// log/exp/cos differently; see docs/synthetic-cohort.md, "Determinism").
// When you change the generator on purpose: bump kSyntheticCohortVersion and
// record the new hash printed by the failing test.
//
// kGoldenShipped is the hash of the default cohort from the shipped catalogue
// whose content hash is kGoldenShippedCatalogue; it is only checked while the
// catalogue file is unchanged (otherwise the test is skipped with a notice).
// ---------------------------------------------------------------------------
constexpr int kGoldenVersion = 1;
constexpr const char* kGoldenEmbedded =
    "35071b7ab3d133f48f0419afbaf498be0416a8ba255e713f403287cd1789defe";
constexpr const char* kGoldenShippedCatalogue =
    "e471304b36eeeea220e6544c750f134f02b8eaf4e818fdd2b50dec169c60b4ec";
constexpr const char* kGoldenShipped =
    "81191c72ee6d5fac2c631de5e2b9bb19c956c86282eea495f786cda079873025";

// A small catalogue: some ids the generator knows, some it does not (those
// must fall back to their category's templates).
constexpr const char* kEmbeddedCatalogue = R"json({
  "format": "screener-questions",
  "version": 1,
  "slots": [
    {"name": "activity", "values": ["walking", "bowling", "fishing"]},
    {"name": "hobby", "values": ["gardening", "knitting"]},
    {"name": "so", "values": ["your wife", "your husband"]},
    {"name": "place", "values": ["hawaii", "the coast", "fred meyer"]},
    {"name": "social_topic", "values": ["the election", "gas prices"]},
    {"name": "picture_object", "values": ["old car", "streetcar", "tractor"]},
    {"name": "family_member", "values": ["your daughter", "your son"]},
    {"name": "new_tech", "values": ["email", "the ipad"]}
  ],
  "questions": [
    {"id": "greetings.how_are_you", "category": "greetings", "text": "hi, how are you today?", "slots": [],
     "paraphrases": ["hello, how are you doing?", "good morning, how have you been?"]},
    {"id": "greetings.weather", "category": "greetings", "text": "how is the weather over there today?", "slots": [],
     "paraphrases": ["what's the weather like where you are?", "is it nice out by you today?"]},
    {"id": "tech.hear_me", "category": "tech", "text": "can you hear me alright?", "slots": [],
     "paraphrases": ["is my sound coming through okay?", "is the audio okay for you?"]},
    {"id": "tech.opinion_new_tech", "category": "tech", "text": "what is your opinion on using <new_tech>?",
     "slots": ["new_tech"], "paraphrases": ["do you like using <new_tech>?", "how do you feel about using <new_tech>?"]},
    {"id": "activity_check.yesterday", "category": "activity_check", "text": "so what did you do yesterday?", "slots": [],
     "paraphrases": ["what did you get up to yesterday?", "tell me about your day yesterday"]},
    {"id": "activity_check.like_activity", "category": "activity_check", "text": "what did you like about <activity>?",
     "slots": ["activity"], "paraphrases": ["what do you enjoy about <activity>?", "why do you like <activity> so much?"]},
    {"id": "activity_check.start_working", "category": "activity_check", "text": "when did you start working?", "slots": [],
     "paraphrases": ["how old were you when you got your first job?", "when did you first start to work?"]},
    {"id": "activity_check.errands_list", "category": "activity_check", "text": "what errands do you have this week?", "slots": [],
     "paraphrases": ["any errands coming up?", "what do you need to get done this week?"]},
    {"id": "picture.what_see", "category": "picture", "text": "what do you see in this picture?", "slots": [],
     "paraphrases": ["can you describe this picture for me?", "what's going on in this photo?"]},
    {"id": "picture.object_used", "category": "picture", "text": "what do you think that <picture_object> was used for?",
     "slots": ["picture_object"], "paraphrases": ["what would that <picture_object> have been used for?", "why do you think they had that <picture_object>?"]},
    {"id": "occupation.what_work", "category": "occupation", "text": "what kind of work did you do?", "slots": [],
     "paraphrases": ["what did you do for a living?", "what was your job?"]},
    {"id": "family.when_meet_so", "category": "family", "text": "when did you meet <so>?", "slots": ["so"],
     "paraphrases": ["how long ago did you meet <so>?", "when did you first meet <so>?"]},
    {"id": "family.family_member_news", "category": "family", "text": "what is <family_member> up to these days?",
     "slots": ["family_member"], "paraphrases": ["how is <family_member> doing?", "what's new with <family_member>?"]},
    {"id": "hobbies.knit_for_whom", "category": "hobbies", "text": "who do you make <hobby> things for?", "slots": ["hobby"],
     "paraphrases": ["who gets your <hobby> projects?", "do you give away your <hobby> work?"]},
    {"id": "travel.been_to_place", "category": "travel", "text": "have you ever been to <place>?", "slots": ["place"],
     "paraphrases": ["did you ever visit <place>?", "have you traveled to <place> before?"]},
    {"id": "entertainment.seen_shows", "category": "entertainment", "text": "did you see any shows lately?", "slots": [],
     "paraphrases": ["seen any good programs lately?", "what have you been watching on television?"]},
    {"id": "social.opinion_social_topic", "category": "social", "text": "what is your opinion on <social_topic>?",
     "slots": ["social_topic"], "paraphrases": ["what do you think about <social_topic>?", "how do you feel about <social_topic>?"]},
    {"id": "living_situation.grew_up", "category": "living_situation", "text": "where did you grow up?", "slots": [],
     "paraphrases": ["where were you raised?", "what town did you grow up in?"]},
    {"id": "pets.have_pets", "category": "pets", "text": "do you have any pets?", "slots": [],
     "paraphrases": ["do you own a pet?", "any furry friends at home?"]},
    {"id": "confirmation.is_that_right", "category": "confirmation", "text": "oh, is that right?", "slots": [],
     "paraphrases": ["really, is that so?", "oh really?"]},
    {"id": "clarification.elaborate", "category": "clarification", "text": "can you elaborate on that?", "slots": [],
     "paraphrases": ["could you tell me more about that?", "can you explain a bit more?"]},
    {"id": "goodbye", "category": "goodbye", "text": "well, thank you for talking with me today, goodbye", "slots": [],
     "paraphrases": ["that's all for today, bye for now", "thank you for your time today, see you next time"]},
    {"id": "unspecified.picture", "category": "unspecified", "topic": "picture", "text": "<unspecified picture comment>",
     "slots": [], "paraphrases": ["that's a really old photo, isn't it", "that's quite a scene"]},
    {"id": "unspecified.general", "category": "unspecified", "topic": "general", "text": "<unspecified general comment>",
     "slots": [], "paraphrases": ["oh, that's interesting", "i see, that makes sense"]}
  ]
})json";

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------
using testing::TempDir;  // tests/unit/test_paths.h

const QuestionCatalogue& CohortCatalogue() {
  static const QuestionCatalogue cat = [] {
    auto c = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    if (!c.ok()) {
      ADD_FAILURE() << c.status().ToString();
      return QuestionCatalogue();
    }
    return std::move(c).value();
  }();
  return cat;
}

const QuestionCatalogue& Embedded() {
  static const QuestionCatalogue cat = [] {
    auto c = QuestionCatalogue::FromJson(kEmbeddedCatalogue, "embedded");
    if (!c.ok()) {
      ADD_FAILURE() << c.status().ToString();
      return QuestionCatalogue();
    }
    return std::move(c).value();
  }();
  return cat;
}

struct Cohort {
  SynthSummary summary;
  std::vector<TranscriptLine> lines;
  std::string jsonl;
  std::map<std::string, Label> labels;
  std::string truth;
};

Cohort Generate(const QuestionCatalogue& cat, const SynthOptions& options) {
  Cohort c;
  auto s = GenerateCohort(
      cat, options,
      [&](const TranscriptLine& l) {
        c.lines.push_back(l);
        c.jsonl += FormatTranscriptLine(l);
        c.jsonl.push_back('\n');
      },
      &c.labels, &c.truth);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  if (s.ok()) c.summary = *s;
  return c;
}

std::string ReadAll(const std::string& path) {
  auto r = ReadFile(path);
  EXPECT_TRUE(r.ok()) << r.status().ToString();
  return r.ok() ? *r : std::string();
}

// Conversations in file order: (conversation id, lines).
std::vector<std::pair<std::string, std::vector<const TranscriptLine*>>> ByConversation(
    const std::vector<TranscriptLine>& lines) {
  std::vector<std::pair<std::string, std::vector<const TranscriptLine*>>> out;
  for (const auto& l : lines) {
    if (out.empty() || out.back().first != l.conversation) out.push_back({l.conversation, {}});
    out.back().second.push_back(&l);
  }
  return out;
}

// Tokens of a transcribed answer: split on spaces, surrounding punctuation
// stripped ("there," -> "there", "the..." -> "the").
std::vector<std::string> Tokens(std::string_view text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::size_t j = i;
    while (j < text.size() && text[j] != ' ') ++j;
    std::string_view w = text.substr(i, j - i);
    while (!w.empty() && std::string_view(",.?!;").find(w.back()) != std::string_view::npos)
      w.remove_suffix(1);
    if (!w.empty()) out.emplace_back(w);
    i = j;
  }
  return out;
}

int WordCount(std::string_view text) { return static_cast<int>(Tokens(text).size()); }

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Moving-average type-token ratio (Covington & McFall 2010).
double Mattr(const std::vector<std::string>& words, std::size_t window) {
  if (words.size() <= window) {
    std::set<std::string> types(words.begin(), words.end());
    return words.empty() ? 0.0 : static_cast<double>(types.size()) / words.size();
  }
  std::unordered_map<std::string, int> counts;
  for (std::size_t i = 0; i < window; ++i) ++counts[words[i]];
  double sum = static_cast<double>(counts.size()) / window;
  int n = 1;
  for (std::size_t i = window; i < words.size(); ++i) {
    ++counts[words[i]];
    if (--counts[words[i - window]] == 0) counts.erase(words[i - window]);
    sum += static_cast<double>(counts.size()) / window;
    ++n;
  }
  return sum / n;
}

// ---------------------------------------------------------------------------
// Determinism and golden output
// ---------------------------------------------------------------------------
TEST(SyntheticCohort, SameSeedGivesByteIdenticalFiles) {
  TempDir a, b;
  SynthOptions o;
  auto s1 = WriteSyntheticCohort(CohortCatalogue(), o, a.path() + "/cohort");
  auto s2 = WriteSyntheticCohort(CohortCatalogue(), o, b.path() + "/cohort");
  ASSERT_TRUE(s1.ok()) << s1.status().ToString();
  ASSERT_TRUE(s2.ok()) << s2.status().ToString();
  for (const char* f : {"transcripts.jsonl", "labels.csv", "truth.json"}) {
    const std::string x = ReadAll(a.path() + "/cohort/" + f);
    EXPECT_FALSE(x.empty()) << f;
    EXPECT_EQ(x, ReadAll(b.path() + "/cohort/" + f)) << f;
  }
  // The streamed lines are exactly the file.
  Cohort c = Generate(CohortCatalogue(), o);
  EXPECT_EQ(c.jsonl, ReadAll(a.path() + "/cohort/transcripts.jsonl"));
  EXPECT_EQ(FormatLabels(c.labels), ReadAll(a.path() + "/cohort/labels.csv"));
  EXPECT_EQ(c.truth, ReadAll(a.path() + "/cohort/truth.json"));
}

TEST(SyntheticCohort, DifferentSeedsDiffer) {
  SynthOptions o;
  Cohort a = Generate(CohortCatalogue(), o);
  o.seed += 1;
  Cohort b = Generate(CohortCatalogue(), o);
  EXPECT_NE(a.jsonl, b.jsonl);
  EXPECT_NE(a.labels, b.labels);  // MCI assigned to other shuffled indices
}

TEST(SyntheticCohort, GoldenHashOfEmbeddedCatalogueCohort) {
  ASSERT_EQ(kSyntheticCohortVersion, kGoldenVersion)
      << "kSyntheticCohortVersion changed: record the new golden hashes in this file";
  Cohort c = Generate(Embedded(), SynthOptions());
  EXPECT_EQ(Sha256Hex(c.jsonl), kGoldenEmbedded)
      << "The generator's output changed. If intended, bump kSyntheticCohortVersion and record "
         "the new hash.";
}

TEST(SyntheticCohort, GoldenHashOfShippedDefaultCohort) {
  ASSERT_EQ(kSyntheticCohortVersion, kGoldenVersion);
  if (CohortCatalogue().content_hash() != kGoldenShippedCatalogue)
    GTEST_SKIP() << "schema/questions.json changed (sha256 " << CohortCatalogue().content_hash()
                 << "); record its hash and the default cohort's hash "
                 << Sha256Hex(Generate(CohortCatalogue(), SynthOptions()).jsonl) << " in this test";
  Cohort c = Generate(CohortCatalogue(), SynthOptions());
  EXPECT_EQ(Sha256Hex(c.jsonl), kGoldenShipped);
}

// ---------------------------------------------------------------------------
// Shape of the default cohort
// ---------------------------------------------------------------------------
TEST(SyntheticCohort, DefaultCountsMirrorTheTrial) {
  Cohort c = Generate(CohortCatalogue(), SynthOptions());
  EXPECT_EQ(c.summary.participants, 41);
  EXPECT_EQ(c.summary.mci, 14);
  EXPECT_EQ(c.summary.nl, 27);
  ASSERT_EQ(c.labels.size(), 41u);
  int mci = 0;
  for (const auto& [id, label] : c.labels) mci += label == Label::kMCI;
  EXPECT_EQ(mci, 14);
  EXPECT_EQ(c.labels.begin()->first, "S001");
  EXPECT_EQ(c.labels.rbegin()->first, "S041");

  std::map<std::string, std::set<std::string>> conversations;
  for (const auto& l : c.lines) {
    EXPECT_TRUE(c.labels.count(l.participant)) << l.participant;
    EXPECT_TRUE(l.conversation.starts_with(l.participant + "-C")) << l.conversation;
    conversations[l.participant].insert(l.conversation);
  }
  ASSERT_EQ(conversations.size(), 41u);
  int total = 0;
  for (const auto& [p, convs] : conversations) {
    EXPECT_GE(convs.size(), 2u) << p;
    EXPECT_LE(convs.size(), 4u) << p;
    EXPECT_TRUE(convs.count(p + "-C1")) << p;
    total += static_cast<int>(convs.size());
  }
  EXPECT_EQ(total, c.summary.conversations);
  const double mean = static_cast<double>(total) / 41.0;
  EXPECT_GE(mean, 2.4);
  EXPECT_LE(mean, 3.2);
}

TEST(SyntheticCohort, TurnsPerConversationHaveTheTrialsShapeAndALongTail) {
  SynthOptions o;
  o.participants = 300;
  o.seed = 7;
  Cohort c = Generate(CohortCatalogue(), o);
  std::vector<double> turns;
  for (const auto& [id, lines] : ByConversation(c.lines)) {
    int q = 0;
    for (const auto* l : lines) q += l->speaker == Speaker::kInterviewer;
    turns.push_back(q);
  }
  ASSERT_EQ(static_cast<int>(turns.size()), c.summary.conversations);
  const double median = Median(turns);
  EXPECT_GE(median, 30.0);
  EXPECT_LE(median, 45.0);
  const auto long_ones =
      std::count_if(turns.begin(), turns.end(), [](double t) { return t >= 80; });
  EXPECT_GT(long_ones, 0);
  EXPECT_LT(long_ones, static_cast<long>(turns.size()) / 5);
  EXPECT_EQ(*std::min_element(turns.begin(), turns.end()), c.summary.min_turns_per_conversation);
  EXPECT_EQ(*std::max_element(turns.begin(), turns.end()), c.summary.max_turns_per_conversation);
}

TEST(SyntheticCohort, ConversationsAlternateAndRunFromGreetingToGoodbye) {
  SynthOptions o;
  o.with_question_ids = true;
  const QuestionCatalogue& cat = CohortCatalogue();
  Cohort c = Generate(cat, o);
  std::int64_t questions = 0;
  for (const auto& [id, lines] : ByConversation(c.lines)) {
    ASSERT_GE(lines.size(), 4u) << id;
    ASSERT_EQ(lines.size() % 2, 0u) << id;
    for (std::size_t i = 0; i < lines.size(); ++i) {
      EXPECT_EQ(lines[i]->turn, static_cast<std::int64_t>(i + 1)) << id;
      EXPECT_EQ(lines[i]->speaker, i % 2 == 0 ? Speaker::kInterviewer : Speaker::kParticipant)
          << id << " line " << i;
      EXPECT_FALSE(lines[i]->text.empty()) << id;
    }
    questions += static_cast<std::int64_t>(lines.size() / 2);
    auto first = cat.IndexOf(lines.front()->question_id);
    ASSERT_TRUE(first.has_value()) << lines.front()->question_id;
    EXPECT_EQ(cat.question(*first).category, Category::kGreetings) << id;
    EXPECT_EQ(lines[lines.size() - 2]->question_id, cat.question(cat.goodbye_index()).id) << id;
  }
  EXPECT_EQ(questions, c.summary.question_turns);
  EXPECT_EQ(static_cast<std::int64_t>(c.lines.size()), c.summary.lines);
}

TEST(SyntheticCohort, NoQuestionIdsUnlessRequested) {
  Cohort plain = Generate(CohortCatalogue(), SynthOptions());
  for (const auto& l : plain.lines) EXPECT_TRUE(l.question_id.empty()) << l.text;
  EXPECT_EQ(plain.jsonl.find("question_id"), std::string::npos);

  SynthOptions o;
  o.with_question_ids = true;
  Cohort ids = Generate(CohortCatalogue(), o);
  std::set<std::string> used;
  for (const auto& l : ids.lines) {
    if (l.speaker == Speaker::kParticipant) {
      EXPECT_TRUE(l.question_id.empty());
      continue;
    }
    EXPECT_TRUE(CohortCatalogue().IndexOf(l.question_id).has_value()) << l.question_id;
    used.insert(l.question_id);
  }
  EXPECT_GT(used.size(), 60u);  // a natural flow covers most of the catalogue
  // Ids do not change the text: the same seed gives the same utterances.
  ASSERT_EQ(plain.lines.size(), ids.lines.size());
  for (std::size_t i = 0; i < plain.lines.size(); ++i)
    ASSERT_EQ(plain.lines[i].text, ids.lines[i].text);
}

TEST(SyntheticCohort, InterviewerLinesAreSurfaceFormsWithSlotsFilled) {
  SynthOptions o;
  o.with_question_ids = true;
  Cohort c = Generate(CohortCatalogue(), o);
  std::set<std::string> texts;
  int canonical = 0, interviewer = 0;
  for (const auto& l : c.lines) {
    if (l.speaker != Speaker::kInterviewer) continue;
    ++interviewer;
    EXPECT_EQ(l.text.find('<'), std::string::npos) << l.text;
    EXPECT_EQ(l.text.find('>'), std::string::npos) << l.text;
    const Question& q = CohortCatalogue().question(*CohortCatalogue().IndexOf(l.question_id));
    canonical += l.text == q.text;
    texts.insert(l.text);
  }
  // Canonical texts, paraphrases and spoken variation all occur.
  EXPECT_GT(canonical, interviewer / 20);
  EXPECT_LT(canonical, interviewer / 2);
  EXPECT_GT(texts.size(), static_cast<std::size_t>(interviewer) / 4);
}

TEST(SyntheticCohort, AnswersAreLowerCaseSpeechOfPlausibleLength) {
  SynthOptions o;
  o.participants = 100;
  Cohort c = Generate(CohortCatalogue(), o);
  double words = 0;
  int answers = 0;
  for (const auto& l : c.lines) {
    for (char ch : l.text) EXPECT_FALSE(ch >= 'A' && ch <= 'Z') << l.text;
    if (l.speaker != Speaker::kParticipant) continue;
    const int n = WordCount(l.text);
    EXPECT_GE(n, 5) << l.text;
    EXPECT_LE(n, 80) << l.text;
    EXPECT_EQ(l.text.find("  "), std::string::npos) << l.text;
    EXPECT_EQ(l.text.find('{'), std::string::npos) << l.text;
    EXPECT_EQ(l.text.find('['), std::string::npos) << l.text;
    words += n;
    ++answers;
  }
  const double mean = words / answers;
  EXPECT_GE(mean, 20.0);
  EXPECT_LE(mean, 30.0);
}

TEST(SyntheticCohort, EmbeddedCatalogueWithUnknownIdsStillWorks) {
  SynthOptions o;
  o.with_question_ids = true;
  o.participants = 20;
  Cohort c = Generate(Embedded(), o);
  std::set<std::string> used;
  for (const auto& l : c.lines)
    if (l.speaker == Speaker::kInterviewer) used.insert(l.question_id);
  for (const char* id : {"activity_check.errands_list", "hobbies.knit_for_whom", "goodbye",
                         "greetings.how_are_you", "picture.what_see"})
    EXPECT_TRUE(used.count(id)) << id;
}

TEST(SyntheticCohort, TruthRecordsOptionsTraitsAndLabels) {
  SynthOptions o;
  o.seed = 99;
  o.participants = 12;
  o.mci_fraction = 0.5;
  Cohort c = Generate(CohortCatalogue(), o);
  const auto truth = nlohmann::json::parse(c.truth);
  EXPECT_EQ(truth["generator_version"], kSyntheticCohortVersion);
  EXPECT_EQ(truth["options"]["seed"], 99u);
  EXPECT_EQ(truth["options"]["participants"], 12);
  EXPECT_EQ(truth["catalogue_sha256"], CohortCatalogue().content_hash());
  ASSERT_EQ(truth["participants"].size(), 12u);
  int mci = 0;
  for (const auto& p : truth["participants"]) {
    const std::string id = p["id"];
    ASSERT_TRUE(c.labels.count(id));
    EXPECT_EQ(p["label"], std::string(LabelName(c.labels[id])));
    if (p["label"] == "MCI") {
      ++mci;
      EXPECT_GT(p["severity"].get<double>(), 0.0);
    } else {
      EXPECT_EQ(p["severity"].get<double>(), 0.0);
    }
    EXPECT_TRUE(p["traits"].contains("verbosity"));
    EXPECT_TRUE(p["facts"].contains("occupation"));
    EXPECT_GE(p["conversations"].size(), 2u);
  }
  EXPECT_EQ(mci, 6);
  // Keys are in a fixed order (ordered_json): the file starts with the format.
  EXPECT_TRUE(c.truth.starts_with("{\n  \"format\": \"screener-synthetic-truth\""));
}

TEST(SyntheticCohort, WritesParseableCorpusFiles) {
  TempDir dir;
  SynthOptions o;
  o.participants = 5;
  const std::string out = dir.path() + "/a/b";  // created with parents
  auto s = WriteSyntheticCohort(CohortCatalogue(), o, out);
  ASSERT_TRUE(s.ok()) << s.status().ToString();
  const std::string jsonl = ReadAll(out + "/transcripts.jsonl");
  std::size_t pos = 0, n = 0;
  while (pos < jsonl.size()) {
    const std::size_t end = jsonl.find('\n', pos);
    ASSERT_NE(end, std::string::npos);
    auto line = ParseTranscriptLine(std::string_view(jsonl).substr(pos, end - pos));
    ASSERT_TRUE(line.ok()) << line.status().ToString();
    pos = end + 1;
    ++n;
  }
  EXPECT_EQ(static_cast<std::int64_t>(n), s->lines);
  auto labels = ReadLabels(out + "/labels.csv");
  ASSERT_TRUE(labels.ok()) << labels.status().ToString();
  EXPECT_EQ(labels->size(), 5u);
  // No temporary files are left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(out)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 3);
}

// ---------------------------------------------------------------------------
// Options
// ---------------------------------------------------------------------------
TEST(SyntheticCohortOptions, RejectsBadParticipantCounts) {
  for (int n : {0, -1, -1000}) {
    SynthOptions o;
    o.participants = n;
    auto s = GenerateCohort(CohortCatalogue(), o, nullptr, nullptr, nullptr);
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(s.status().message(), HasSubstr("participants must be >= 1"));
  }
}

TEST(SyntheticCohortOptions, RejectsBadMciFractions) {
  for (double f : {-0.01, 1.01, 7.0, std::numeric_limits<double>::quiet_NaN(),
                   std::numeric_limits<double>::infinity()}) {
    SynthOptions o;
    o.mci_fraction = f;
    auto s = GenerateCohort(CohortCatalogue(), o, nullptr, nullptr, nullptr);
    ASSERT_FALSE(s.ok()) << f;
    EXPECT_EQ(s.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(s.status().message(), HasSubstr("mci_fraction must be in [0, 1]"));
  }
}

TEST(SyntheticCohortOptions, InvalidOptionsWriteNothing) {
  TempDir dir;
  SynthOptions o;
  o.participants = 0;
  auto s = WriteSyntheticCohort(CohortCatalogue(), o, dir.path() + "/never");
  EXPECT_FALSE(s.ok());
  EXPECT_FALSE(std::filesystem::exists(dir.path() + "/never"));
}

TEST(SyntheticCohortOptions, ExtremeFractionsAndSingleParticipant) {
  SynthOptions o;
  o.participants = 10;
  o.mci_fraction = 0.0;
  Cohort none = Generate(CohortCatalogue(), o);
  EXPECT_EQ(none.summary.mci, 0);
  o.mci_fraction = 1.0;
  Cohort all = Generate(CohortCatalogue(), o);
  EXPECT_EQ(all.summary.mci, 10);
  for (const auto& [id, label] : all.labels) EXPECT_EQ(label, Label::kMCI);
  o.participants = 1;
  o.mci_fraction = 0.4;  // round(0.4) = 0
  Cohort one = Generate(CohortCatalogue(), o);
  EXPECT_EQ(one.summary.participants, 1);
  EXPECT_EQ(one.summary.mci, 0);
  EXPECT_EQ(one.labels.begin()->first, "S001");
  o.participants = 1000;
  o.mci_fraction = 0.5;
  std::string last;
  auto r = GenerateCohort(
      CohortCatalogue(), o, [&](const TranscriptLine& l) { last = l.participant; }, nullptr,
      nullptr);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->mci, 500);
  EXPECT_EQ(last, "S1000");
}

// ---------------------------------------------------------------------------
// MCI markers: group differences in the documented direction, measured from
// the text alone (this test's own simple measures), on a 300-participant
// cohort. Participant-level values are averaged per group.
// ---------------------------------------------------------------------------
struct Measures {
  double filler = 0, um_share = 0, pause = 0, pronoun = 0, indefinite = 0, repetition = 0,
         self_correction = 0, specific = 0, mattr = 0, recall_words = 0, forget = 0,
         picture_indefinite = 0;
};

class SyntheticCohortMarkers : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SynthOptions o;
    o.participants = 300;
    o.seed = 424242;
    o.with_question_ids = true;
    cohort_ = new Cohort(Generate(CohortCatalogue(), o));
    Compute();
  }
  static void TearDownTestSuite() {
    delete cohort_;
    cohort_ = nullptr;
  }

  static void Compute() {
    static const std::unordered_set<std::string> kFillers = {"uh", "um", "er", "ah"};
    static const std::unordered_set<std::string> kPronouns = {
        "he",   "she",   "it",    "they", "him",    "her",  "them",  "this",
        "that", "these", "those", "it's", "that's", "he's", "she's", "they're"};
    static const std::unordered_set<std::string> kIndefinite = {
        "thing",   "things", "stuff",   "something",      "somewhere",
        "someone", "there",  "there's", "whatchamacallit"};
    static const std::unordered_set<std::string> kSpecific = {
        "one",      "two",       "three",    "four",    "five",      "six",
        "seven",    "eight",     "nine",     "ten",     "eleven",    "twelve",
        "thirteen", "fourteen",  "fifteen",  "sixteen", "seventeen", "eighteen",
        "nineteen", "twenty",    "thirty",   "forty",   "fifty",     "sixty",
        "seventy",  "eighty",    "ninety",   "hundred", "thousand",  "monday",
        "tuesday",  "wednesday", "thursday", "friday",  "saturday",  "sunday"};
    static const std::unordered_set<std::string> kRecall = {
        "activity_check.yesterday",    "activity_check.start_working",
        "activity_check.how_long_out", "activity_check.anything_else",
        "occupation.how_long_job",     "occupation.retire",
        "family.when_meet_so",         "entertainment.show_about",
        "social.dinner_where",         "travel.favorite_trip"};
    struct Acc {
      std::vector<std::string> words;  // non-filler tokens
      double tokens = 0, fillers = 0, um = 0, uh = 0, pauses = 0, corrections = 0;
      double recall_words = 0, recall_answers = 0, forget = 0;
      double picture_words = 0, picture_indefinite = 0;
    };
    std::map<std::string, Acc> acc;
    std::string question;
    for (const auto& l : cohort_->lines) {
      if (l.speaker == Speaker::kInterviewer) {
        question = l.question_id;
        continue;
      }
      Acc& a = acc[l.participant];
      const auto tokens = Tokens(l.text);
      a.tokens += tokens.size();
      for (const auto& t : tokens) {
        if (kFillers.count(t)) {
          ++a.fillers;
          a.um += t == "um";
          a.uh += t == "uh";
        } else {
          a.words.push_back(t);
        }
      }
      for (std::size_t p = l.text.find("..."); p != std::string::npos;
           p = l.text.find("...", p + 3))
        ++a.pauses;
      for (const char* c : {", no,", ", no wait,", ", or no,"})
        for (std::size_t p = l.text.find(c); p != std::string::npos; p = l.text.find(c, p + 1))
          ++a.corrections;
      for (const char* f : {"remember", "forget", "forgetting", "tip of my tongue"})
        if (l.text.find(f) != std::string::npos) ++a.forget;
      if (kRecall.count(question)) {
        a.recall_words += tokens.size();
        ++a.recall_answers;
      }
      if (question == "picture.what_see") {
        for (const auto& t : tokens) {
          a.picture_words += !kFillers.count(t);
          a.picture_indefinite += kIndefinite.count(t);
        }
      }
    }
    for (auto& [id, a] : acc) {
      Measures m;
      const double w = static_cast<double>(a.words.size());
      m.filler = a.fillers / a.tokens;
      m.um_share = a.um + a.uh > 0 ? a.um / (a.um + a.uh) : 0.5;
      m.pause = a.pauses / a.tokens;
      double pron = 0, indef = 0, spec = 0, rep = 0;
      for (std::size_t i = 0; i < a.words.size(); ++i) {
        pron += kPronouns.count(a.words[i]);
        indef += kIndefinite.count(a.words[i]);
        spec += kSpecific.count(a.words[i]);
        rep += i > 0 && a.words[i] == a.words[i - 1];
      }
      m.pronoun = pron / w;
      m.indefinite = indef / w;
      m.specific = spec / w;
      m.repetition = rep / w;
      m.self_correction = a.corrections / a.tokens;
      m.mattr = Mattr(a.words, 50);
      m.recall_words = a.recall_answers > 0 ? a.recall_words / a.recall_answers : 0;
      m.forget = a.forget / a.tokens;
      m.picture_indefinite = a.picture_words > 0 ? a.picture_indefinite / a.picture_words : 0;
      const Label label = cohort_->labels.at(id);
      (label == Label::kMCI ? mci_ : nl_).push_back(m);
    }
  }

  // Group means of one measure.
  template <typename F>
  static std::pair<double, double> Means(F f) {
    double a = 0, b = 0;
    for (const auto& m : mci_) a += f(m);
    for (const auto& m : nl_) b += f(m);
    return {a / mci_.size(), b / nl_.size()};
  }
  // Probability that a random MCI participant scores above a random NL one.
  template <typename F>
  static double Auc(F f) {
    double s = 0;
    for (const auto& x : mci_)
      for (const auto& y : nl_) s += f(x) > f(y) ? 1.0 : (f(x) == f(y) ? 0.5 : 0.0);
    return s / (static_cast<double>(mci_.size()) * nl_.size());
  }

  static Cohort* cohort_;
  static std::vector<Measures> mci_, nl_;
};
Cohort* SyntheticCohortMarkers::cohort_ = nullptr;
std::vector<Measures> SyntheticCohortMarkers::mci_;
std::vector<Measures> SyntheticCohortMarkers::nl_;

#define EXPECT_MCI_HIGHER(field)                                    \
  do {                                                              \
    auto [m, n] = Means([](const Measures& x) { return x.field; }); \
    EXPECT_GT(m, n) << #field << ": MCI " << m << " vs NL " << n;   \
  } while (false)
#define EXPECT_MCI_LOWER(field)                                     \
  do {                                                              \
    auto [m, n] = Means([](const Measures& x) { return x.field; }); \
    EXPECT_LT(m, n) << #field << ": MCI " << m << " vs NL " << n;   \
  } while (false)

TEST_F(SyntheticCohortMarkers, GroupsHaveTheDocumentedSizes) {
  EXPECT_EQ(mci_.size(), 102u);  // round(300 * 14/41)
  EXPECT_EQ(nl_.size(), 198u);
}
TEST_F(SyntheticCohortMarkers, MoreFillers) { EXPECT_MCI_HIGHER(filler); }
TEST_F(SyntheticCohortMarkers, LessUmRelativeToUh) { EXPECT_MCI_LOWER(um_share); }
TEST_F(SyntheticCohortMarkers, MorePauses) { EXPECT_MCI_HIGHER(pause); }
TEST_F(SyntheticCohortMarkers, MorePronouns) { EXPECT_MCI_HIGHER(pronoun); }
TEST_F(SyntheticCohortMarkers, MoreIndefiniteWords) { EXPECT_MCI_HIGHER(indefinite); }
TEST_F(SyntheticCohortMarkers, MoreIndefiniteWordsInPictureDescriptions) {
  EXPECT_MCI_HIGHER(picture_indefinite);
}
TEST_F(SyntheticCohortMarkers, MoreRepetitions) { EXPECT_MCI_HIGHER(repetition); }
TEST_F(SyntheticCohortMarkers, MoreSelfCorrections) { EXPECT_MCI_HIGHER(self_correction); }
TEST_F(SyntheticCohortMarkers, FewerNumbersAndDates) { EXPECT_MCI_LOWER(specific); }
TEST_F(SyntheticCohortMarkers, LowerMovingAverageTypeTokenRatio) { EXPECT_MCI_LOWER(mattr); }
TEST_F(SyntheticCohortMarkers, ShorterAnswersToRecallQuestions) { EXPECT_MCI_LOWER(recall_words); }
TEST_F(SyntheticCohortMarkers, MoreForgetting) { EXPECT_MCI_HIGHER(forget); }

TEST_F(SyntheticCohortMarkers, NoSingleMarkerSeparatesTheGroups) {
  // Participant-level AUCs stay in the range reported for real transcripts.
  const double aucs[] = {
      Auc([](const Measures& m) { return m.filler; }),
      1 - Auc([](const Measures& m) { return m.um_share; }),
      Auc([](const Measures& m) { return m.pronoun; }),
      Auc([](const Measures& m) { return m.indefinite; }),
      Auc([](const Measures& m) { return m.repetition; }),
      1 - Auc([](const Measures& m) { return m.specific; }),
      1 - Auc([](const Measures& m) { return m.mattr; }),
      1 - Auc([](const Measures& m) { return m.recall_words; }),
  };
  for (double a : aucs) {
    EXPECT_GT(a, 0.5);
    EXPECT_LT(a, 0.92);
  }
}

TEST_F(SyntheticCohortMarkers, SingleAnswersAreNotDiagnostic) {
  // Fillers: common in NL answers, often absent from MCI answers.
  double nl_with = 0, nl_all = 0, mci_without = 0, mci_all = 0;
  for (const auto& l : cohort_->lines) {
    if (l.speaker != Speaker::kParticipant) continue;
    bool filler = false;
    for (const auto& t : Tokens(l.text)) filler |= t == "uh" || t == "um" || t == "er" || t == "ah";
    if (cohort_->labels.at(l.participant) == Label::kNL) {
      nl_all += 1;
      nl_with += filler;
    } else {
      mci_all += 1;
      mci_without += !filler;
    }
  }
  EXPECT_GT(nl_with / nl_all, 0.2);
  EXPECT_GT(mci_without / mci_all, 0.2);

  // Verbosity: speakers differ more than the groups do.
  auto [m, n] = Means([](const Measures& x) { return x.recall_words; });
  double var = 0;
  for (const auto& x : nl_) var += (x.recall_words - n) * (x.recall_words - n);
  const double sd = std::sqrt(var / nl_.size());
  EXPECT_GT(sd, std::abs(m - n));
}

TEST_F(SyntheticCohortMarkers, EffectsAreLargerForRecallThanForGreetings) {
  // Filler + indefinite rates per answer type, MCI minus NL (pooled).
  static const std::unordered_set<std::string> kFillers = {"uh", "um", "er", "ah"};
  struct Pool {
    double marks = 0, words = 0;
  };
  std::map<std::pair<bool, bool>, Pool> pools;  // (high-weight question, MCI)
  std::string question;
  for (const auto& l : cohort_->lines) {
    if (l.speaker == Speaker::kInterviewer) {
      question = l.question_id;
      continue;
    }
    const bool greeting = question.starts_with("greetings.") || question == "goodbye" ||
                          question.starts_with("tech.hear_me") ||
                          question.starts_with("confirmation.");
    const bool recall = question == "activity_check.yesterday" ||
                        question.starts_with("occupation.") || question == "picture.what_see" ||
                        question == "activity_check.start_working";
    if (!greeting && !recall) continue;
    Pool& p = pools[{recall, cohort_->labels.at(l.participant) == Label::kMCI}];
    for (const auto& t : Tokens(l.text)) {
      p.words += 1;
      p.marks += kFillers.count(t) || t == "thing" || t == "stuff" || t == "something";
    }
  }
  auto rate = [&](bool recall, bool mci) {
    const Pool& p = pools[{recall, mci}];
    return p.marks / p.words;
  };
  const double recall_gap = rate(true, true) - rate(true, false);
  const double greeting_gap = rate(false, true) - rate(false, false);
  EXPECT_GT(recall_gap, 0.0);
  EXPECT_GT(recall_gap, greeting_gap);
}

}  // namespace
}  // namespace screener
