// Private to the screening evaluation: every split's interviews summarised
// into the results document's rows, paired differences, reliability bins,
// stop outcomes and question use (screening_result.h).
//
// Thread-safety: pure functions.
#pragma once

#include <vector>

#include "common/catalogue.h"
#include "models/eval/screening_eval.h"
#include "models/eval/screening_interview.h"
#include "models/eval/screening_result.h"

namespace screener {

// Fills r->rows, paired, reliability, stops, stop_rules, question_use and
// test_people_per_split from `outputs` (r->policies and r->ks already set).
void SummariseScreening(const std::vector<SplitOutput>& outputs, const QuestionCatalogue& catalogue,
                        const ScreeningEvalOptions& options, ScreeningEvaluation* r);

// Expected calibration error of `p` against `y` with `bins` equal-width
// bins: sum over bins of |mean p - MCI rate| x (share of predictions).
double ExpectedCalibrationError(const std::vector<double>& p, const std::vector<int>& y, int bins);
std::vector<ReliabilityBin> ReliabilityBins(const std::vector<double>& p, const std::vector<int>& y,
                                            int bins);

}  // namespace screener
