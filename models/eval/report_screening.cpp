#include "models/eval/report_screening.h"

#include <algorithm>
#include <map>

#include "models/eval/report_util.h"

namespace screener {
namespace {

using report_internal::Fmt;
using report_internal::HtmlEscape;
using report_internal::kPalette;

std::string F3(double v) { return Fmt("%.3f", v); }
std::string WholePct(double v) { return Fmt("%.0f%%", 100 * v); }

const ScreeningRow* FindRow(const ScreeningEvaluation& e, const std::string& policy, int k) {
  for (const ScreeningRow& r : e.rows)
    if (r.policy == policy && r.k == k) return &r;
  return nullptr;
}

// A Markdown table: header cells, then rows of cells.
std::string Table(const std::vector<std::string>& header,
                  const std::vector<std::vector<std::string>>& rows) {
  std::string s = "|";
  for (const std::string& h : header) s += " " + h + " |";
  s += "\n|";
  for (std::size_t i = 0; i < header.size(); ++i) s += "---|";
  s += "\n";
  for (const auto& r : rows) {
    s += "|";
    for (const std::string& c : r) s += " " + c + " |";
    s += "\n";
  }
  return s;
}

std::string Heading(const ScreeningEvaluation& e) {
  return "# Screening evaluation: " + e.protocol + " protocol\n\nRespondent: " + e.respondent +
         ". " + std::to_string(e.participants) + " participants (" + std::to_string(e.mci) +
         " MCI), " + std::to_string(e.split_count) + " splits, " +
         std::to_string(e.test_people_per_split) +
         " test people per split, budget T = " + std::to_string(e.budget) + ", " +
         Fmt("%.0f s.\n\n", e.seconds);
}

// One table per metric: a row per k, a column per policy.
std::string MetricTable(const ScreeningEvaluation& e, const std::string& title,
                        std::string (*cell)(const ScreeningRow&)) {
  std::vector<std::string> header = {"k"};
  header.insert(header.end(), e.policies.begin(), e.policies.end());
  std::vector<std::vector<std::string>> rows;
  for (int k : e.ks) {
    std::vector<std::string> r = {std::to_string(k)};
    for (const std::string& p : e.policies) {
      const ScreeningRow* row = FindRow(e, p, k);
      r.push_back(row ? cell(*row) : "");
    }
    rows.push_back(r);
  }
  return "## " + title + "\n\n" + Table(header, rows) + "\n";
}

std::string AucCell(const ScreeningRow& r) { return Fmt("%.3f ± %.3f", r.auc.mean, r.auc.sd); }
std::string SkillCell(const ScreeningRow& r) {
  return Fmt("%.3f / %.3f", r.pooled_brier, r.brier_skill);
}
std::string EceCell(const ScreeningRow& r) { return F3(r.ece); }
std::string OutlookCell(const ScreeningRow& r) {
  return r.outlook_coverage < 0 ? "" : WholePct(r.outlook_coverage);
}

std::string PairedTable(const ScreeningEvaluation& e) {
  std::vector<std::vector<std::string>> rows;
  for (const PairedDifference& d : e.paired)
    rows.push_back({d.a + " − " + d.b, std::to_string(d.k),
                    Fmt("%+.3f ± %.3f", d.difference.mean, d.difference.sd),
                    std::to_string(d.positive) + "/" + std::to_string(d.splits)});
  return "## Paired AUC differences per split\n\n" +
         Table({"pair", "k", "mean ± sd", "splits > 0"}, rows) + "\n";
}

std::string StopTable(const ScreeningEvaluation& e) {
  std::vector<std::vector<std::string>> rows;
  for (const StopOutcome& s : e.stops)
    rows.push_back({s.policy, WholePct(s.advised_share), WholePct(s.advised_5_early_share),
                    Fmt("%.1f", s.mean_questions), Fmt("%.1f", s.questions_saved),
                    F3(s.advised_accuracy_at_stop) + " / " + F3(s.advised_accuracy_at_budget),
                    F3(s.accuracy_with_stops) + " / " + F3(s.accuracy_at_budget),
                    F3(s.auc_with_stops), F3(s.ranked_auc_at_mean_questions)});
  std::string rules;
  for (const std::string& policy : e.policies) {
    std::string line;
    for (const SplitStopRule& r : e.stop_rules)
      if (r.policy == policy)
        line += (line.empty() ? "" : ", ") +
                (r.min_answers > 0 ? Fmt("%.2f", r.confidence) + "@" + std::to_string(r.min_answers)
                                   : std::string("never"));
    rules += "- " + policy + ": " + line + "\n";
  }
  return "## Early stops (rule fitted per split and policy on the training side)\n\nRules per "
         "split (confidence@min answers; a selection candidate's on its own held-out paths, "
         "others' on random orders):\n\n" +
         rules + "\n" +
         Table(
             {"policy", "advised", "≥5 early", "questions", "saved", "advised: acc at stop / at T",
              "all: acc with stops / at T", "AUC with stops", "ranked AUC at as many questions"},
             rows) +
         "\n";
}

std::string SelectionSection(const ScreeningEvaluation& e) {
  if (e.selections.empty()) return "";
  std::vector<std::vector<std::string>> rows;
  for (const SplitSelection& s : e.selections) {
    std::string scores;
    for (const PolicyScore& p : s.selection.scores)
      scores += (scores.empty() ? "" : ", ") + p.policy + " " + F3(p.auc);
    rows.push_back({std::to_string(s.split), s.selection.policy, scores});
  }
  return "## The served policy per split\n\nChosen on the split's training people only (" +
         e.selections.front().selection.protocol + " protocol, " +
         std::to_string(e.selections.front().selection.folds) + " folds, AUC after " +
         std::to_string(e.selections.front().selection.k) + " questions):\n\n" +
         Table({"split", "served", "training-side AUC"}, rows) + "\n";
}

std::string YieldSection(const ScreeningEvaluation& e) {
  if (e.yield.yield_profile.empty()) return "";
  std::vector<std::vector<std::string>> rows;
  for (const auto& [policy, rho] : e.yield.spearman) rows.push_back({policy, F3(rho)});
  return "## Learned yield (" + e.yield.yield_profile +
         " profile)\n\nSpearman correlation of how often a question is asked in turns 1-5 with "
         "the generator's weight for it:\n\n" +
         Table({"policy", "Spearman"}, rows) + "\n";
}

}  // namespace

std::string RenderScreeningMarkdown(const ScreeningEvaluation& e) {
  return Heading(e) + MetricTable(e, "AUC (mean ± sd over splits)", AucCell) +
         MetricTable(e, "Brier score / Brier skill vs the base rate (pooled)", SkillCell) +
         MetricTable(e, "Expected calibration error (pooled, 10 bins)", EceCell) +
         MetricTable(e,
                     "Outlook coverage: final P(MCI) within the 80% range given after k "
                     "questions",
                     OutlookCell) +
         PairedTable(e) + StopTable(e) + SelectionSection(e) + YieldSection(e);
}

}  // namespace screener
