#include "models/eval/screening_result.h"

#include <nlohmann/json.hpp>

namespace screener {
namespace {

using Json = nlohmann::ordered_json;

Json MeanSd(const MeanSdStat& s) { return Json{{"mean", s.mean}, {"sd", s.sd}}; }

Json RowJson(const ScreeningRow& r) {
  return Json{{"policy", r.policy},
              {"k", r.k},
              {"auc", MeanSd(r.auc)},
              {"sensitivity", MeanSd(r.sensitivity)},
              {"specificity", MeanSd(r.specificity)},
              {"accuracy", MeanSd(r.accuracy)},
              {"brier", MeanSd(r.brier)},
              {"per_split_auc", r.per_split_auc},
              {"mean_questions", r.mean_questions},
              {"pooled_brier", r.pooled_brier},
              {"base_rate_brier", r.base_brier},
              {"brier_skill", r.brier_skill},
              {"ece", r.ece},
              {"outlook_coverage", r.outlook_coverage < 0 ? Json() : Json(r.outlook_coverage)},
              {"interviews", r.interviews}};
}

Json PairedJson(const PairedDifference& d) {
  return Json{{"a", d.a},
              {"b", d.b},
              {"k", d.k},
              {"auc_difference", MeanSd(d.difference)},
              {"positive_splits", d.positive},
              {"splits", d.splits}};
}

Json ReliabilityJson(const Reliability& r) {
  Json bins = Json::array();
  for (const ReliabilityBin& b : r.bins)
    bins.push_back(Json{{"lower", b.lower},
                        {"upper", b.upper},
                        {"mean_p", b.mean_p},
                        {"mci_rate", b.mci_rate},
                        {"count", b.count}});
  return Json{{"policy", r.policy}, {"k", r.k}, {"bins", bins}};
}

Json StopJson(const StopOutcome& s) {
  return Json{{"policy", s.policy},
              {"sessions", s.sessions},
              {"advised", s.advised},
              {"advised_share", s.advised_share},
              {"advised_5_early_share", s.advised_5_early_share},
              {"mean_questions", s.mean_questions},
              {"questions_saved", s.questions_saved},
              {"advised_accuracy_at_stop", s.advised_accuracy_at_stop},
              {"advised_accuracy_at_budget", s.advised_accuracy_at_budget},
              {"accuracy_with_stops", s.accuracy_with_stops},
              {"accuracy_at_budget", s.accuracy_at_budget},
              {"auc_with_stops", s.auc_with_stops},
              {"ranked_auc_at_mean_questions", s.ranked_auc_at_mean_questions}};
}

Json RuleJson(const SplitStopRule& r) {
  return Json{{"split", r.split},
              {"policy", r.policy},
              {"min_answers", r.min_answers},
              {"confidence", r.confidence},
              {"training_paths", r.paths},
              {"training_stopped", r.stopped},
              {"training_accuracy_at_stop", r.accuracy_at_stop},
              {"training_accuracy_at_budget", r.accuracy_at_budget},
              {"training_answers_saved", r.answers_saved}};
}

Json UseJson(const QuestionUse& u) {
  Json counts = Json::array();
  for (std::size_t i = 0; i < u.questions.size(); ++i)
    if (u.counts[i] > 0)
      counts.push_back(Json{{"question", u.questions[i]}, {"count", u.counts[i]}});
  return Json{{"policy", u.policy}, {"turns_1_5", counts}};
}

template <typename T, typename F>
Json Array(const std::vector<T>& v, F f) {
  Json a = Json::array();
  for (const T& x : v) a.push_back(f(x));
  return a;
}

Json SelectionJson(const SplitSelection& s) {
  Json scores = Json::array();
  for (const PolicyScore& p : s.selection.scores)
    scores.push_back({{"policy", p.policy}, {"auc", p.auc}, {"brier", p.brier}});
  return Json{
      {"split", s.split},   {"served", s.selection.policy}, {"protocol", s.selection.protocol},
      {"k", s.selection.k}, {"folds", s.selection.folds},   {"people", s.selection.people},
      {"scores", scores}};
}

Json YieldJson(const YieldCheck& y) {
  Json rho = Json::object();
  for (const auto& [policy, r] : y.spearman) rho[policy] = r;
  return Json{{"yield_profile", y.yield_profile}, {"spearman_turns_1_5_vs_weight", rho}};
}

}  // namespace

std::string ScreeningEvaluation::ToJson() const {
  Json d;
  d["format"] = "screener.screening-evaluation/1";
  d["versions"] = Json::parse(versions_json);
  d["protocol"] = protocol;
  d["respondent"] = respondent;
  d["corpus_sha256"] = corpus_sha256;
  d["catalogue_sha256"] = catalogue_sha256;
  d["encoder_id"] = encoder_id;
  d["options"] = Json::parse(options.json);
  d["splits"] = Json{{"count", split_count}, {"test_fraction", test_fraction}, {"seed", seed}};
  d["ks"] = ks;
  d["budget"] = budget;
  d["participants"] = participants;
  d["mci"] = mci;
  d["test_people_per_split"] = test_people_per_split;
  d["policies"] = policies;
  d["rows"] = Array(rows, RowJson);
  d["paired"] = Array(paired, PairedJson);
  d["reliability"] = Array(reliability, ReliabilityJson);
  d["stops"] = Array(stops, StopJson);
  d["stop_rules"] = Array(stop_rules, RuleJson);
  if (!selections.empty()) d["selections"] = Array(selections, SelectionJson);
  d["question_use"] = Array(question_use, UseJson);
  if (!yield.yield_profile.empty()) d["yield"] = YieldJson(yield);
  d["seconds"] = seconds;
  return d.dump(2) + "\n";
}

}  // namespace screener
