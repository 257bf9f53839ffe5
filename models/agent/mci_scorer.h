// P(MCI) of a participant-level vector, computed in plain C++ from the parts
// of a fitted linear classifier (lr_l1, svm_l1, svm_l2) with the Standardizer
// it was fitted behind folded in (MciScorerFromFitted in
// models/trainer/agent_pipeline.h). This is what the dialogue environment, the agent's evaluation,
// the bundle and the server use; it gives the same probabilities as Classifier::PredictProba on
// Standardizer::Transform'ed input (up to float rounding of the input).
//
// Thread-safety: const methods are safe to call concurrently.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

class MciScorer {
 public:
  // A scorer from its parts (models/trainer/agent_pipeline.h builds them from
  // a fitted classifier): decision = weights . x + bias on raw inputs, then
  // Platt's sigmoid 1 / (1 + exp(platt_a d + platt_b)) when `platt`, else the
  // logistic function. Errors (kInvalidArgument): no weights, a non-finite value.
  struct Parts {
    std::string kind;
    std::vector<double> weights;
    double bias = 0.0;
    bool platt = false;
    double platt_a = 0.0, platt_b = 0.0;
  };
  static Result<MciScorer> FromParts(Parts parts);

  // A logistic scorer with the given weights and bias on raw inputs (tests,
  // tools). Errors: no weights or a non-finite value.
  static Result<MciScorer> FromWeights(std::vector<double> weights, double bias);

  std::size_t dim() const { return weights_.size(); }
  const std::string& kind() const { return kind_; }
  // P(MCI) of `x` (dim() floats, unstandardised); finite, in [0, 1].
  double ProbabilityMci(const float* x) const;
  // Decision value (> 0 leans MCI).
  double Decision(const float* x) const;

  std::string Serialize() const;
  static Result<MciScorer> Deserialize(std::string_view bytes);  // kCorruption

 private:
  std::string kind_;
  // Folded standardisation: decision = sum_j weights_[j] * x[j] + bias_.
  std::vector<double> weights_;
  double bias_ = 0.0;
  bool platt_ = false;
  double platt_a_ = 0.0, platt_b_ = 0.0;
};

}  // namespace screener
