// Adam as one fused, vectorised pass per parameter tensor. Internal to
// screener_models (the DQN and the user simulators).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "models/learn/adam_step.h"

namespace screener {

// Adam (Kingma & Ba 2015, the defaults beta1 0.9, beta2 0.999, eps 1e-8) as
// one fused pass per parameter tensor. libtorch 1.13's torch::optim::Adam
// runs about ten separate element-wise kernels per tensor and took 2.9 ms
// per step for this network on the development machine, twice the forward
// and backward passes together; the fused pass (models/learn/adam_step.h, vectorised for the
// processor at run time) does the same arithmetic in about a fifth of the time.
class FusedAdam {
 public:
  // `l2` adds the gradient of l2 * sum(w^2) (that is 2 * l2 * w) to every
  // parameter's gradient, so an L2 penalty needs no extra autograd graph.
  FusedAdam(std::vector<torch::Tensor> params, double lr, double l2 = 0.0)
      : params_(std::move(params)), lr_(lr), l2_(l2) {
    for (const auto& p : params_) {
      m_.emplace_back(static_cast<std::size_t>(p.numel()), 0.0f);
      v_.emplace_back(static_cast<std::size_t>(p.numel()), 0.0f);
    }
  }
  void ZeroGrad() {
    for (auto& p : params_)
      if (p.grad().defined()) p.mutable_grad().zero_();
  }
  void Step() {
    ++t_;
    const AdamConstants c = AdamConstantsAt(lr_, t_);
    for (std::size_t i = 0; i < params_.size(); ++i) {
      torch::Tensor& p = params_[i];
      if (!p.grad().defined()) continue;
      AdamUpdate(p.data_ptr<float>(), p.mutable_grad().data_ptr<float>(), m_[i].data(),
                 v_[i].data(), m_[i].size(), c, static_cast<float>(l2_));
    }
  }

 private:
  std::vector<torch::Tensor> params_;
  std::vector<std::vector<float>> m_, v_;
  double lr_, l2_;
  std::int64_t t_ = 0;
};

}  // namespace screener
