// BlasMlp and BlasAdam against libtorch's autograd and torch::optim::Adam on
// the same weights, inputs and gradients.
#include "models/learn/blas_mlp.h"

#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace screener {
namespace {

std::vector<float> Normals(std::size_t n, Rng* rng) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(rng->Normal());
  return v;
}

torch::Tensor Tensor(std::span<const float> v, const std::vector<std::int64_t>& shape) {
  return torch::from_blob(const_cast<float*>(v.data()), shape).clone();
}

// The same network in libtorch: one (weight, bias) pair per layer.
struct TorchMlp {
  std::vector<torch::Tensor> w, b;
  bool relu_out;

  TorchMlp(const BlasMlp& net, const std::vector<std::size_t>& sizes, bool relu) : relu_out(relu) {
    for (std::size_t l = 0; l + 1 < sizes.size(); ++l) {
      const auto in = static_cast<std::int64_t>(sizes[l]),
                 out = static_cast<std::int64_t>(sizes[l + 1]);
      w.push_back(Tensor(net.weight(l), {out, in}).requires_grad_(true));
      b.push_back(Tensor(net.bias(l), {out}).requires_grad_(true));
    }
  }
  torch::Tensor Forward(torch::Tensor x) {
    for (std::size_t l = 0; l < w.size(); ++l) {
      x = torch::nn::functional::linear(x, w[l], b[l]);
      if (l + 1 < w.size() || relu_out) x = torch::relu(x);
    }
    return x;
  }
};

void ExpectNear(std::span<const float> got, const torch::Tensor& want, double tol,
                const char* what) {
  const torch::Tensor c = want.contiguous();
  ASSERT_EQ(static_cast<std::int64_t>(got.size()), c.numel()) << what;
  const float* p = c.data_ptr<float>();
  for (std::size_t i = 0; i < got.size(); ++i)
    ASSERT_NEAR(got[i], p[i], tol * (1.0 + std::fabs(p[i]))) << what << " [" << i << "]";
}

class BlasMlpGradientTest : public ::testing::TestWithParam<bool> {};

TEST_P(BlasMlpGradientTest, ForwardAndGradientsMatchLibtorch) {
  const std::vector<std::size_t> sizes = {13, 9, 7, 5};
  const std::size_t rows = 6;
  BlasMlp net(sizes, GetParam(), 8);
  Rng rng(11);
  net.InitializeUniform(&rng);
  const std::vector<float> x = Normals(rows * sizes.front(), &rng);
  const std::vector<float> dy = Normals(rows * sizes.back(), &rng);
  const float* y = net.Forward(x.data(), rows);
  net.Backward(dy.data());

  TorchMlp ref(net, sizes, GetParam());
  const auto r = static_cast<std::int64_t>(rows);
  torch::Tensor ty = ref.Forward(Tensor(x, {r, 13}));
  ty.backward(Tensor(dy, {r, 5}));
  ExpectNear({y, rows * sizes.back()}, ty.detach(), 1e-5, "output");
  // The output ReLU must have cut something, or the test would not see it.
  if (GetParam()) {
    EXPECT_GT((ty == 0).sum().item<int>(), 0);
  }
  const std::span<const float> g = net.grads();
  std::size_t at = 0;
  for (std::size_t l = 0; l < ref.w.size(); ++l) {
    ExpectNear(g.subspan(at, ref.w[l].numel()), ref.w[l].grad(), 1e-5, "weight grad");
    at += static_cast<std::size_t>(ref.w[l].numel());
    ExpectNear(g.subspan(at, ref.b[l].numel()), ref.b[l].grad(), 1e-5, "bias grad");
    at += static_cast<std::size_t>(ref.b[l].numel());
  }
}

INSTANTIATE_TEST_SUITE_P(OutputRelu, BlasMlpGradientTest, ::testing::Bool());

// One selected output per row (a DQN's action): the same gradients as the
// dense Backward on a dy that is zero elsewhere.
TEST_P(BlasMlpGradientTest, BackwardSelectedEqualsBackwardOnAOneHotGradient) {
  const std::vector<std::size_t> sizes = {10, 8, 6, 4};
  BlasMlp dense(sizes, GetParam(), 5), selected(sizes, GetParam(), 5);
  Rng rng(21);
  dense.InitializeUniform(&rng);
  std::copy(dense.params().begin(), dense.params().end(), selected.params().begin());
  const std::vector<float> x = Normals(std::size_t{5} * 10, &rng), d = Normals(5, &rng);
  const std::vector<std::int64_t> column = {3, 0, 3, 2, 1};  // row 2 repeats column 3
  std::vector<float> dy(std::size_t{5} * 4, 0.0f);
  for (std::size_t k = 0; k < 5; ++k) dy[k * 4 + static_cast<std::size_t>(column[k])] = d[k];
  dense.Forward(x.data(), 5);
  dense.Backward(dy.data());
  selected.Forward(x.data(), 5);
  selected.BackwardSelected(column.data(), d.data());
  for (std::size_t i = 0; i < dense.grads().size(); ++i)
    ASSERT_NEAR(selected.grads()[i], dense.grads()[i], 1e-6) << i;
  EXPECT_GT(std::count(dense.grads().begin(), dense.grads().end(), 0.0f), 0);
}

TEST(BlasMlpTest, PredictEqualsForwardOnOneRowAndLeavesTheBatchAlone) {
  BlasMlp net({6, 8, 8, 3}, false, 4);
  Rng rng(3);
  net.InitializeUniform(&rng);
  const std::vector<float> x = Normals(std::size_t{4} * 6, &rng);
  const float* y = net.Forward(x.data(), 4);
  const std::vector<float> batch(y, y + 12);
  float one[3];
  net.Predict(x.data() + 6, one);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(one[a], batch[3 + a], 1e-6);
  EXPECT_EQ(std::vector<float>(y, y + 12), batch);
}

TEST(BlasMlpTest, InitializationIsTorchsBoundsAndTheSameForASeed) {
  BlasMlp a({400, 30, 2}, false, 1), b({400, 30, 2}, false, 1), c({400, 30, 2}, false, 1);
  Rng ra(5), rb(5), rc(6);
  a.InitializeUniform(&ra);
  b.InitializeUniform(&rb);
  c.InitializeUniform(&rc);
  EXPECT_TRUE(std::equal(a.params().begin(), a.params().end(), b.params().begin()));
  EXPECT_FALSE(std::equal(a.params().begin(), a.params().end(), c.params().begin()));
  float max1 = 0, max2 = 0;
  for (float w : a.weight(0)) max1 = std::max(max1, std::fabs(w));
  for (float w : a.bias(1)) max2 = std::max(max2, std::fabs(w));
  EXPECT_LE(max1, 1.0f / 20.0f);  // 1 / sqrt(400)
  EXPECT_GT(max1, 0.9f / 20.0f);  // 12,000 draws reach near the bound
  EXPECT_LE(max2, 1.0f / std::sqrt(30.0f));
}

TEST(BlasAdamTest, StepsMatchTorchOptimAdam) {
  BlasMlp net({5, 4, 3}, false, 2);
  Rng rng(8);
  net.InitializeUniform(&rng);
  torch::Tensor p = Tensor(net.params(), {static_cast<std::int64_t>(net.params().size())});
  p.requires_grad_(true);
  torch::optim::Adam ref({p}, torch::optim::AdamOptions(1e-2));
  BlasAdam adam(net.params().size(), 1e-2);
  for (int step = 0; step < 5; ++step) {
    const std::vector<float> g = Normals(net.params().size(), &rng);
    std::copy(g.begin(), g.end(), net.grads().begin());
    adam.Step(&net);
    p.mutable_grad() = Tensor(g, {p.numel()});
    ref.step();
    ExpectNear(net.params(), p.detach(), 1e-6, "parameters");
    EXPECT_TRUE(
        std::all_of(net.grads().begin(), net.grads().end(), [](float v) { return v == 0; }));
  }
  EXPECT_EQ(adam.steps(), 5);
}

}  // namespace
}  // namespace screener
