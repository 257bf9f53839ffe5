// Rendering of evaluation documents (Markdown here; HTML in report_eval_html.cpp).
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "models/eval/report.h"
#include "models/eval/report_util.h"

namespace screener {
namespace {

std::string Pm(const nlohmann::json& m) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f ± %.3f", m.at("mean").get<double>(),
                m.at("sd").get<double>());
  return buf;
}

}  // namespace

Result<std::string> RenderEvaluationMarkdown(const std::string& results_json) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(results_json);
  } catch (const std::exception& e) {
    return Status::InvalidArgument(std::string("evaluation results: not JSON: ") + e.what());
  }
  try {
    if (doc.at("format").get<std::string>() != "screener.evaluation/1")
      return Status::InvalidArgument("not an evaluation document (format " +
                                     doc.at("format").dump() + ")");
    std::ostringstream o;
    o << "## Agent evaluation\n\n"
      << doc.at("participants").get<int>() << " participants (" << doc.at("mci").get<int>()
      << " MCI), " << doc.at("splits").at("count").get<int>() << " stratified splits, encoder `"
      << doc.at("encoder_id").get<std::string>() << "`, classifier `"
      << doc.at("options").at("classifier").get<std::string>() << "`, profile `"
      << doc.at("options").at("profile").get<std::string>() << "`, masking `"
      << doc.at("options").at("dqn").at("masking").get<std::string>() << "`.\n\n";
    std::string current;
    for (const auto& r : doc.at("rows")) {
      const std::string p = r.at("policy").get<std::string>();
      if (p != current) {
        current = p;
        o << "\n### "
          << (report_internal::PolicyTitle(p) ? report_internal::PolicyTitle(p) : p.c_str())
          << "\n\n| k | AUC | Sensitivity | Specificity | F1 |\n"
          << "|---|---|---|---|---|\n";
      }
      o << "| " << (p == "corpus_all" ? std::string("all") : std::to_string(r.at("k").get<int>()))
        << " | " << Pm(r.at("auc")) << " | " << Pm(r.at("sensitivity")) << " | "
        << Pm(r.at("specificity")) << " | " << Pm(r.at("f1")) << " |\n";
    }
    const auto& se = doc.at("simulator_evaluation");
    char buf[512];
    std::snprintf(
        buf, sizeof buf,
        "\n### User simulators (last conversation held out)\n\n"
        "%d participants evaluated (%d with one conversation skipped). Per-turn MSE "
        "%.4f ± %.4f (median %.4f); per-question-mean baseline %.4f ± %.4f; MSE / "
        "target variance %.3f; MSE / baseline %.3f; held-out turns whose question the "
        "participant never answered in training: %.1f%%.\n",
        se.at("participants_evaluated").get<int>(), se.at("skipped_single_conversation").get<int>(),
        se.at("mse").at("mean").get<double>(), se.at("mse").at("sd").get<double>(),
        se.at("median_mse").get<double>(), se.at("baseline_mse").at("mean").get<double>(),
        se.at("baseline_mse").at("sd").get<double>(), se.at("relative_to_variance").get<double>(),
        se.at("relative_to_baseline").get<double>(),
        100 * se.at("unseen_question_share").at("mean").get<double>());
    o << buf;
    const auto& pol = doc.at("policy");
    std::snprintf(buf, sizeof buf,
                  "\n### Policy (T=%d agent on test participants)\n\n%d episodes, mean length "
                  "%.1f questions, goodbye before the budget in %d (%.1f%%); %.1f%% of asked "
                  "questions were never answered by that participant in the corpus.\n\n",
                  pol.at("budget").get<int>(), pol.at("episodes").get<int>(),
                  pol.at("mean_length").get<double>(), pol.at("goodbye_early").get<int>(),
                  100 * pol.at("goodbye_early_rate").get<double>(),
                  100 * pol.at("unseen_question_rate").get<double>());
    o << buf << "| Turns | Most frequent questions (count) |\n|---|---|\n";
    auto list = [](const nlohmann::json& arr) {
      std::string s;
      for (const auto& q : arr) {
        if (!s.empty()) s += "; ";
        s += q.at("question").get<std::string>() + " (" + std::to_string(q.at("count").get<int>()) +
             ")";
      }
      return s.empty() ? std::string("—") : s;
    };
    for (const auto& w : pol.at("windows"))
      o << "| " << w.at("turns").get<std::string>() << " | " << list(w.at("top")) << " |\n";
    o << "| last 15, top 10 | " << list(pol.at("last15_top10")) << " |\n";
    return o.str();
  } catch (const nlohmann::json::exception& e) {
    return Status::InvalidArgument(std::string("evaluation results: missing or mistyped field: ") +
                                   e.what());
  }
}

}  // namespace screener
