// Rendering of evaluation documents (Markdown here; HTML in report_eval_html.cpp).
#include <cstdio>
#include <sstream>

#include "models/eval/report.h"
#include "models/eval/report_util.h"

namespace screener {
namespace {

std::string Pm(const MeanSdStat& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", m.mean, m.sd);
  return buf;
}

void WriteHeader(const EvaluationResult& e, std::ostringstream& o) {
  o << "## Agent evaluation\n\n"
    << e.participants << " participants (" << e.mci << " MCI), " << e.split_count
    << " stratified splits, encoder `" << e.encoder_id << "`, classifier `" << e.options.classifier
    << "`, profile `" << e.options.profile << "`, masking `" << e.options.masking << "`.\n\n";
}

void WriteRowTables(const EvaluationResult& e, std::ostringstream& o) {
  std::string current;
  for (const EvaluationRow& r : e.rows) {
    if (r.policy != current) {
      current = r.policy;
      const char* title = report_internal::PolicyTitle(r.policy);
      o << "\n### " << (title ? title : r.policy.c_str())
        << "\n\n| k | AUC | Sensitivity | Specificity | F1 |\n"
        << "|---|---|---|---|---|\n";
    }
    o << "| " << (r.policy == "corpus_all" ? std::string("all") : std::to_string(r.k)) << " | "
      << Pm(r.auc) << " | " << Pm(r.sensitivity) << " | " << Pm(r.specificity) << " | " << Pm(r.f1)
      << " |\n";
  }
}

void WriteSimulators(const SimulatorEvaluation& se, std::ostringstream& o) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\n### User simulators (last conversation held out)\n\n"
                "%d participants evaluated (%d with one conversation skipped). Per-turn MSE "
                "%.4f ± %.4f (median %.4f); per-question-mean baseline %.4f ± %.4f; MSE / "
                "target variance %.3f; MSE / baseline %.3f; held-out turns whose question the "
                "participant never answered in training: %.1f%%.\n",
                static_cast<int>(se.participants_evaluated), se.skipped_single_conversation,
                se.mse.mean, se.mse.sd, se.median_mse, se.baseline_mse.mean, se.baseline_mse.sd,
                se.relative_to_variance, se.relative_to_baseline,
                100 * se.unseen_question_share.mean);
  o << buf;
}

std::string QuestionList(const std::vector<QuestionCount>& counts) {
  std::string s;
  for (const QuestionCount& q : counts) {
    if (!s.empty()) s += "; ";
    s += q.question + " (" + std::to_string(q.count) + ")";
  }
  return s.empty() ? std::string("—") : s;
}

void WritePolicy(const PolicySummary& pol, std::ostringstream& o) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "\n### Policy (T=%d agent on test participants)\n\n%d episodes, mean length "
                "%.1f questions, goodbye before the budget in %d (%.1f%%); %.1f%% of asked "
                "questions were never answered by that participant in the corpus.\n\n",
                pol.budget, static_cast<int>(pol.episodes), pol.mean_length, pol.goodbye_early,
                100 * pol.goodbye_early_rate, 100 * pol.unseen_question_rate);
  o << buf << "| Turns | Most frequent questions (count) |\n|---|---|\n";
  for (const TurnWindow& w : pol.windows)
    o << "| " << w.turns << " | " << QuestionList(w.top) << " |\n";
  o << "| last 15, top 10 | " << QuestionList(pol.last15_top10) << " |\n";
}

}  // namespace

std::string RenderEvaluationMarkdown(const EvaluationResult& result) {
  std::ostringstream o;
  WriteHeader(result, o);
  WriteRowTables(result, o);
  WriteSimulators(result.simulator_evaluation, o);
  WritePolicy(result.policy, o);
  return o.str();
}

}  // namespace screener
