#include "models/cohort/synthetic_panel.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <vector>

#include "tests/unit/test_paths.h"

namespace screener {
namespace {

using ::testing::HasSubstr;

const QuestionCatalogue& PanelCatalogue() {
  static const QuestionCatalogue cat = [] {
    auto c = QuestionCatalogue::Load(testing::SourcePath("schema/questions.json"));
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return c.ok() ? std::move(c).value() : QuestionCatalogue();
  }();
  return cat;
}

std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> out;
  std::string w;
  for (char ch : text + " ") {
    if (ch == ' ') {
      while (!w.empty() && (w.back() == ',' || w.back() == '.' || w.back() == '?')) w.pop_back();
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w.push_back(ch);
    }
  }
  return out;
}

SyntheticPanel MustFresh(std::uint64_t seed, int count, double fraction = 14.0 / 41.0) {
  SynthOptions o;
  o.mci_fraction = fraction;
  auto p = SyntheticPanel::Fresh(PanelCatalogue(), o, seed, count);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return std::move(p).value();
}

TEST(SyntheticPanel, CohortPanelHasTheCohortsIdsAndLabels) {
  SynthOptions o;
  std::map<std::string, Label> labels;
  ASSERT_TRUE(GenerateCohort(PanelCatalogue(), o, {}, &labels, nullptr).ok());
  auto panel = SyntheticPanel::FromCohort(PanelCatalogue(), o);
  ASSERT_TRUE(panel.ok()) << panel.status().ToString();
  ASSERT_EQ(panel->ids().size(), labels.size());
  for (const auto& id : panel->ids()) EXPECT_EQ(*panel->LabelOf(id), labels.at(id)) << id;
}

TEST(SyntheticPanel, AnswersAreDeterministicPerParticipantQuestionAndTurn) {
  SynthOptions o;
  auto a = SyntheticPanel::FromCohort(PanelCatalogue(), o);
  auto b = SyntheticPanel::FromCohort(PanelCatalogue(), o);
  ASSERT_TRUE(a.ok() && b.ok());
  // Asking other questions first (another policy) does not change an answer.
  (void)b->Answer("S002", "pets.have_pets", 3);
  (void)b->Answer("S003", "activity_check.yesterday", 5);
  for (int turn : {1, 5, 9}) {
    auto x = a->Answer("S003", "activity_check.yesterday", turn);
    auto y = b->Answer("S003", "activity_check.yesterday", turn);
    ASSERT_TRUE(x.ok() && y.ok());
    EXPECT_EQ(x->answer, y->answer);
    EXPECT_EQ(x->question_text, y->question_text);
  }
  std::set<std::string> answers;
  for (int turn = 1; turn <= 10; ++turn)
    answers.insert(a->Answer("S003", "activity_check.yesterday", turn)->answer);
  EXPECT_GE(answers.size(), 9u);  // a fresh draw per turn
  EXPECT_NE(a->Answer("S003", "activity_check.yesterday", 4)->answer,
            a->Answer("S004", "activity_check.yesterday", 4)->answer);
}

TEST(SyntheticPanel, AnswersLookLikeTheCorpusAnswersToTheQuestion) {
  SynthOptions o;
  o.with_question_ids = true;
  std::map<std::string, std::set<std::string>> vocab;  // question -> words of its corpus answers
  std::string asked;
  ASSERT_TRUE(GenerateCohort(
                  PanelCatalogue(), o,
                  [&](const TranscriptLine& l) {
                    if (l.speaker == Speaker::kInterviewer) asked = l.question_id;
                    if (l.speaker == Speaker::kParticipant)
                      for (auto& w : Words(l.text)) vocab[asked].insert(w);
                  },
                  nullptr, nullptr)
                  .ok());
  const SyntheticPanel panel = MustFresh(99, 40);
  for (const std::string q : {"activity_check.yesterday", "pets.have_pets", "picture.what_see"}) {
    double own = 0, other = 0, n = 0;
    for (const auto& id : panel.ids()) {
      auto r = panel.Answer(id, q, 7);
      ASSERT_TRUE(r.ok()) << r.status().ToString();
      const auto words = Words(r->answer);
      EXPECT_GE(words.size(), 4u) << r->answer;
      EXPECT_LE(words.size(), 82u) << r->answer;
      for (const auto& w : words) {
        own += vocab[q].count(w);
        other += vocab["tech.hear_me"].count(w);
        n += 1;
      }
    }
    EXPECT_GT(own / n, 0.9) << q;
    EXPECT_GT(own / n, other / n + 0.15) << q;
  }
}

TEST(SyntheticPanel, MciAndNlDifferInTheMarkerRates) {
  const SyntheticPanel panel = MustFresh(5, 80);
  double tokens[2] = {0, 0}, marks[2] = {0, 0};
  for (const auto& id : panel.ids()) {
    const int g = *panel.LabelOf(id) == Label::kMCI ? 1 : 0;
    for (int turn = 1; turn <= 12; ++turn) {
      for (const auto& w : Words(panel.Answer(id, "activity_check.yesterday", turn)->answer)) {
        marks[g] += w == "uh" || w == "um" || w == "er" || w == "ah";
        marks[g] += w.find("...") != std::string::npos;
        tokens[g] += 1;
      }
    }
  }
  const double mci = marks[1] / tokens[1], nl = marks[0] / tokens[0];
  EXPECT_GT(mci, 1.2 * nl) << "fillers and pauses per word: MCI " << mci << ", NL " << nl;
}

TEST(SyntheticPanel, FreshLabelsFollowTheMciFraction) {
  for (double f : {0.0, 0.3, 1.0}) {
    const SyntheticPanel panel = MustFresh(17, 200, f);
    int mci = 0;
    for (const auto& id : panel.ids()) mci += *panel.LabelOf(id) == Label::kMCI;
    EXPECT_EQ(mci, static_cast<int>(std::lround(200 * f))) << f;
  }
  const SyntheticPanel a = MustFresh(17, 50), b = MustFresh(18, 50);
  EXPECT_EQ(a.ids().front(), "F001");
  EXPECT_NE(a.Answer("F001", "occupation.what_work", 2)->answer,
            b.Answer("F001", "occupation.what_work", 2)->answer);
}

TEST(SyntheticPanel, BadRequestsFailClearly) {
  const SyntheticPanel panel = MustFresh(1, 3);
  auto r = panel.Answer("S999", "pets.have_pets", 1);
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(r.status().message(), HasSubstr("no participant 'S999'"));
  r = panel.Answer("F001", "pets.no_such_question", 1);
  EXPECT_EQ(r.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(r.status().message(), HasSubstr("no question 'pets.no_such_question'"));
  EXPECT_EQ(panel.Answer("F001", "pets.have_pets", -1).status().code(),
            StatusCode::kInvalidArgument);
  SynthOptions o;
  EXPECT_EQ(SyntheticPanel::Fresh(PanelCatalogue(), o, 1, 0).status().code(),
            StatusCode::kInvalidArgument);
  o.mci_fraction = 2.0;
  EXPECT_EQ(SyntheticPanel::FromCohort(PanelCatalogue(), o).status().code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
