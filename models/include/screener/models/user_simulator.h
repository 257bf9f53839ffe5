// A user simulator: one MLP per participant that maps a question (one-hot
// over the catalogue, size d) to the participant's response vector (encoder
// dimension c), as in the method: two hidden layers of 512 ReLU units, MSE
// loss with an L2 penalty, trained with libtorch on that participant's turns.
//
// Training is seeded (weights, shuffling and the early-stopping slice come
// from the seed) and stops early on a held-out slice of the turns. Inference
// runs on the exported weights in plain C++ (no libtorch at prediction time).
// A question the participant never answered still gets a prediction: its
// first-layer weights receive no gradient, only the L2 penalty shrinking them
// from their random start towards zero, so the output drifts towards the
// network's answer to an empty input. How often evaluation meets this is to
// be reported with the agent's evaluation.
//
// Thread-safety: Train() is a pure function of its arguments; Predict() is
// const and safe to call concurrently.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "screener/common/status.h"

namespace screener {

struct UserSimulatorOptions {
  // Units in each of the two hidden layers (default 512, the method's).
  int hidden = 512;
  // Upper bound on passes over the training turns (default 300).
  int max_epochs = 300;
  // Adam learning rate (default 1e-3).
  double learning_rate = 1e-3;
  // L2 penalty on all weights, added to the MSE (default 1e-4).
  double l2 = 1e-4;
  // Share of turns held out for early stopping (default 0.15; none when the
  // participant has fewer than 8 turns, then max_epochs are run).
  double holdout_fraction = 0.15;
  // Epochs without a better held-out MSE before stopping (default 20).
  int patience = 20;
  // Minibatch size (default 32).
  int batch_size = 32;
};

struct UserSimulatorReport {
  int turns = 0;             // training examples given
  int epochs = 0;            // epochs run
  double train_mse = 0.0;    // on the turns trained on, at the kept weights
  double holdout_mse = 0.0;  // on the held-out slice (0 when none)
};

class UserSimulator {
 public:
  // Trains on `turns` examples: questions[i] in [0, num_questions) answered
  // by targets[i * dim .. (i+1) * dim). Errors (kInvalidArgument): no turns,
  // sizes that disagree, a question out of range, non-finite targets or
  // options out of range; kInternal if the loss becomes non-finite.
  static Result<UserSimulator> Train(const std::vector<std::size_t>& questions,
                                     const std::vector<float>& targets, std::size_t num_questions,
                                     std::size_t dim, const UserSimulatorOptions& options,
                                     std::uint64_t seed);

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
