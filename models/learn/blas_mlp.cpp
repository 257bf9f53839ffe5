// BlasMlp: sgemm for every product, fused element-wise passes between them.
#include "models/learn/blas_mlp.h"

#include <cblas.h>

#include <algorithm>
#include <cmath>

#include "models/learn/adam_step.h"
#include "models/learn/cpu_dispatch.h"

namespace screener {
namespace {

// y[r][j] = y[r][j] + b[j], then max(., 0) when `relu`.
SCREENER_CPU_CLONES void AddBiasRelu(float* __restrict y, const float* __restrict b,
                                     std::size_t rows, std::size_t n, bool relu) {
  for (std::size_t r = 0; r < rows; ++r, y += n) {
    if (relu) {
      for (std::size_t j = 0; j < n; ++j) y[j] = std::max(y[j] + b[j], 0.0f);
    } else {
      for (std::size_t j = 0; j < n; ++j) y[j] += b[j];
    }
  }
}

// d[i] = 0 where the ReLU output a[i] is not positive (libtorch's rule).
SCREENER_CPU_CLONES void ReluBackward(float* __restrict d, const float* __restrict a,
                                      std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) d[i] = a[i] > 0.0f ? d[i] : 0.0f;
}

// s[j] += sum over rows of d[r][j].
SCREENER_CPU_CLONES void AddColumnSums(const float* __restrict d, std::size_t rows, std::size_t n,
                                       float* __restrict s) {
  for (std::size_t r = 0; r < rows; ++r, d += n)
    for (std::size_t j = 0; j < n; ++j) s[j] += d[j];
}

// y += a x.
SCREENER_CPU_CLONES void Axpy(float a, const float* __restrict x, float* __restrict y,
                              std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] += a * x[i];
}

// y = a x.
SCREENER_CPU_CLONES void Scale(float a, const float* __restrict x, float* __restrict y,
                               std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) y[i] = a * x[i];
}

int I(std::size_t n) { return static_cast<int>(n); }

}  // namespace

BlasMlp::BlasMlp(std::vector<std::size_t> sizes, bool relu_out, std::size_t max_rows)
    : sizes_(std::move(sizes)), relu_out_(relu_out), max_rows_(max_rows) {
  std::size_t total = 0, widest = 0;
  for (std::size_t l = 0; l < num_layers(); ++l) {
    offsets_.push_back(total);
    total += (sizes_[l] + 1) * sizes_[l + 1];
  }
  params_.assign(total, 0.0f);
  grads_.assign(total, 0.0f);
  for (std::size_t s : sizes_) {
    acts_.emplace_back(max_rows_ * s, 0.0f);
    widest = std::max(widest, s);
  }
  delta_.assign(max_rows_ * widest, 0.0f);
  delta_prev_.assign(max_rows_ * widest, 0.0f);
  predict_a_.assign(widest, 0.0f);
  predict_b_.assign(widest, 0.0f);
}

void InitializeLinear(std::span<float> weight, std::span<float> bias, std::size_t fan_in,
                      Rng* rng) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  for (float& w : weight) w = static_cast<float>(rng->Uniform(-bound, bound));
  for (float& b : bias) b = static_cast<float>(rng->Uniform(-bound, bound));
}

void BlasMlp::InitializeUniform(Rng* rng) {
  for (std::size_t l = 0; l < num_layers(); ++l)
    InitializeLinear(weight(l), bias(l), sizes_[l], rng);
}

const float* BlasMlp::Forward(const float* x, std::size_t rows) {
  rows_ = rows;
  std::copy(x, x + rows * inputs(), acts_[0].begin());
  for (std::size_t l = 0; l < num_layers(); ++l) {
    const std::size_t in = sizes_[l], out = sizes_[l + 1];
    float* y = acts_[l + 1].data();
    // y = a W^T: rows x out.
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasTrans, I(rows), I(out), I(in), 1.0f,
                acts_[l].data(), I(in), weight(l).data(), I(in), 0.0f, y, I(out));
    AddBiasRelu(y, bias(l).data(), rows, out, l + 1 < num_layers() || relu_out_);
  }
  return acts_.back().data();
}

void BlasMlp::Backward(const float* dy) {
  std::copy(dy, dy + rows_ * outputs(), delta_.begin());
  if (relu_out_) ReluBackward(delta_.data(), acts_.back().data(), rows_ * outputs());
  BackwardFrom(num_layers());
}

void BlasMlp::BackwardSelected(const std::int64_t* column, const float* d) {
  const std::size_t last = num_layers() - 1, in = sizes_[last], out = outputs();
  const float* y = acts_.back().data();
  const float* a = acts_[last].data();
  float* dw = grads_.data() + offsets_[last];
  float* db = dw + in * out;
  for (std::size_t k = 0; k < rows_; ++k) {
    const auto j = static_cast<std::size_t>(column[k]);
    const float dk = relu_out_ && !(y[k * out + j] > 0.0f) ? 0.0f : d[k];
    // Row j of dW gains dk * a[k]; row k of the next delta is dk * W[j].
    Axpy(dk, a + k * in, dw + j * in, in);
    db[j] += dk;
    Scale(dk, weight(last).data() + j * in, delta_.data() + k * in, in);
  }
  ReluBackward(delta_.data(), a, rows_ * in);
  BackwardFrom(last);
}

// Layers below `top`, with delta_ holding dL/d(output of layer top - 1).
void BlasMlp::BackwardFrom(std::size_t top) {
  const std::size_t rows = rows_;
  for (std::size_t l = top; l-- > 0;) {
    const std::size_t in = sizes_[l], out = sizes_[l + 1];
    float* dw = grads_.data() + offsets_[l];
    // dW += delta^T a: out x in; db += column sums of delta.
    cblas_sgemm(CblasRowMajor, CblasTrans, CblasNoTrans, I(out), I(in), I(rows), 1.0f,
                delta_.data(), I(out), acts_[l].data(), I(in), 1.0f, dw, I(in));
    AddColumnSums(delta_.data(), rows, out, dw + in * out);
    if (l == 0) break;
    // delta_prev = delta W, masked by the ReLU of layer l's input.
    cblas_sgemm(CblasRowMajor, CblasNoTrans, CblasNoTrans, I(rows), I(in), I(out), 1.0f,
                delta_.data(), I(out), weight(l).data(), I(in), 0.0f, delta_prev_.data(), I(in));
    ReluBackward(delta_prev_.data(), acts_[l].data(), rows * in);
    delta_.swap(delta_prev_);
  }
}

void BlasMlp::Predict(const float* x, float* y) {
  const float* a = x;
  for (std::size_t l = 0; l < num_layers(); ++l) {
    const std::size_t in = sizes_[l], out = sizes_[l + 1];
    const bool last = l + 1 == num_layers();
    float* o = last ? y : (l % 2 == 0 ? predict_a_.data() : predict_b_.data());
    cblas_sgemv(CblasRowMajor, CblasNoTrans, I(out), I(in), 1.0f, weight(l).data(), I(in), a, 1,
                0.0f, o, 1);
    AddBiasRelu(o, bias(l).data(), 1, out, !last || relu_out_);
    a = o;
  }
}

void BlasAdam::Step(BlasMlp* net) {
  ++t_;
  AdamUpdate(net->params().data(), net->grads().data(), m_.data(), v_.data(), m_.size(),
             AdamConstantsAt(lr_, t_), 0.0f, /*clear_gradient=*/true);
}

}  // namespace screener
