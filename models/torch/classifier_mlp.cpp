// "mlp": one-hidden-layer perceptron trained with libtorch (the only
// classifier source that includes libtorch headers).
//
//   logit = W2 · dropout(relu(W1 x + b1)) + b2,   P(MCI) = sigmoid(logit)
//
// Training: full-batch Adam (lr 1e-3, weight decay 1e-4) for a fixed number of
// epochs (200) on the binary cross-entropy of the sigmoid output (computed as
// binary_cross_entropy_with_logits, the numerically stable form of
// sigmoid + BCE). No early stopping: a 20% hold-out of a 26-participant
// training set is 5 people, too few to pick an epoch without noise; a fixed
// budget with weight decay and dropout is the simpler, reproducible choice.
// The hidden size is chosen by inner stratified CV (mean test-fold AUC).
//
// Randomness (initial weights, dropout masks) comes from a CPU generator owned
// by the fit and seeded from the Fit() seed, not from torch::manual_seed():
// the global generator is shared with every other libtorch user in the
// process (user simulators, agents), so seeding it would neither isolate
// this fit nor leave theirs alone. Weights start from PyTorch's default
// nn::Linear distribution U(-1/sqrt(fan_in), 1/sqrt(fan_in)), redrawn from
// that generator. Training is in single precision (libtorch's default; the
// cost is in the first layer's matrix products, twice as fast as double);
// prediction evaluates the trained weights in double.
//
// After Fit() the weights are copied out and PredictProba() evaluates the
// network in plain C++, so it is const, thread-safe and torch-free.
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include "models/learn/classifier_internal.h"
#include "models/torch/torch_entries.h"

namespace screener::classifier_internal {
namespace {

struct MlpNetImpl : torch::nn::Module {
  MlpNetImpl(std::int64_t inputs, std::int64_t hidden_units)
      : hidden(register_module("hidden", torch::nn::Linear(inputs, hidden_units))),
        output(register_module("output", torch::nn::Linear(hidden_units, 1))) {}

  // Redraws every parameter from U(-1/sqrt(fan_in), 1/sqrt(fan_in)) with `gen`.
  void Initialize(at::Generator gen) {
    torch::NoGradGuard no_grad;
    const auto redraw = [&](torch::nn::Linear& layer) {
      const double bound = 1.0 / std::sqrt(static_cast<double>(layer->weight.size(1)));
      layer->weight.uniform_(-bound, bound, gen);
      layer->bias.uniform_(-bound, bound, gen);
    };
    redraw(hidden);
    redraw(output);
  }

  // Logits, shape [rows]. Dropout with probability `dropout` when > 0 (masks
  // from `gen`); pass 0 for evaluation.
  torch::Tensor forward(const torch::Tensor& x, double dropout, at::Generator gen) {
    torch::Tensor h = torch::relu(hidden->forward(x));
    if (dropout > 0.0) {
      const double keep = 1.0 - dropout;
      h = h * torch::empty_like(h).bernoulli_(keep, gen) / keep;
    }
    return output->forward(h).squeeze(1);
  }

  torch::nn::Linear hidden{nullptr};
  torch::nn::Linear output{nullptr};
};
TORCH_MODULE(MlpNet);

// Trained weights, evaluated without libtorch.
struct MlpWeights {
  std::size_t inputs = 0, hidden = 0;
  std::vector<double> w1;  // hidden x inputs, row-major
  std::vector<double> b1;  // hidden
  std::vector<double> w2;  // hidden
  double b2 = 0.0;

  double Logit(const double* x) const {
    double z = b2;
    for (std::size_t h = 0; h < hidden; ++h) {
      const double* w = w1.data() + h * inputs;
      double a = b1[h];
      for (std::size_t j = 0; j < inputs; ++j) a += w[j] * x[j];
      if (a > 0.0) z += w2[h] * a;
    }
    return z;
  }
};

double Sigmoid(double z) {
  if (z >= 0) return 1.0 / (1.0 + std::exp(-z));
  const double e = std::exp(z);
  return e / (1.0 + e);
}

torch::Tensor RowsTensor(const Matrix& x, const std::vector<std::size_t>& rows) {
  torch::Tensor t = torch::empty(
      {static_cast<std::int64_t>(rows.size()), static_cast<std::int64_t>(x.cols)}, torch::kFloat32);
  float* out = t.data_ptr<float>();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double* in = x.row(rows[k]);
    for (std::size_t j = 0; j < x.cols; ++j) out[k * x.cols + j] = static_cast<float>(in[j]);
  }
  return t;
}

class MlpClassifier final : public Classifier {
 public:
  explicit MlpClassifier(MlpOptions options) : options_(std::move(options)) {}

  const std::string& name() const override { return name_; }

  Status Fit(const Matrix& x, const std::vector<int>& y, std::uint64_t seed) override {
    fitted_ = false;
    SCREENER_RETURN_IF_ERROR(ValidateFitInput(name_, x, y));
    SCREENER_ASSIGN_OR_RETURN(
        const int k, EffectiveFolds(y, options_.inner_folds, name_ + " inner cross-validation"));
    const std::vector<Fold> folds = StratifiedFolds(y, k, DeriveSeed(seed, kStreamInnerFolds));
    const std::uint64_t model_seed = DeriveSeed(seed, kStreamModel);

    try {
      AtenThreadsScope threads(options_.num_threads);
      // Hidden size by inner CV; the grid is ascending and only a strictly
      // better AUC wins, so ties go to the smaller network.
      int best_hidden = options_.hidden_grid.front();
      double best_auc = -1.0;
      for (int hidden : options_.hidden_grid) {
        SCREENER_ASSIGN_OR_RETURN(
            const double auc,
            MeanFoldAuc(folds, y, [&](const Fold& fold) -> Result<std::vector<double>> {
              Result<MlpWeights> w = Train(x, y, fold.train, hidden, model_seed);
              if (!w.ok()) return w.status();
              std::vector<double> logits;
              for (std::size_t r : fold.test) logits.push_back(w->Logit(x.row(r)));
              return logits;
            }));
        if (auc > best_auc + 1e-12) {
          best_auc = auc;
          best_hidden = hidden;
        }
      }
      std::vector<std::size_t> all(x.rows);
      for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
      SCREENER_ASSIGN_OR_RETURN(weights_, Train(x, y, all, best_hidden, model_seed));
      hidden_ = best_hidden;
      inner_auc_ = best_auc;
    } catch (const std::exception& e) {
      return Status::Internal(name_ + ": libtorch: " + e.what());
    }
    fitted_ = true;
    return Status::Ok();
  }

  Result<std::vector<double>> PredictProba(const Matrix& x) const override {
    if (!fitted_) return Status::FailedPrecondition(name_ + ": PredictProba() before Fit()");
    SCREENER_RETURN_IF_ERROR(ValidatePredictInput(name_, x, weights_.inputs));
    std::vector<double> out(x.rows);
    for (std::size_t i = 0; i < x.rows; ++i) {
      const double p = Sigmoid(weights_.Logit(x.row(i)));
      out[i] = std::isfinite(p) ? std::clamp(p, 0.0, 1.0) : 0.5;
    }
    return out;
  }

  std::string HyperparametersJson() const override {
    if (!fitted_) return "{}";
    return "{\"hidden\": " + std::to_string(hidden_) +
           ", \"epochs\": " + std::to_string(options_.epochs) +
           ", \"dropout\": " + JsonNumber(options_.dropout) +
           ", \"learning_rate\": " + JsonNumber(options_.learning_rate) +
           ", \"weight_decay\": " + JsonNumber(options_.weight_decay) +
           ", \"inner_cv_auc\": " + JsonNumber(inner_auc_) + "}";
  }

 private:
  // Trains a network with `hidden` units on the rows `rows`; kInternal when
  // the loss stops being finite.
  Result<MlpWeights> Train(const Matrix& x, const std::vector<int>& y,
                           const std::vector<std::size_t>& rows, int hidden,
                           std::uint64_t seed) const {
    at::Generator gen = at::detail::createCPUGenerator(seed);
    MlpNet net(static_cast<std::int64_t>(x.cols), hidden);
    net->Initialize(gen);
    net->train();

    const torch::Tensor inputs = RowsTensor(x, rows);
    std::vector<float> labels;
    labels.reserve(rows.size());
    for (std::size_t r : rows) labels.push_back(static_cast<float>(y[r]));
    const torch::Tensor targets = torch::tensor(labels, torch::kFloat32);
    torch::optim::Adam optimizer(
        net->parameters(),
        torch::optim::AdamOptions(options_.learning_rate).weight_decay(options_.weight_decay));
    for (int epoch = 0; epoch < options_.epochs; ++epoch) {
      optimizer.zero_grad();
      const torch::Tensor logits = net->forward(inputs, options_.dropout, gen);
      torch::Tensor loss = torch::binary_cross_entropy_with_logits(logits, targets);
      const double value = loss.item<float>();
      if (!std::isfinite(value)) {
        return Status::Internal(name_ + ": training loss is not finite at epoch " +
                                std::to_string(epoch) + " (hidden " + std::to_string(hidden) + ")");
      }
      loss.backward();
      optimizer.step();
    }

    MlpWeights w;
    w.inputs = x.cols;
    w.hidden = static_cast<std::size_t>(hidden);
    const auto copy_out = [](const torch::Tensor& t) {
      const torch::Tensor c = t.detach().contiguous();
      const float* p = c.data_ptr<float>();
      return std::vector<double>(p, p + c.numel());
    };
    w.w1 = copy_out(net->hidden->weight);
    w.b1 = copy_out(net->hidden->bias);
    w.w2 = copy_out(net->output->weight);
    w.b2 = copy_out(net->output->bias)[0];
    for (const std::vector<double>* v : {&w.w1, &w.b1, &w.w2}) {
      for (double d : *v) {
        if (!std::isfinite(d)) return Status::Internal(name_ + ": trained weights are not finite");
      }
    }
    if (!std::isfinite(w.b2)) return Status::Internal(name_ + ": trained weights are not finite");
    return w;
  }

  const std::string name_ = "mlp";
  MlpOptions options_;
  // Fitted state.
  bool fitted_ = false;
  MlpWeights weights_;
  int hidden_ = 0;
  double inner_auc_ = 0.0;
};

}  // namespace

}  // namespace screener::classifier_internal

namespace screener {

std::unique_ptr<Classifier> MakeMlpClassifierWithTorch(const MlpOptions& options) {
  return std::make_unique<classifier_internal::MlpClassifier>(options);
}

}  // namespace screener
