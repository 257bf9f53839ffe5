#include "models/eval/screening_summary.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/stats.h"

namespace screener {
namespace {

MeanSdStat Stat(const std::vector<double>& v) {
  const MeanSd m = Summarise(v);
  return {m.mean, m.sd};
}

bool Has(const ScreeningEvaluation& r, const std::string& policy) {
  return std::find(r.policies.begin(), r.policies.end(), policy) != r.policies.end();
}

// P(MCI) after k questions of every interview of `policy` in `o`, with labels.
void At(const SplitOutput& o, const std::string& policy, int k, std::vector<double>* p,
        std::vector<int>* y) {
  const std::vector<Interview>& ivs = o.interviews.at(policy);
  for (std::size_t i = 0; i < ivs.size(); ++i) {
    p->push_back(ivs[i].p_mci[static_cast<std::size_t>(k)]);
    y->push_back(o.labels[i]);
  }
}

double SquaredError(const std::vector<double>& p, const std::vector<int>& y, double* base,
                    double rate) {
  double s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    s += (p[i] - y[i]) * (p[i] - y[i]);
    *base += (rate - y[i]) * (rate - y[i]);
  }
  return s;
}

double MeanQuestions(const SplitOutput& o, const std::string& policy, int k) {
  double s = 0;
  const std::vector<Interview>& ivs = o.interviews.at(policy);
  for (const Interview& iv : ivs)
    s += std::min<double>(k, static_cast<double>(iv.questions.size()));
  return ivs.empty() ? 0.0 : s / ivs.size();
}

// The share of `policy`'s interviews, over every split, whose final P(MCI)
// fell within the outlook given after k questions, counting only those with
// questions ahead of k; -1 when there are none.
double OutlookCoverage(const std::vector<SplitOutput>& outputs, const std::string& policy, int k) {
  const auto at = static_cast<std::size_t>(k);
  std::size_t ahead = 0, covered = 0;
  for (const SplitOutput& o : outputs)
    for (const Interview& iv : o.interviews.at(policy)) {
      if (iv.outlook_low[at] == iv.outlook_high[at]) continue;  // nothing ahead
      const double final_p = iv.p_mci.back();
      ++ahead;
      covered += final_p >= iv.outlook_low[at] && final_p <= iv.outlook_high[at];
    }
  return ahead == 0 ? -1.0 : static_cast<double>(covered) / ahead;
}

ScreeningRow Row(const std::vector<SplitOutput>& outputs, const std::string& policy, int k,
                 int bins) {
  ScreeningRow row;
  row.policy = policy;
  row.k = k;
  std::vector<double> auc, sens, spec, acc, brier, questions, all_p;
  std::vector<int> all_y;
  double sq = 0, base = 0;
  for (const SplitOutput& o : outputs) {
    std::vector<double> p;
    std::vector<int> y;
    At(o, policy, k, &p, &y);
    const BinaryMetrics m = ComputeMetrics(p, y);
    auc.push_back(m.auc);
    sens.push_back(m.sensitivity);
    spec.push_back(m.specificity);
    acc.push_back(m.accuracy);
    double b = 0;
    const double s = SquaredError(p, y, &b, o.base_rate);
    brier.push_back(s / p.size());
    sq += s;
    base += b;
    questions.push_back(MeanQuestions(o, policy, k));
    all_p.insert(all_p.end(), p.begin(), p.end());
    all_y.insert(all_y.end(), y.begin(), y.end());
  }
  row.auc = Stat(auc);
  row.sensitivity = Stat(sens);
  row.specificity = Stat(spec);
  row.accuracy = Stat(acc);
  row.brier = Stat(brier);
  row.per_split_auc = auc;
  row.mean_questions = Summarise(questions).mean;
  row.interviews = all_p.size();
  row.pooled_brier = sq / all_p.size();
  row.base_brier = base / all_p.size();
  row.brier_skill = base > 0 ? 1.0 - sq / base : 0.0;
  row.ece = ExpectedCalibrationError(all_p, all_y, bins);
  row.outlook_coverage = OutlookCoverage(outputs, policy, k);
  return row;
}

void AddPaired(const ScreeningEvaluation& rows_doc, const std::string& a, const std::string& b,
               std::vector<PairedDifference>* out) {
  if (!Has(rows_doc, a) || !Has(rows_doc, b)) return;
  std::map<int, const ScreeningRow*> ra, rb;
  for (const ScreeningRow& r : rows_doc.rows) {
    if (r.policy == a) ra[r.k] = &r;
    if (r.policy == b) rb[r.k] = &r;
  }
  for (int k : rows_doc.ks) {
    PairedDifference d{a, b, k, {}, 0, 0};
    std::vector<double> diff;
    for (std::size_t s = 0; s < ra[k]->per_split_auc.size(); ++s) {
      diff.push_back(ra[k]->per_split_auc[s] - rb[k]->per_split_auc[s]);
      d.positive += diff.back() > 0;
    }
    d.splits = static_cast<int>(diff.size());
    d.difference = Stat(diff);
    out->push_back(d);
  }
}

// The first k < budget at which `rule` stops `iv`, else budget.
int StopAt(const Interview& iv, const StopRule& rule, int budget) {
  for (int k = 0; k < budget; ++k)
    if (rule.ShouldStop(iv.p_mci[static_cast<std::size_t>(k)],
                        iv.answers[static_cast<std::size_t>(k)]))
      return k;
  return budget;
}

bool Right(double p, int y) { return (p >= 0.5) == (y == 1); }

StopOutcome Stops(const std::vector<SplitOutput>& outputs, const std::string& policy, int budget) {
  StopOutcome s;
  s.policy = policy;
  int early5 = 0, right_stop = 0, right_stop_budget = 0, right_with = 0, right_budget = 0;
  double questions = 0, saved = 0;
  std::vector<double> with_p;
  std::vector<int> with_y;
  for (const SplitOutput& o : outputs) {
    const std::vector<Interview>& ivs = o.interviews.at(policy);
    for (std::size_t i = 0; i < ivs.size(); ++i) {
      const Interview& iv = ivs[i];
      const int y = o.labels[i];
      const int asked = std::min<int>(budget, static_cast<int>(iv.questions.size()));
      const int stop = std::min(StopAt(iv, o.rules.at(policy).rule, budget), asked);
      const double p_stop = iv.p_mci[static_cast<std::size_t>(stop)];
      const double p_end = iv.p_mci[static_cast<std::size_t>(budget)];
      ++s.sessions;
      if (stop < asked) {
        ++s.advised;
        early5 += budget - stop >= 5;
        right_stop += Right(p_stop, y);
        right_stop_budget += Right(p_end, y);
      }
      questions += stop;
      saved += asked - stop;
      right_with += Right(p_stop, y);
      right_budget += Right(p_end, y);
      with_p.push_back(p_stop);
      with_y.push_back(y);
    }
  }
  const double n = static_cast<double>(s.sessions);
  s.advised_share = s.advised / n;
  s.advised_5_early_share = early5 / n;
  s.mean_questions = questions / n;
  s.questions_saved = saved / n;
  if (s.advised > 0) {
    s.advised_accuracy_at_stop = static_cast<double>(right_stop) / s.advised;
    s.advised_accuracy_at_budget = static_cast<double>(right_stop_budget) / s.advised;
  }
  s.accuracy_with_stops = right_with / n;
  s.accuracy_at_budget = right_budget / n;
  s.auc_with_stops = RocAuc(with_p, with_y);
  return s;
}

// Pooled AUC of `policy` after k questions (k rounded to the nearest integer).
double PooledAucAt(const std::vector<SplitOutput>& outputs, const std::string& policy, double k) {
  const auto kk = static_cast<std::size_t>(std::lround(k));
  std::vector<double> p;
  std::vector<int> y;
  for (const SplitOutput& o : outputs) {
    const std::vector<Interview>& ivs = o.interviews.at(policy);
    for (std::size_t i = 0; i < ivs.size(); ++i) {
      p.push_back(ivs[i].p_mci[std::min(kk, ivs[i].p_mci.size() - 1)]);
      y.push_back(o.labels[i]);
    }
  }
  return RocAuc(p, y);
}

QuestionUse Use(const std::vector<SplitOutput>& outputs, const std::string& policy,
                const QuestionCatalogue& catalogue) {
  std::vector<int> counts(catalogue.size(), 0);
  for (const SplitOutput& o : outputs)
    for (const Interview& iv : o.interviews.at(policy))
      for (std::size_t t = 0; t < std::min<std::size_t>(5, iv.questions.size()); ++t)
        ++counts[iv.questions[t]];
  std::vector<std::size_t> order(catalogue.size());
  for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return counts[a] > counts[b]; });
  QuestionUse u;
  u.policy = policy;
  for (std::size_t q : order) {
    u.questions.push_back(catalogue.question(q).id);
    u.counts.push_back(counts[q]);
  }
  return u;
}

SplitStopRule RuleOf(const SplitOutput& o, const std::string& policy) {
  const StopRuleFit& f = o.rules.at(policy);
  return {o.split,        policy,    f.rule.min_answers, f.rule.confidence,
          f.paths,        f.stopped, f.accuracy_at_stop, f.accuracy_at_budget,
          f.answers_saved};
}

}  // namespace

std::vector<ReliabilityBin> ReliabilityBins(const std::vector<double>& p, const std::vector<int>& y,
                                            int bins) {
  std::vector<ReliabilityBin> out(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) {
    out[static_cast<std::size_t>(b)].lower = static_cast<double>(b) / bins;
    out[static_cast<std::size_t>(b)].upper = static_cast<double>(b + 1) / bins;
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int b = std::clamp(static_cast<int>(p[i] * bins), 0, bins - 1);
    ReliabilityBin& bin = out[static_cast<std::size_t>(b)];
    ++bin.count;
    bin.mean_p += p[i];
    bin.mci_rate += y[i];
  }
  for (ReliabilityBin& bin : out)
    if (bin.count > 0) {
      bin.mean_p /= bin.count;
      bin.mci_rate /= bin.count;
    }
  return out;
}

double ExpectedCalibrationError(const std::vector<double>& p, const std::vector<int>& y, int bins) {
  if (p.empty()) return 0.0;
  double ece = 0;
  for (const ReliabilityBin& bin : ReliabilityBins(p, y, bins))
    ece += std::abs(bin.mean_p - bin.mci_rate) * bin.count;
  return ece / p.size();
}

void SummariseScreening(const std::vector<SplitOutput>& outputs, const QuestionCatalogue& catalogue,
                        const ScreeningEvalOptions& options, ScreeningEvaluation* r) {
  for (const std::string& policy : r->policies)
    for (int k : r->ks) r->rows.push_back(Row(outputs, policy, k, options.ece_bins));
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{{"dqn", "random"},
                                                                             {"dqn", "ranked"},
                                                                             {"dqn", "greedy"},
                                                                             {"greedy", "random"},
                                                                             {"ranked", "random"},
                                                                             {"greedy", "ranked"},
                                                                             {"served", "random"},
                                                                             {"served", "ranked"},
                                                                             {"served", "greedy"}})
    AddPaired(*r, a, b, &r->paired);
  std::vector<int> rks = options.reliability_ks;
  if (rks.empty()) rks = {1, 5, r->budget};
  for (const std::string& policy : r->policies)
    for (int k : rks) {
      if (k > r->budget) continue;
      std::vector<double> p;
      std::vector<int> y;
      for (const SplitOutput& o : outputs) At(o, policy, k, &p, &y);
      r->reliability.push_back({policy, k, ReliabilityBins(p, y, options.ece_bins)});
    }
  for (const std::string& policy : r->policies) {
    r->stops.push_back(Stops(outputs, policy, r->budget));
    if (Has(*r, "ranked"))
      r->stops.back().ranked_auc_at_mean_questions =
          PooledAucAt(outputs, "ranked", r->stops.back().mean_questions);
    r->question_use.push_back(Use(outputs, policy, catalogue));
  }
  std::size_t people = 0;
  for (const SplitOutput& o : outputs) {
    if (o.selection) r->selections.push_back({o.split, *o.selection});
    for (const std::string& policy : r->policies) r->stop_rules.push_back(RuleOf(o, policy));
    people += o.labels.size();
  }
  r->test_people_per_split = outputs.empty() ? 0 : people / outputs.size();
}

}  // namespace screener
