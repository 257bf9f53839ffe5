// A user simulator: one MLP per participant that maps a question (one-hot
// over the catalogue, size d) to the participant's response vector (encoder
// dimension c), as in the method: two hidden layers of 512 ReLU units.
// Training (models/trainer/user_simulator_trainer.h) exports the weights;
// inference here is plain C++ (no libtorch at prediction time).
// A question the participant never answered still gets a prediction: its
// first-layer weights receive no gradient, only the L2 penalty shrinking them
// from their random start towards zero, so the output drifts towards the
// network's answer to an empty input. How often evaluation meets this is to
// be reported with the agent's evaluation.
//
// Thread-safety: Predict() is const and safe to call concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

struct UserSimulatorReport {
  int turns = 0;             // training examples given
  int epochs = 0;            // epochs run
  double train_mse = 0.0;    // on the turns trained on, at the kept weights
  double holdout_mse = 0.0;  // on the held-out slice (0 when none)
};

class UserSimulator {
 public:
  // A simulator from trained weights (row-major: w1 hidden x num_questions,
  // w2 hidden x hidden, w3 dim x hidden) and its training report.
  // kInvalidArgument when the shapes disagree.
  struct Weights {
    std::size_t num_questions = 0, dim = 0, hidden = 0;
    std::vector<float> w1, b1, w2, b2, w3, b3;
  };
  static Result<UserSimulator> FromWeights(Weights weights, const UserSimulatorReport& report);

  std::size_t num_questions() const { return num_questions_; }
  std::size_t dim() const { return dim_; }
  std::size_t hidden() const { return hidden_; }
  const UserSimulatorReport& report() const { return report_; }

  // Writes the simulated response to `question` (dim() floats) to `out`.
  // Precondition: question < num_questions().
  void Predict(std::size_t question, float* out) const;

  // The first hidden layer's weights for `question` (hidden() values, the
  // column of W1 that the one-hot input selects): the participant summary the
  // method's state uses (its w_i[:,1] is column 0). Precondition:
  // question < num_questions().
  std::vector<float> FirstLayerSummary(std::size_t question = 0) const;

  // A self-describing binary form (for bundles) and its inverse. Deserialize
  // rejects truncated or inconsistent data with kCorruption.
  std::string Serialize() const;
  static Result<UserSimulator> Deserialize(std::string_view bytes);

 private:
  std::size_t num_questions_ = 0, dim_ = 0, hidden_ = 0;
  // Row-major: w1 hidden x num_questions, w2 hidden x hidden, w3 dim x hidden.
  std::vector<float> w1_, b1_, w2_, b2_, w3_, b3_;
  UserSimulatorReport report_;
};

}  // namespace screener
