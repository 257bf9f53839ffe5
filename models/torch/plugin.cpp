// The entry points of libscreener-torch.so, looked up by name through
// common/torch_plugin.h. Each is extern "C" (an unmangled name to look up)
// with C++ parameters, checked against the function type its caller uses.
// The training and loading entry points return their errors as Status; an
// exception from libtorch or an allocation (the DQN learner's construction,
// a learner's or classifier's later calls) reaches the caller as
// std::exception, as it did when libtorch was linked (DqnTrainer::Create and
// the classifier's Fit catch it).
#include <ATen/Parallel.h>

#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "common/build_info.h"
#include "common/torch_plugin.h"
#include "models/learn/classifier_internal.h"
#include "models/learn/torch_threads.h"
#include "models/text/any_encoder.h"
#include "models/torch/torch_entries.h"
#include "models/torch/torchscript_encoder.h"

extern "C" {

const char* screener_torch_build() {
  static const std::string build = screener::BuildId();
  return build.c_str();
}

void screener_torch_make_mlp_classifier(const screener::MlpOptions& options,
                                        std::unique_ptr<screener::Classifier>* out) {
  *out = screener::MakeMlpClassifierWithTorch(options);
}

void screener_torch_train_user_simulator(const std::vector<std::size_t>& questions,
                                         const std::vector<float>& targets,
                                         std::size_t num_questions, std::size_t dim,
                                         const screener::UserSimulatorOptions& options,
                                         std::uint64_t seed,
                                         screener::Result<screener::UserSimulator>* out) {
  *out =
      screener::TrainUserSimulatorWithTorch(questions, targets, num_questions, dim, options, seed);
}

void screener_torch_make_dqn_learner(std::size_t state_dim, std::size_t num_actions,
                                     const screener::DqnOptions& options,
                                     std::unique_ptr<screener::DqnLearner>* out) {
  *out = screener::MakeDqnLearnerWithTorch(state_dim, num_actions, options);
}

void screener_torch_load_torchscript_encoder(
    const std::string& module_path, const std::string& vocab_path,
    screener::Result<std::unique_ptr<screener::Encoder>>* out) {
  auto loaded = screener::TorchscriptEncoder::Load(module_path, vocab_path, {});
  if (!loaded.ok()) {
    *out = loaded.status();
    return;
  }
  *out = std::unique_ptr<screener::Encoder>(std::move(loaded).value());
}

int screener_torch_get_num_threads() { return at::get_num_threads(); }

void screener_torch_set_num_threads(int threads) { at::set_num_threads(threads); }

}  // extern "C"

// Each entry point has the type its caller casts the looked-up address to.
static_assert(std::is_same_v<decltype(&screener_torch_build), screener::TorchPluginBuildFn>);
static_assert(std::is_same_v<decltype(&screener_torch_make_mlp_classifier),
                             screener::classifier_internal::MakeMlpClassifierFn>);
static_assert(
    std::is_same_v<decltype(&screener_torch_train_user_simulator), screener::TrainUserSimulatorFn>);
static_assert(
    std::is_same_v<decltype(&screener_torch_make_dqn_learner), screener::MakeTorchDqnLearnerFn>);
static_assert(std::is_same_v<decltype(&screener_torch_load_torchscript_encoder),
                             screener::LoadTorchscriptEncoderFn>);
static_assert(
    std::is_same_v<decltype(&screener_torch_get_num_threads), screener::TorchGetThreadsFn>);
static_assert(
    std::is_same_v<decltype(&screener_torch_set_num_threads), screener::TorchSetThreadsFn>);
