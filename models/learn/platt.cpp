// Platt scaling (Lin, Lin & Weng 2007). See platt.h.
#include "models/learn/platt.h"

#include <cmath>
#include <cstddef>
#include <string>

namespace screener {
namespace {

// log(1 + exp(z)) without overflow.
double Softplus(double z) { return z > 0 ? z + std::log1p(std::exp(-z)) : std::log1p(std::exp(z)); }

// 1 / (1 + exp(z)) without overflow: the modelled P(y = 1) at z = A f + B.
double LogisticOfMinus(double z) {
  if (z >= 0) {
    const double e = std::exp(-z);
    return e / (1.0 + e);
  }
  return 1.0 / (1.0 + std::exp(z));
}

// Negative log-likelihood of the (soft) targets `t` under
// p_i = P(y = 1 | f_i) = 1 / (1 + exp(z_i)), z_i = A f_i + B:
//   -sum_i t_i log p_i + (1 - t_i) log(1 - p_i) = sum_i (t_i - 1) z_i + log(1 + exp(z_i)).
double Objective(const std::vector<double>& f, const std::vector<double>& t, double a, double b) {
  double total = 0.0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double z = a * f[i] + b;
    total += (t[i] - 1.0) * z + Softplus(z);
  }
  return total;
}

}  // namespace

double PlattSigmoid::Probability(double decision_value) const {
  const double p = LogisticOfMinus(a * decision_value + b);
  if (!std::isfinite(p)) {
    return 0.5;  // only for non-finite input
  }
  return p;
}

namespace {

// Checks the inputs and counts each label. Errors: kInvalidArgument naming
// the first bad entry.
Status CheckPlattInput(const std::vector<double>& decision_values, const std::vector<int>& labels,
                       double* positives, double* negatives) {
  const std::size_t n = decision_values.size();
  if (labels.size() != n) {
    return Status::InvalidArgument("platt: " + std::to_string(n) + " decision values but " +
                                   std::to_string(labels.size()) + " labels");
  }
  if (n == 0) {
    return Status::InvalidArgument("platt: no decision values");
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (labels[i] != 0 && labels[i] != 1) {
      return Status::InvalidArgument("platt: label " + std::to_string(i) + " is " +
                                     std::to_string(labels[i]) + ", expected 0 or 1");
    }
    if (!std::isfinite(decision_values[i])) {
      return Status::InvalidArgument("platt: decision value " + std::to_string(i) +
                                     " is not finite");
    }
    (labels[i] == 1 ? *positives : *negatives) += 1;
  }
  return Status::Ok();
}

// Gradient g and Hessian H of the objective in (A, B) at `s`. With
// p_i = 1/(1+exp(z_i)): dObj/dz_i = t_i - p_i and d2Obj/dz_i^2 = p_i (1-p_i).
struct NewtonTerms {
  double h_aa, h_bb, h_ab = 0.0, g_a = 0.0, g_b = 0.0;
};

NewtonTerms Newton(const std::vector<double>& f, const std::vector<double>& targets,
                   const PlattSigmoid& s, double ridge) {
  NewtonTerms t{ridge, ridge};
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double p = LogisticOfMinus(s.a * f[i] + s.b);
    const double w = p * (1.0 - p);
    t.h_aa += f[i] * f[i] * w;
    t.h_bb += w;
    t.h_ab += f[i] * w;
    const double r = targets[i] - p;
    t.g_a += f[i] * r;
    t.g_b += r;
  }
  return t;
}

// Backtracking along the Newton direction d = -H^{-1} g (2x2 inverse) until
// the Armijo condition holds (sufficient decrease 1e-4); false when no step
// down to min_step decreases the objective (s and value unchanged).
bool LineSearch(const std::vector<double>& f, const std::vector<double>& targets,
                const NewtonTerms& t, double min_step, PlattSigmoid* s, double* value) {
  const double det = t.h_aa * t.h_bb - t.h_ab * t.h_ab;
  const double d_a = -(t.h_bb * t.g_a - t.h_ab * t.g_b) / det;
  const double d_b = -(t.h_aa * t.g_b - t.h_ab * t.g_a) / det;
  const double slope = t.g_a * d_a + t.g_b * d_b;  // directional derivative (< 0)
  double step = 1.0;
  while (step >= min_step) {
    const double a = s->a + step * d_a;
    const double b = s->b + step * d_b;
    const double candidate = Objective(f, targets, a, b);
    if (candidate < *value + 1e-4 * step * slope) {
      s->a = a;
      s->b = b;
      *value = candidate;
      return true;
    }
    step /= 2.0;
  }
  return false;
}

}  // namespace

Result<PlattSigmoid> FitPlattSigmoid(const std::vector<double>& decision_values,
                                     const std::vector<int>& labels, const PlattOptions& options) {
  double positives = 0, negatives = 0;
  SCREENER_RETURN_IF_ERROR(CheckPlattInput(decision_values, labels, &positives, &negatives));
  // Regularised targets (Platt 1999, kept by Lin et al.): a Bayesian prior
  // that keeps the optimum finite on separable data.
  const double target_positive = (positives + 1.0) / (positives + 2.0);
  const double target_negative = 1.0 / (negatives + 2.0);
  std::vector<double> targets(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) {
    targets[i] = labels[i] == 1 ? target_positive : target_negative;
  }
  const std::vector<double>& f = decision_values;
  PlattSigmoid s;
  s.a = 0.0;
  s.b = std::log((negatives + 1.0) / (positives + 1.0));
  double value = Objective(f, targets, s.a, s.b);
  for (s.iterations = 0; s.iterations < options.max_iterations; ++s.iterations) {
    const NewtonTerms t = Newton(f, targets, s, options.hessian_ridge);
    if (std::fabs(t.g_a) < options.gradient_tolerance &&
        std::fabs(t.g_b) < options.gradient_tolerance) {
      s.converged = true;
      break;
    }
    if (!LineSearch(f, targets, t, options.min_step, &s, &value)) {
      break;  // line search failed: keep the current point
    }
  }
  return s;
}

}  // namespace screener
