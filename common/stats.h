// Binary classification metrics with MCI as the positive class (label 1).
//
// Thread-safety: pure functions.
#pragma once

#include <cstddef>
#include <vector>

namespace screener {

// Area under the ROC curve of `scores` for `labels` (1 positive, 0
// negative), with tied scores counted one half (the Mann-Whitney U
// statistic / (n+ n-)). Returns 0.5 when either class is absent.
double RocAuc(const std::vector<double>& scores, const std::vector<int>& labels);

struct BinaryMetrics {
  double auc = 0.5;
  double sensitivity = 0.0;  // TP / (TP + FN); 0 when there are no positives
  double specificity = 0.0;  // TN / (TN + FP); 0 when there are no negatives
  double f1 = 0.0;           // 2TP / (2TP + FP + FN); 0 when that is 0/0
  double accuracy = 0.0;
  std::size_t tp = 0, fp = 0, tn = 0, fn = 0;
};

// Metrics of probabilities `p_mci` against `labels`; a participant is
// predicted MCI when p_mci >= threshold (default 0.5).
BinaryMetrics ComputeMetrics(const std::vector<double>& p_mci, const std::vector<int>& labels,
                             double threshold = 0.5);

// Mean and (sample, n-1) standard deviation; sd 0 for fewer than two values.
struct MeanSd {
  double mean = 0.0;
  double sd = 0.0;
};
MeanSd Summarise(const std::vector<double>& values);

}  // namespace screener
