// Platt scaling: maps a classifier's decision value f to a probability
//   P(y = 1 | f) = 1 / (1 + exp(A * f + B)),
// with A and B fitted by maximum likelihood on (decision value, label) pairs.
//
// The fit is the improved algorithm of Lin, Lin & Weng (2007), "A note on
// Platt's probabilistic outputs for support vector machines" (the one libsvm
// uses): regularised targets (N+ + 1) / (N+ + 2) for positives and
// 1 / (N- + 2) for negatives instead of 1 / 0 (so separable data still has a
// finite optimum), a numerically stable objective, and Newton's method with a
// backtracking (Armijo) line search, starting from A = 0,
// B = log((N- + 1) / (N+ + 1)).
//
// The decision values should be out-of-sample (e.g. from cross-validation on
// the training data), otherwise the sigmoid is over-confident.
//
// Thread-safety: free functions on values; safe to call concurrently.
#pragma once

#include <vector>

#include "common/status.h"

namespace screener {

struct PlattOptions {
  // Newton iterations before giving up (the paper's and libsvm's 100).
  int max_iterations = 100;
  // Smallest line-search step before giving up (1e-10).
  double min_step = 1e-10;
  // Added to the Hessian diagonal so it stays positive definite (1e-12).
  double hessian_ridge = 1e-12;
  // Stop when both gradient components are below this in magnitude (1e-5).
  double gradient_tolerance = 1e-5;
};

struct PlattSigmoid {
  double a = 0.0;          // slope; negative when larger decision values mean class 1
  double b = 0.0;          // offset
  int iterations = 0;      // Newton iterations done
  bool converged = false;  // gradient tolerance met (else stopped by a limit)

  // P(y = 1 | decision_value), finite and in [0, 1]; computed without
  // overflow for any finite inputs.
  double Probability(double decision_value) const;
};

// Fits A and B on `decision_values` with `labels` (1 = positive, 0 =
// negative). Not converging within the limits is not an error: the best
// point found is returned with converged = false (libsvm does the same).
// Errors: kInvalidArgument when the sizes differ, the input is empty, a label
// is not 0/1, or a decision value is not finite.
Result<PlattSigmoid> FitPlattSigmoid(const std::vector<double>& decision_values,
                                     const std::vector<int>& labels,
                                     const PlattOptions& options = {});

}  // namespace screener
