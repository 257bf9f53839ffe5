// The alt yield profile: the question weights permuted across categories,
// everything but the MCI participants' answers unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "models/cohort/synth_model.h"
#include "models/cohort/synthetic_cohort.h"
#include "tests/unit/test_paths.h"

namespace screener {
namespace {

const QuestionCatalogue& Shipped() {
  static const QuestionCatalogue cat = [] {
    auto c = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return c.ok() ? std::move(c).value() : QuestionCatalogue();
  }();
  return cat;
}

const synth::Model& ShippedModel() {
  static const synth::Model model = [] {
    auto m = synth::BuildModel(Shipped());
    EXPECT_TRUE(m.ok()) << m.status().ToString();
    return std::move(m).value();
  }();
  return model;
}

// The `n` question keys of highest weight under the profile (ties by key).
std::vector<std::string> Top(YieldProfile profile, std::size_t n) {
  const synth::Model& m = ShippedModel();
  std::vector<const synth::Intent*> v;
  for (const auto& in : m.intents)
    if (!in.src->key.starts_with("category:")) v.push_back(&in);
  std::sort(v.begin(), v.end(), [&](const synth::Intent* a, const synth::Intent* b) {
    const double wa = m.Weight(*a, profile), wb = m.Weight(*b, profile);
    return wa != wb ? wa > wb : a->src->key < b->src->key;
  });
  std::vector<std::string> out;
  for (std::size_t i = 0; i < n && i < v.size(); ++i) out.push_back(v[i]->src->key);
  return out;
}

struct Lines {
  std::vector<TranscriptLine> all;
  std::map<std::string, Label> labels;
  std::string truth;
  SynthSummary summary;
};

Lines Generate(YieldProfile profile) {
  SynthOptions o;
  o.participants = 120;
  o.seed = 11;
  o.with_question_ids = true;
  o.yield_profile = profile;
  Lines out;
  auto s = GenerateCohort(
      Shipped(), o, [&](const TranscriptLine& l) { out.all.push_back(l); }, &out.labels,
      &out.truth);
  EXPECT_TRUE(s.ok()) << s.status().ToString();
  if (s.ok()) out.summary = *s;
  return out;
}

TEST(SynthYieldProfile, AltPermutesTheWeightsAcrossCategories) {
  const synth::Model& m = ShippedModel();
  std::multiset<double> before, after;
  for (const auto& in : m.intents) {
    before.insert(in.weight);
    after.insert(in.alt_weight);
    const bool frame = in.topic == static_cast<int>(Category::kGreetings) ||
                       in.topic == static_cast<int>(Category::kGoodbye);
    if (frame || in.src->key.starts_with("category:")) {
      EXPECT_EQ(in.alt_weight, in.weight) << in.src->key;
    }
  }
  EXPECT_EQ(before, after);  // a permutation
  // Low yield becomes high yield and vice versa.
  for (const auto& key : Top(YieldProfile::kDefault, 10))
    for (const auto& in : m.intents)
      if (in.src->key == key) {
        EXPECT_LE(in.alt_weight, 0.3) << key;
      }
  for (const auto& key : Top(YieldProfile::kAlt, 10))
    for (const auto& in : m.intents)
      if (in.src->key == key) {
        EXPECT_LE(in.weight, 0.3) << key;
      }
}

// Frozen: the alt profile is documented (docs/synthetic-cohort.md) and must
// not be retuned; this pins its ten highest-weight questions.
TEST(SynthYieldProfile, AltProfileIsFrozen) {
  const std::vector<std::string> expected = {"confirmation.had_good_time",
                                             "tech.hear_me",
                                             "clarification.say_again",
                                             "confirmation.is_that_right",
                                             "confirmation.still_do",
                                             "confirmation.went_to_place",
                                             "tech.restart",
                                             "tech.with_computer",
                                             "unspecified.scheduling",
                                             "unspecified.tech"};
  EXPECT_EQ(Top(YieldProfile::kAlt, 10), expected);
}

TEST(SynthYieldProfile, AltKeepsParticipantsLabelsAndInterviews) {
  const Lines a = Generate(YieldProfile::kDefault), b = Generate(YieldProfile::kAlt);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.summary.conversations, b.summary.conversations);
  EXPECT_EQ(a.summary.question_turns, b.summary.question_turns);
  EXPECT_EQ(a.summary.min_turns_per_conversation, b.summary.min_turns_per_conversation);
  EXPECT_EQ(a.summary.max_turns_per_conversation, b.summary.max_turns_per_conversation);
  EXPECT_EQ(b.summary.yield_profile, YieldProfile::kAlt);
  ASSERT_EQ(a.all.size(), b.all.size());
  int mci_answers_changed = 0;
  for (std::size_t i = 0; i < a.all.size(); ++i) {
    const TranscriptLine &x = a.all[i], &y = b.all[i];
    ASSERT_EQ(x.conversation, y.conversation);
    ASSERT_EQ(x.turn, y.turn);
    if (x.speaker == Speaker::kInterviewer || a.labels.at(x.participant) == Label::kNL) {
      ASSERT_EQ(x.text, y.text) << x.conversation << " line " << x.turn;
      ASSERT_EQ(x.question_id, y.question_id);
    } else {
      mci_answers_changed += x.text != y.text;
    }
  }
  EXPECT_GT(mci_answers_changed, 1000);
  EXPECT_NE(b.truth.find("\"yield_profile\": \"alt\""), std::string::npos);
  EXPECT_EQ(a.truth.find("yield_profile"), std::string::npos);  // default output unchanged
}

// MCI/NL ratio of fillers and pauses per token in answers to `keys`.
double MarkerRatio(const Lines& c, const std::vector<std::string>& keys) {
  double tokens[2] = {0, 0}, marks[2] = {0, 0};
  std::string asked;
  for (const auto& l : c.all) {
    if (l.speaker == Speaker::kInterviewer) {
      asked = l.question_id;
      continue;
    }
    if (std::find(keys.begin(), keys.end(), asked) == keys.end()) continue;
    const int g = c.labels.at(l.participant) == Label::kMCI ? 1 : 0;
    std::size_t start = 0;
    while (start < l.text.size()) {
      std::size_t end = l.text.find(' ', start);
      if (end == std::string::npos) end = l.text.size();
      std::string w = l.text.substr(start, end - start);
      marks[g] += w.find("...") != std::string::npos;
      while (!w.empty() && (w.back() == ',' || w.back() == '.')) w.pop_back();
      marks[g] += w == "uh" || w == "um" || w == "er" || w == "ah";
      tokens[g] += 1;
      start = end + 1;
    }
  }
  return (marks[1] / tokens[1]) / (marks[0] / tokens[0]);
}

TEST(SynthYieldProfile, AltMovesTheSignalToOtherQuestions) {
  const auto high = Top(YieldProfile::kDefault, 10), low = Top(YieldProfile::kAlt, 10);
  const Lines a = Generate(YieldProfile::kDefault), b = Generate(YieldProfile::kAlt);
  const double a_high = MarkerRatio(a, high), a_low = MarkerRatio(a, low);
  const double b_high = MarkerRatio(b, high), b_low = MarkerRatio(b, low);
  // Default: the high-weight questions separate the groups, the low ones
  // barely; alt: the other way round.
  EXPECT_GT(a_high, a_low + 0.1) << "default: high " << a_high << ", low " << a_low;
  EXPECT_GT(b_low, b_high + 0.1) << "alt: high " << b_high << ", low " << b_low;
  EXPECT_GT(b_low, a_low + 0.1);
  EXPECT_LT(b_high, a_high - 0.1);
  std::printf("MCI/NL filler+pause ratio: default high %.3f low %.3f; alt high %.3f low %.3f\n",
              a_high, a_low, b_high, b_low);
}

}  // namespace
}  // namespace screener
