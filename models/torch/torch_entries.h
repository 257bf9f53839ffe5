// The libtorch plugin's implementations (libscreener-torch.so; the programs
// reach them through common/torch_plugin.h and the entry points of
// plugin.cpp, never by linking). Each states its contract where its caller's
// forwarder is declared:
//   MakeMlpClassifierWithTorch   models/learn/classifier.h ("mlp")
//   TrainUserSimulatorWithTorch  models/trainer/user_simulator_trainer.h
//   MakeDqnLearnerWithTorch      models/trainer/dqn_learner.h (DqnBackend::kTorch)
//   TorchscriptEncoder::Load     models/torch/torchscript_encoder.h
//
// Thread-safety: as each contract says.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/status.h"
#include "models/agent/user_simulator.h"
#include "models/learn/classifier.h"
#include "models/trainer/dqn_learner.h"
#include "models/trainer/user_simulator_trainer.h"

namespace screener {

std::unique_ptr<Classifier> MakeMlpClassifierWithTorch(const MlpOptions& options);

Result<UserSimulator> TrainUserSimulatorWithTorch(const std::vector<std::size_t>& questions,
                                                  const std::vector<float>& targets,
                                                  std::size_t num_questions, std::size_t dim,
                                                  const UserSimulatorOptions& options,
                                                  std::uint64_t seed);

std::unique_ptr<DqnLearner> MakeDqnLearnerWithTorch(std::size_t state_dim, std::size_t num_actions,
                                                    const DqnOptions& options);

// libtorch's intra-op thread count for this scope on this thread (threads > 0;
// 0 leaves it alone), restored at its end: TorchThreadsScope's work inside
// the plugin (models/learn/torch_threads.h has the semantics).
class AtenThreadsScope {
 public:
  explicit AtenThreadsScope(int threads);
  ~AtenThreadsScope();
  AtenThreadsScope(const AtenThreadsScope&) = delete;
  AtenThreadsScope& operator=(const AtenThreadsScope&) = delete;

 private:
  int previous_ = 0;
};

}  // namespace screener
