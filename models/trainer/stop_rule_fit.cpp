#include "models/trainer/stop_rule_fit.h"

#include <algorithm>
#include <cstddef>
#include <string>

namespace screener {
namespace {

bool Correct(double p_mci, int label) { return (p_mci >= 0.5) == (label == 1); }

// A path's P(MCI) after `answers` answers (its last one when shorter).
double At(const HeldOutPath& path, int answers) {
  const std::size_t i = std::min(path.p_mci.size() - 1, static_cast<std::size_t>(answers));
  return path.p_mci[i];
}

// The candidate `rule` replayed on every path.
StopRuleFit Replay(const std::vector<HeldOutPath>& paths, const StopRule& rule, int budget) {
  StopRuleFit fit;
  fit.rule = rule;
  int right_stop = 0, right_budget = 0, agree = 0;
  double saved = 0.0;
  for (const HeldOutPath& path : paths) {
    const int end = std::min(budget, static_cast<int>(path.p_mci.size()) - 1);
    ++fit.paths;
    for (int n = rule.min_answers; n < end; ++n) {
      if (!rule.ShouldStop(path.p_mci[static_cast<std::size_t>(n)], n)) continue;
      ++fit.stopped;
      right_stop += Correct(At(path, n), path.label);
      right_budget += Correct(At(path, end), path.label);
      agree += (At(path, n) >= 0.5) == (At(path, end) >= 0.5);
      saved += end - n;
      break;
    }
  }
  if (fit.stopped > 0) {
    fit.accuracy_at_stop = static_cast<double>(right_stop) / fit.stopped;
    fit.accuracy_at_budget = static_cast<double>(right_budget) / fit.stopped;
    fit.agreement = static_cast<double>(agree) / fit.stopped;
  }
  fit.answers_saved = fit.paths ? saved / fit.paths : 0.0;
  return fit;
}

Status Validate(const std::vector<HeldOutPath>& paths, const StopRuleFitOptions& o) {
  if (o.budget < 1) return Status::InvalidArgument("stop rule: budget must be at least 1");
  if (o.min_answers.empty() || o.confidences.empty())
    return Status::InvalidArgument("stop rule: no candidate rules");
  for (double c : o.confidences)
    if (!(c > 0.5 && c <= 1.0))
      return Status::InvalidArgument("stop rule: confidence outside (0.5, 1]: " +
                                     std::to_string(c));
  for (int m : o.min_answers)
    if (m < 1) return Status::InvalidArgument("stop rule: min_answers must be at least 1");
  if (paths.empty()) return Status::InvalidArgument("stop rule: no held-out interview paths");
  for (const HeldOutPath& path : paths)
    if (path.p_mci.empty()) return Status::InvalidArgument("stop rule: an empty path");
  return Status::Ok();
}

// Whether `a` is a better passing candidate than `b`.
bool Better(const StopRuleFit& a, const StopRuleFit& b) {
  if (a.answers_saved != b.answers_saved) return a.answers_saved > b.answers_saved;
  if (a.rule.confidence != b.rule.confidence) return a.rule.confidence > b.rule.confidence;
  return a.rule.min_answers > b.rule.min_answers;
}

}  // namespace

Result<StopRuleFit> FitStopRule(const std::vector<HeldOutPath>& paths,
                                const StopRuleFitOptions& options) {
  SCREENER_RETURN_IF_ERROR(Validate(paths, options));
  StopRuleFit best = Replay(paths, StopRule{}, options.budget);
  double prior = 0;
  for (const HeldOutPath& path : paths) prior += path.p_mci.front();
  prior /= static_cast<double>(paths.size());
  const double floor = std::max(prior, 1 - prior) + options.prior_margin;
  bool found = false;
  for (int m : options.min_answers)
    for (double c : options.confidences) {
      if (c < floor) continue;
      const StopRuleFit fit = Replay(paths, StopRule{m, c}, options.budget);
      const bool passes = fit.stopped >= options.min_stopped &&
                          fit.accuracy_at_stop >= fit.accuracy_at_budget - options.tolerance &&
                          fit.agreement >= options.min_agreement;
      if (passes && (!found || Better(fit, best))) {
        best = fit;
        found = true;
      }
    }
  return best;
}

}  // namespace screener
