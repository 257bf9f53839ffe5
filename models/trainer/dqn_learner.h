// The learning half of DqnTrainer behind one interface, with two
// implementations: plain C++ on OpenBLAS (dqn_blas.cpp, the default) and
// libtorch autograd (dqn_torch.cpp, the reference the tests hold the first
// against). Internal to screener_trainer.
//
// Thread-safety: none; a learner belongs to one DqnTrainer.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/status.h"
#include "models/agent/q_policy.h"
#include "models/trainer/dqn.h"

namespace screener {

// One minibatch, row k for the k-th sampled transition. DqnTrainer refills
// the same object for every update.
struct DqnBatch {
  std::size_t rows = 0, state_dim = 0, num_actions = 0;
  std::vector<float> state, next_state;  // rows x state_dim
  std::vector<unsigned char> next_mask;  // rows x num_actions; 1 where allowed in next_state
  std::vector<std::int64_t> action;      // rows
  std::vector<float> reward;             // rows, already times options.reward_scale
  std::vector<unsigned char> terminal;   // rows; 1 for an episode's last transition
};

// Online and target Q-networks and the optimiser. Shapes are those given to
// the factory; every pointer argument has the length its name implies.
// Errors are exceptions (libtorch's); DqnTrainer turns them into a Status.
class DqnLearner {
 public:
  virtual ~DqnLearner() = default;
  // Both networks to `w` (shapes already checked by the caller).
  virtual void Load(const QPolicy::Weights& w) = 0;
  // The online network's parameters into w's w1..b3.
  virtual void Save(QPolicy::Weights* w) const = 0;
  virtual void OnlineQ(const float* state, float* q) = 0;
  virtual void TargetQ(const float* state, float* q) = 0;
  virtual void SyncTarget() = 0;
  // The loss of `batch` (Huber or squared TD error against the target
  // network's masked max, as options say); when it is finite, one Adam step
  // on it. A non-finite loss is returned with no step taken.
  virtual double Update(const DqnBatch& batch) = 0;
};

std::unique_ptr<DqnLearner> MakeBlasDqnLearner(std::size_t state_dim, std::size_t num_actions,
                                               const DqnOptions& options);
// The libtorch learner lives in the libtorch plugin (common/torch_plugin.h):
// kFailedPrecondition when the plugin cannot be opened.
Result<std::unique_ptr<DqnLearner>> MakeTorchDqnLearner(std::size_t state_dim,
                                                        std::size_t num_actions,
                                                        const DqnOptions& options);
// The plugin's entry point for it (models/torch/plugin.cpp).
inline constexpr char kMakeTorchDqnLearnerSymbol[] = "screener_torch_make_dqn_learner";
using MakeTorchDqnLearnerFn = void (*)(std::size_t state_dim, std::size_t num_actions,
                                       const DqnOptions& options, std::unique_ptr<DqnLearner>* out);

}  // namespace screener
