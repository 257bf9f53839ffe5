// A multilayer perceptron trained in plain C++: forward and backward passes
// as CBLAS sgemm calls (OpenBLAS, which picks AVX2/AVX-512 kernels for the
// processor at run time), bias and ReLU in one pass after each product, and
// Adam in one pass over all parameters (models/learn/adam_step.h). Every
// buffer is allocated by the constructor and reused by every step.
//
// Layers compute y = W x + b with W row-major (outputs x inputs), as
// torch.nn.Linear stores it; hidden layers apply ReLU, the output layer too
// when `relu_out`. The ReLU derivative at 0 is 0, as in libtorch.
//
// Determinism: the same inputs give the same bits on one machine with the
// same OpenBLAS thread count (OpenBLAS splits products by rows and columns,
// never along the summed dimension, but its kernels differ by processor).
//
// Thread-safety: none; one network per thread. Forward, Backward and Predict
// write the network's own buffers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "common/random.h"

namespace screener {

// torch.nn.Linear's default initialisation of one layer with `fan_in`
// inputs from `rng`: every value of `weight`, then of `bias`, in order, drawn
// from U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
void InitializeLinear(std::span<float> weight, std::span<float> bias, std::size_t fan_in, Rng* rng);

class BlasMlp {
 public:
  // `sizes` = {inputs, hidden..., outputs}: at least two entries, all > 0
  // (checked by the caller). Forward takes up to `max_rows` rows at once.
  // Parameters start at zero; see InitializeUniform.
  BlasMlp(std::vector<std::size_t> sizes, bool relu_out, std::size_t max_rows);

  std::size_t num_layers() const { return sizes_.size() - 1; }
  std::size_t inputs() const { return sizes_.front(); }
  std::size_t outputs() const { return sizes_.back(); }
  std::size_t max_rows() const { return max_rows_; }

  // Every parameter in one array: per layer its weight (row-major) then its
  // bias. grads() has the same layout; it starts at zero, Backward adds to
  // it and BlasAdam::Step sets it back to zero (libtorch's accumulation,
  // with zero_grad fused into the step).
  std::span<float> params() { return params_; }
  std::span<const float> params() const { return params_; }
  std::span<float> grads() { return grads_; }
  std::span<const float> grads() const { return grads_; }
  // Layer `layer`'s weight (outputs x inputs, row-major) and bias.
  std::span<float> weight(std::size_t layer) {
    return {params_.data() + offsets_[layer], sizes_[layer] * sizes_[layer + 1]};
  }
  std::span<const float> weight(std::size_t layer) const {
    return {params_.data() + offsets_[layer], sizes_[layer] * sizes_[layer + 1]};
  }
  std::span<float> bias(std::size_t layer) {
    return {weight(layer).data() + weight(layer).size(), sizes_[layer + 1]};
  }
  std::span<const float> bias(std::size_t layer) const {
    return {weight(layer).data() + weight(layer).size(), sizes_[layer + 1]};
  }

  // InitializeLinear on every layer, first to last.
  void InitializeUniform(Rng* rng);

  // The outputs for `rows` inputs `x` (rows x inputs(), row-major): rows x
  // outputs(), owned by the network and valid until the next Forward. Keeps
  // the activations for Backward. Precondition: 1 <= rows <= max_rows().
  const float* Forward(const float* x, std::size_t rows);

  // Adds to grads() the gradient of a loss whose derivative with respect to
  // the last Forward's outputs is `dy` (same shape as those outputs).
  void Backward(const float* dy);
  // Backward for a `dy` that is zero but in one column per row: d[k] at
  // (k, column[k]), as for a loss on one selected output per row (a DQN's
  // chosen action). Skips the output layer's two products.
  void BackwardSelected(const std::int64_t* column, const float* d);

  // The outputs for one input, into `y`; leaves Forward's activations alone.
  void Predict(const float* x, float* y);

 private:
  void BackwardFrom(std::size_t top);

  std::vector<std::size_t> sizes_;
  bool relu_out_;
  std::size_t max_rows_;
  std::size_t rows_ = 0;              // of the last Forward
  std::vector<std::size_t> offsets_;  // of each layer's weight in params_
  std::vector<float> params_, grads_;
  std::vector<std::vector<float>> acts_;      // acts_[l]: max_rows x sizes_[l]; [0] the input
  std::vector<float> delta_, delta_prev_;     // max_rows x widest layer
  std::vector<float> predict_a_, predict_b_;  // widest layer
};

// Adam over every parameter of one BlasMlp (the arithmetic of FusedAdam);
// each Step consumes the network's grads() and leaves them at zero.
class BlasAdam {
 public:
  BlasAdam(std::size_t num_params, double lr) : m_(num_params), v_(num_params), lr_(lr) {}
  // One update of `net`'s parameters from its grads().
  void Step(BlasMlp* net);
  std::int64_t steps() const { return t_; }

 private:
  std::vector<float> m_, v_;
  double lr_;
  std::int64_t t_ = 0;
};

}  // namespace screener
