// The early-stop rule: when a screening may stop before its budget
// (docs/method.md, "When to stop"). A session is advised to stop once the
// prediction rests on at least `min_answers` answers and the calibrated
// P(MCI) is at least `confidence` away from the undecided side, i.e.
// max(P(MCI), 1 - P(MCI)) >= confidence.
//
// The rule's two numbers are chosen on the training side by outcomes
// (models/trainer/stop_rule_fit.h): among held-out training interviews, the
// sessions it stops must be at least as accurate at the stop as the same
// sessions run to the budget. A rule with min_answers == 0 never stops
// (what the fit returns when no candidate passes).
//
// Thread-safety: a plain value.
#pragma once

#include <algorithm>

namespace screener {

struct StopRule {
  int min_answers = 0;      // answers (greeting included) before a stop; 0 = never
  double confidence = 1.0;  // needed max(P(MCI), P(NL)), in (0.5, 1]

  bool enabled() const { return min_answers > 0; }
  // Whether a session whose prediction `p_mci` rests on `answers` answers
  // is advised to stop.
  bool ShouldStop(double p_mci, int answers) const {
    return enabled() && answers >= min_answers && std::max(p_mci, 1.0 - p_mci) >= confidence;
  }
};

}  // namespace screener
