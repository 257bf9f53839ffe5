// Training of a user simulator (models/agent/user_simulator.h) with libtorch:
// MSE loss with an L2 penalty on the participant's turns, seeded (weights,
// shuffling and the early-stopping slice come from the seed), stopping early
// on a held-out slice of the turns.
//
// Thread-safety: TrainUserSimulator is a pure function of its arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/status.h"
#include "models/agent/user_simulator.h"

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

// Trains on `turns` examples: questions[i] in [0, num_questions) answered
// by targets[i * dim .. (i+1) * dim). Errors (kInvalidArgument): no turns,
// sizes that disagree, a question out of range, non-finite targets or
// options out of range; kInternal if the loss becomes non-finite.
Result<UserSimulator> TrainUserSimulator(const std::vector<std::size_t>& questions,
                                         const std::vector<float>& targets,
                                         std::size_t num_questions, std::size_t dim,
                                         const UserSimulatorOptions& options, std::uint64_t seed);

// The training runs in the libtorch plugin (common/torch_plugin.h):
// kFailedPrecondition when the plugin cannot be opened. Its entry point
// (models/torch/plugin.cpp):
inline constexpr char kTrainUserSimulatorSymbol[] = "screener_torch_train_user_simulator";
using TrainUserSimulatorFn = void (*)(const std::vector<std::size_t>& questions,
                                      const std::vector<float>& targets, std::size_t num_questions,
                                      std::size_t dim, const UserSimulatorOptions& options,
                                      std::uint64_t seed, Result<UserSimulator>* out);

}  // namespace screener
