// The trainer's libtorch parts, reached through the libtorch plugin
// (common/torch_plugin.h; the implementations are in models/torch).
#include <memory>
#include <utility>

#include "common/torch_plugin.h"
#include "models/trainer/dqn_learner.h"
#include "models/trainer/user_simulator_trainer.h"

namespace screener {

Result<std::unique_ptr<DqnLearner>> MakeTorchDqnLearner(std::size_t state_dim,
                                                        std::size_t num_actions,
                                                        const DqnOptions& options) {
  SCREENER_ASSIGN_OR_RETURN(auto make, TorchPluginFunction<MakeTorchDqnLearnerFn>(
                                           kMakeTorchDqnLearnerSymbol, "the torch DQN backend"));
  std::unique_ptr<DqnLearner> out;
  make(state_dim, num_actions, options, &out);
  return out;
}

Result<UserSimulator> TrainUserSimulator(const std::vector<std::size_t>& questions,
                                         const std::vector<float>& targets,
                                         std::size_t num_questions, std::size_t dim,
                                         const UserSimulatorOptions& options, std::uint64_t seed) {
  SCREENER_ASSIGN_OR_RETURN(auto train, TorchPluginFunction<TrainUserSimulatorFn>(
                                            kTrainUserSimulatorSymbol, "user simulator training"));
  Result<UserSimulator> out = Status::Internal("user simulator training returned nothing");
  train(questions, targets, num_questions, dim, options, seed, &out);
  return out;
}

}  // namespace screener
