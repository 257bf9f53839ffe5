// User simulator training with libtorch (models/trainer/user_simulator_trainer.h
// states the contract); the weights are exported to the plain-C++ UserSimulator.
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "common/random.h"
#include "models/torch/fused_adam.h"
#include "models/torch/torch_entries.h"
#include "models/torch/torch_util.h"

namespace screener {
namespace {

struct SimNetImpl : torch::nn::Module {
  SimNetImpl(std::int64_t d, std::int64_t h, std::int64_t c)
      : l1(register_module("l1", torch::nn::Linear(d, h))),
        l2(register_module("l2", torch::nn::Linear(h, h))),
        l3(register_module("l3", torch::nn::Linear(h, c))) {}

  void Initialize(at::Generator gen) { InitializeUniform({&l1, &l2, &l3}, gen); }

  torch::Tensor forward(const torch::Tensor& x) {
    return l3->forward(torch::relu(l2->forward(torch::relu(l1->forward(x)))));
  }

  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr};
};
TORCH_MODULE(SimNet);

// One-hot rows for `idx` (into `questions`) and their targets.
void Batch(const std::vector<std::size_t>& questions, const std::vector<float>& targets,
           const std::vector<std::size_t>& idx, std::size_t d, std::size_t c, torch::Tensor* x,
           torch::Tensor* y) {
  const auto n = static_cast<std::int64_t>(idx.size());
  *x = torch::zeros({n, static_cast<std::int64_t>(d)}, torch::kFloat32);
  *y = torch::empty({n, static_cast<std::int64_t>(c)}, torch::kFloat32);
  float* xp = x->data_ptr<float>();
  float* yp = y->data_ptr<float>();
  for (std::size_t k = 0; k < idx.size(); ++k) {
    xp[k * d + questions[idx[k]]] = 1.0f;
    std::memcpy(yp + k * c, targets.data() + idx[k] * c, c * sizeof(float));
  }
}

// The training turns: question indices and their target vectors (`dim`
// floats each).
struct SimulatorData {
  const std::vector<std::size_t>& questions;
  const std::vector<float>& targets;
  std::size_t num_questions;
  std::size_t dim;

  void MakeBatch(const std::vector<std::size_t>& idx, torch::Tensor* x, torch::Tensor* y) const {
    Batch(questions, targets, idx, num_questions, dim, x, y);
  }
};

Status CheckSimulatorInputs(const SimulatorData& d, const UserSimulatorOptions& options) {
  if (d.questions.empty()) return Status::InvalidArgument("user simulator: no turns to train on");
  if (d.num_questions == 0 || d.dim == 0)
    return Status::InvalidArgument("user simulator: catalogue size and dimension must be > 0");
  if (d.targets.size() != d.questions.size() * d.dim)
    return Status::InvalidArgument("user simulator: " + std::to_string(d.targets.size()) +
                                   " target values for " + std::to_string(d.questions.size()) +
                                   " turns of dimension " + std::to_string(d.dim));
  for (std::size_t i = 0; i < d.questions.size(); ++i)
    if (d.questions[i] >= d.num_questions)
      return Status::InvalidArgument("user simulator: turn " + std::to_string(i) +
                                     " asks question " + std::to_string(d.questions[i]) +
                                     ", catalogue has " + std::to_string(d.num_questions));
  for (float v : d.targets)
    if (!std::isfinite(v)) return Status::InvalidArgument("user simulator: non-finite target");
  if (options.hidden < 1 || options.max_epochs < 1 || options.batch_size < 1 ||
      options.patience < 1 || !(options.learning_rate > 0) || options.l2 < 0 ||
      options.holdout_fraction < 0 || options.holdout_fraction >= 1)
    return Status::InvalidArgument("user simulator: options out of range");
  return Status::Ok();
}

// Turn indices, shuffled, split into held-out and training turns.
struct HoldoutSplit {
  std::vector<std::size_t> hold;
  std::vector<std::size_t> train;
};

HoldoutSplit SplitHoldout(std::size_t n, double holdout_fraction, Rng& rng) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  rng.Shuffle(&order);
  std::size_t n_hold = 0;
  if (n >= 8 && holdout_fraction > 0)
    n_hold = std::max<std::size_t>(1, static_cast<std::size_t>(holdout_fraction * n));
  return {std::vector<std::size_t>(order.begin(), order.begin() + n_hold),
          std::vector<std::size_t>(order.begin() + n_hold, order.end())};
}

// One pass over `train` (shuffled first) in mini-batches.
Status TrainSimulatorEpoch(const SimulatorData& d, int batch_size, Rng& rng, SimNet& net,
                           FusedAdam& opt, std::vector<std::size_t>* train) {
  rng.Shuffle(train);
  for (std::size_t start = 0; start < train->size();
       start += static_cast<std::size_t>(batch_size)) {
    const std::size_t end = std::min(train->size(), start + static_cast<std::size_t>(batch_size));
    std::vector<std::size_t> idx(train->begin() + static_cast<std::ptrdiff_t>(start),
                                 train->begin() + static_cast<std::ptrdiff_t>(end));
    torch::Tensor bx, by;
    d.MakeBatch(idx, &bx, &by);
    torch::AutoGradMode grad(true);
    opt.ZeroGrad();
    torch::Tensor loss = torch::mse_loss(net->forward(bx), by);
    if (!std::isfinite(loss.item<double>()))
      return Status::Internal("user simulator: training loss became non-finite");
    loss.backward();
    {
      torch::NoGradGuard step_guard;
      opt.Step();
    }
  }
  return Status::Ok();
}

// Keeps the parameters of the epoch with the lowest held-out loss.
class BestParameters {
 public:
  // Records held-out loss `h`; returns whether `patience` epochs have now
  // passed without improvement.
  bool ShouldStop(double h, SimNet& net, int patience) {
    if (h < best_hold_) {
      best_hold_ = h;
      since_best_ = 0;
      best_.clear();
      for (const auto& p : net->parameters()) best_.push_back(p.detach().clone());
      return false;
    }
    return ++since_best_ >= patience;
  }
  // Copies the best parameters (if any were recorded) into `net`.
  void Restore(SimNet& net) const {
    if (best_.empty()) return;
    auto params = net->parameters();
    for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(best_[i]);
  }

 private:
  std::vector<torch::Tensor> best_;
  double best_hold_ = std::numeric_limits<double>::infinity();
  int since_best_ = 0;
};

// Trains up to options.max_epochs epochs; with held-out turns (hx, hy),
// stops after options.patience epochs without improvement and keeps the
// best epoch's parameters. Returns the number of epochs run.
Result<int> RunSimulatorEpochs(const SimulatorData& d, const UserSimulatorOptions& options,
                               Rng& rng, SimNet& net, FusedAdam& opt,
                               std::vector<std::size_t>* train, bool has_hold,
                               const torch::Tensor& hx, const torch::Tensor& hy) {
  BestParameters best;
  int epochs = 0;
  for (int epoch = 0; epoch < options.max_epochs; ++epoch) {
    ++epochs;
    SCREENER_RETURN_IF_ERROR(TrainSimulatorEpoch(d, options.batch_size, rng, net, opt, train));
    if (!has_hold) continue;
    const double h = torch::mse_loss(net->forward(hx), hy).item<double>();
    if (best.ShouldStop(h, net, options.patience)) break;
  }
  best.Restore(net);
  return epochs;
}

UserSimulator::Weights WeightsOf(SimNet& net, const SimulatorData& d, int hidden) {
  UserSimulator::Weights w;
  w.num_questions = d.num_questions;
  w.dim = d.dim;
  w.hidden = static_cast<std::size_t>(hidden);
  w.w1 = ToVector(net->l1->weight);
  w.b1 = ToVector(net->l1->bias);
  w.w2 = ToVector(net->l2->weight);
  w.b2 = ToVector(net->l2->bias);
  w.w3 = ToVector(net->l3->weight);
  w.b3 = ToVector(net->l3->bias);
  return w;
}

}  // namespace

Result<UserSimulator> TrainUserSimulatorWithTorch(const std::vector<std::size_t>& questions,
                                                  const std::vector<float>& targets,
                                                  std::size_t num_questions, std::size_t dim,
                                                  const UserSimulatorOptions& options,
                                                  std::uint64_t seed) {
  const SimulatorData data{questions, targets, num_questions, dim};
  SCREENER_RETURN_IF_ERROR(CheckSimulatorInputs(data, options));
  try {
    torch::NoGradGuard no_grad;  // evaluation; training steps re-enable autograd
    Rng rng(DeriveSeed(seed, 1));
    HoldoutSplit split = SplitHoldout(questions.size(), options.holdout_fraction, rng);
    const bool has_hold = !split.hold.empty();
    at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(DeriveSeed(seed, 2));
    SimNet net(static_cast<std::int64_t>(num_questions), options.hidden,
               static_cast<std::int64_t>(dim));
    net->Initialize(gen);
    // Adam on MSE + l2 * (sum of squared weights); the penalty's gradient is
    // added inside the fused step.
    FusedAdam opt(net->parameters(), options.learning_rate, options.l2);
    torch::Tensor hx, hy, tx, ty;
    if (has_hold) data.MakeBatch(split.hold, &hx, &hy);
    data.MakeBatch(split.train, &tx, &ty);

    SCREENER_ASSIGN_OR_RETURN(const int epochs, RunSimulatorEpochs(data, options, rng, net, opt,
                                                                   &split.train, has_hold, hx, hy));
    UserSimulatorReport report;
    report.turns = static_cast<int>(questions.size());
    report.epochs = epochs;
    report.train_mse = torch::mse_loss(net->forward(tx), ty).item<double>();
    report.holdout_mse = has_hold ? torch::mse_loss(net->forward(hx), hy).item<double>() : 0.0;
    return UserSimulator::FromWeights(WeightsOf(net, data, options.hidden), report);
  } catch (const std::exception& e) {
    return Status::Internal(std::string("user simulator: libtorch failed: ") + e.what());
  }
}

}  // namespace screener
