// Small libtorch helpers shared by the simulator and the DQN. Internal to
// screener_models.
#pragma once

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <cmath>
#include <initializer_list>
#include <vector>

namespace screener {

// Redraws every weight and bias of `layers`, in order, from
// U(-1/sqrt(fan_in), 1/sqrt(fan_in)) with `gen` (libtorch's default
// initialisation, but from a generator the caller seeded).
inline void InitializeUniform(std::initializer_list<torch::nn::Linear*> layers, at::Generator gen) {
  torch::NoGradGuard no_grad;
  for (torch::nn::Linear* layer : layers) {
    const double bound = 1.0 / std::sqrt(static_cast<double>((*layer)->weight.size(1)));
    (*layer)->weight.uniform_(-bound, bound, gen);
    (*layer)->bias.uniform_(-bound, bound, gen);
  }
}

// A float tensor's values in row-major order.
inline std::vector<float> ToVector(const torch::Tensor& t) {
  torch::Tensor c = t.contiguous();
  return {c.data_ptr<float>(), c.data_ptr<float>() + c.numel()};
}

}  // namespace screener
