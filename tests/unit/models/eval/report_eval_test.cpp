#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "models/eval/report.h"

namespace screener {
namespace {

using ojson = nlohmann::ordered_json;
using ::testing::HasSubstr;
using ::testing::Not;

int Count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (std::size_t p = haystack.find(needle); p != std::string::npos;
       p = haystack.find(needle, p + needle.size()))
    ++n;
  return n;
}

// The page and the Markdown of a document's text, through FromJson as
// `screener-lab report` does.
Result<std::string> Html(const std::string& text) {
  SCREENER_ASSIGN_OR_RETURN(EvaluationResult r, EvaluationResult::FromJson(text));
  return RenderEvaluationHtml(r);
}
Result<std::string> Markdown(const std::string& text) {
  SCREENER_ASSIGN_OR_RETURN(EvaluationResult r, EvaluationResult::FromJson(text));
  return RenderEvaluationMarkdown(r);
}

ojson Metric(double mean, double sd) { return {{"mean", mean}, {"sd", sd}}; }

ojson Row(const std::string& policy, int k, double auc) {
  return {{"policy", policy},
          {"k", k},
          {"auc", Metric(auc, 0.05)},
          {"sensitivity", Metric(0.7, 0.1)},
          {"specificity", Metric(0.8, 0.1)},
          {"f1", Metric(0.72, 0.08)},
          {"per_split_auc", {auc - 0.05, auc + 0.05}}};
}

ojson Question(const std::string& id, int count) {
  return {
      {"question", id}, {"category", "social"}, {"text", "a <b>question</b>?"}, {"count", count}};
}

// A small evaluation document shaped like RunEvaluation's, with a hostile
// question id and encoder id.
ojson Document() {
  ojson d;
  d["format"] = "screener.evaluation/1";
  d["versions"] = {
      {"screener", "0.1.0"}, {"libtorch", "1.13.0"}, {"liblinear", 230}, {"compiler", "12.2.0"}};
  d["corpus_sha256"] = std::string(64, 'a');
  d["catalogue_sha256"] = std::string(64, 'b');
  d["encoder_id"] = "lexical/v1/<x>&y";
  d["options"] = {{"profile", "quick"},
                  {"encoder", "lexical"},
                  {"classifier", "lr_l1"},
                  {"dqn", {{"masking", "additive"}}}};
  d["splits"] = {{"count", 2}, {"test_fraction", 0.35}, {"seed", 7}};
  d["ks"] = {1, 3, 5};
  d["rl_budgets"] = {3, 5};
  d["participants"] = 12;
  d["mci"] = 5;
  d["unlabelled_skipped"] = 0;
  ojson pp = ojson::array();
  for (int i = 0; i < 12; ++i)
    pp.push_back({{"participant", "S" + std::to_string(i)},
                  {"label", i < 5 ? "MCI" : "NL"},
                  {"heldout_turns", 30},
                  {"mse", 0.6 + 0.05 * i},
                  {"baseline_mse", 1.1},
                  {"unseen_share", 0.3}});
  d["simulator_evaluation"] = {{"participants_evaluated", 12},
                               {"skipped_single_conversation", 0},
                               {"mse", Metric(0.875, 0.18)},
                               {"median_mse", 0.9},
                               {"baseline_mse", Metric(1.1, 0.2)},
                               {"target_variance", 1.0},
                               {"relative_to_variance", 0.875},
                               {"relative_to_baseline", 0.795},
                               {"unseen_question_share", Metric(0.3, 0.1)},
                               {"per_participant", pp}};
  d["simulators"] = ojson::array();
  ojson rows = ojson::array();
  rows.push_back(Row("corpus_all", 0, 0.9));
  for (const char* p : {"corpus", "pi", "pi_real", "random", "ranked"})
    for (int k : {1, 3, 5}) rows.push_back(Row(p, k, 0.6 + 0.05 * k));
  for (int k : {3, 5}) rows.push_back(Row("rl_T", k, 0.7));
  d["rows"] = rows;
  d["policy"] = {{"windows",
                  {{{"turns", "1-5"}, {"top", {Question("<script>alert(1)</script>", 9)}}},
                   {{"turns", "6-10"}, {"top", ojson::array()}},
                   {{"turns", "11-15"}, {"top", ojson::array()}},
                   {{"turns", "16-20"}, {"top", ojson::array()}}}},
                 {"last15_top10", {Question("social.familiar_faces", 4)}},
                 {"budget", 5},
                 {"episodes", 8},
                 {"goodbye_early", 2},
                 {"goodbye_early_rate", 0.25},
                 {"mean_length", 4.5},
                 {"unseen_question_rate", 0.125}};
  d["ranked_order_split0_top10"] = {{{"question", "clarification.what_mean"}, {"auc", 0.8}}};
  d["training"] = {{{"split", 0},
                    {"budget", 5},
                    {"pretrain_transitions", 10},
                    {"episodes", 48},
                    {"steps", 200},
                    {"updates", 300},
                    {"seconds", 0.5},
                    {"steps_per_second", 400.0},
                    {"final_mean_return", 512.5},
                    {"final_accuracy", 0.75},
                    {"mean_loss_last", 1.5}}};
  d["seconds"] = 3.5;
  return d;
}

TEST(RenderEvaluationHtmlTest, ChartHasOneLinePerPolicyAndAReferenceLine) {
  auto html = Html(Document().dump());
  ASSERT_TRUE(html.ok()) << html.status().message();
  EXPECT_THAT(*html, HasSubstr("aria-label=\"AUC vs number of questions k\""));
  EXPECT_EQ(Count(*html, "<polyline"), 6);
  for (const char* p : {"corpus", "rl_T", "pi", "pi_real", "random", "ranked"}) {
    const std::string attr = std::string("data-policy=\"") + p + "\"";
    EXPECT_THAT(*html, HasSubstr("<polyline class=\"auc-line\" " + attr)) << p;
    EXPECT_THAT(*html, HasSubstr("<polygon class=\"band\" " + attr)) << p;
  }
  EXPECT_EQ(Count(*html, "<polygon class=\"band\""), 6);
  EXPECT_THAT(*html, HasSubstr("class=\"reference\""));
  EXPECT_THAT(*html, HasSubstr("stroke-dasharray"));
  EXPECT_THAT(*html, HasSubstr("number of questions k"));
}

TEST(RenderEvaluationHtmlTest, HistogramSummaryAndTables) {
  auto html = Html(Document().dump());
  ASSERT_TRUE(html.ok()) << html.status().message();
  EXPECT_EQ(Count(*html, "<svg"), 2);
  EXPECT_THAT(*html, HasSubstr("class=\"mse-histogram\""));
  EXPECT_EQ(Count(*html, "<rect class=\"bin\""), 10);
  EXPECT_THAT(*html, HasSubstr("<line class=\"mean\""));
  EXPECT_THAT(*html, HasSubstr("mean 0.875"));
  EXPECT_THAT(*html, HasSubstr("0.795"));  // relative_to_baseline
  // Rows grouped by policy, as in the Markdown: 7 tables, 18 data rows.
  EXPECT_EQ(Count(*html, "<table class=\"rows\""), 7);
  EXPECT_THAT(*html, HasSubstr("<td>all</td>"));
  EXPECT_THAT(*html, HasSubstr("0.900 &plusmn; 0.050"));
  // Provenance, policy and training tables.
  EXPECT_THAT(*html, HasSubstr("aaaaaaaaaaaa…"));
  EXPECT_THAT(*html, HasSubstr("additive"));
  EXPECT_THAT(*html, HasSubstr("liblinear 230"));
  EXPECT_THAT(*html, HasSubstr("16-20"));
  EXPECT_THAT(*html, HasSubstr("social.familiar_faces"));
  EXPECT_THAT(*html, HasSubstr("clarification.what_mean"));
  EXPECT_THAT(*html, HasSubstr("25.0%"));         // goodbye_early_rate
  EXPECT_THAT(*html, HasSubstr("<td>400</td>"));  // steps/s
  EXPECT_THAT(*html, HasSubstr("512.5"));
  // Self-contained.
  EXPECT_THAT(*html, Not(HasSubstr("src=")));
  EXPECT_THAT(*html, Not(HasSubstr("href=")));
}

TEST(RenderEvaluationHtmlTest, EscapesEveryDocumentString) {
  auto html = Html(Document().dump());
  ASSERT_TRUE(html.ok()) << html.status().message();
  EXPECT_THAT(*html, Not(HasSubstr("<script")));
  EXPECT_THAT(*html, HasSubstr("&lt;script&gt;alert(1)&lt;/script&gt;"));
  EXPECT_THAT(*html, Not(HasSubstr("<b>question")));
  EXPECT_THAT(*html, HasSubstr("lexical/v1/&lt;x&gt;&amp;y"));
}

TEST(RenderEvaluationHtmlTest, MissingOrMistypedFieldIsNamed) {
  ojson d = Document();
  d.erase("rows");
  auto r = Html(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("rows"));

  d = Document();
  d["simulator_evaluation"]["mse"]["mean"] = "low";
  r = Html(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("simulator_evaluation.mse.mean"));

  d = Document();
  d["rows"][2].erase("auc");
  r = Html(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.status().message(), HasSubstr("rows[2].auc"));

  d = Document();
  d["format"] = "screener-baselines";
  r = Html(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("not an evaluation document"));

  r = Html("{not json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

TEST(RenderEvaluationHtmlTest, NoParticipantsEvaluatedStillRenders) {
  ojson d = Document();
  d["simulator_evaluation"]["per_participant"] = ojson::array();
  auto html = Html(d.dump());
  ASSERT_TRUE(html.ok()) << html.status().message();
  EXPECT_EQ(Count(*html, "<svg"), 1);
  EXPECT_THAT(*html, HasSubstr("No participant evaluated"));
}

TEST(EvaluationResultTest, ToJsonOfFromJsonGivesTheSameDocument) {
  ojson d = Document();
  d["options"] = {{"profile", "quick"},
                  {"encoder", "lexical"},
                  {"classifier", "lr_l1"},
                  {"dqn", {{"hidden", 8}, {"masking", "additive"}}}};
  const std::string text = d.dump(2) + "\n";
  auto r = EvaluationResult::FromJson(text);
  ASSERT_TRUE(r.ok()) << r.status().message();
  EXPECT_EQ(r->ToJson(), text);
  EXPECT_EQ(r->options.masking, "additive");
  EXPECT_EQ(r->policy.windows.size(), 4u);
}

TEST(RenderEvaluationMarkdownTest, TablesPerPolicy) {
  auto md = Markdown(Document().dump());
  ASSERT_TRUE(md.ok()) << md.status().message();
  EXPECT_THAT(*md, HasSubstr("## Agent evaluation"));
  EXPECT_EQ(Count(*md, "| k | AUC | Sensitivity | Specificity | F1 |"), 7);
  EXPECT_THAT(*md, HasSubstr("### Corpus, all turns"));
  EXPECT_THAT(*md, HasSubstr("| all | 0.900 ± 0.050 |"));
  EXPECT_THAT(*md, HasSubstr("### User simulators"));
  EXPECT_THAT(*md, HasSubstr("| 16-20 | — |"));
  EXPECT_THAT(*md, HasSubstr("social.familiar_faces (4)"));
}

TEST(RenderEvaluationMarkdownTest, MissingRowsIsNamed) {
  ojson d = Document();
  d.erase("rows");
  auto r = Markdown(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(r.status().message(), HasSubstr("rows"));

  d = Document();
  d["format"] = "screener-baselines";
  r = Markdown(d.dump());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace screener
