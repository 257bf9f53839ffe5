// The DQN learner in libtorch (autograd, FusedAdam): the reference
// implementation the OpenBLAS learner is tested against. Acting goes through
// MlpForward (Eigen).
#include <torch/torch.h>

#include <limits>
#include <tuple>

#include "models/torch/fused_adam.h"
#include "models/torch/torch_entries.h"

namespace screener {
namespace {

struct QNetImpl : torch::nn::Module {
  QNetImpl(std::int64_t in, std::int64_t h, std::int64_t out, bool relu_out)
      : l1(register_module("l1", torch::nn::Linear(in, h))),
        l2(register_module("l2", torch::nn::Linear(h, h))),
        l3(register_module("l3", torch::nn::Linear(h, out))),
        relu_out(relu_out) {}

  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor y = l3->forward(torch::relu(l2->forward(torch::relu(l1->forward(x)))));
    return relu_out ? torch::relu(y) : y;
  }

  void Plain(const float* x, float* y) const {
    MlpForward(
        l1->weight.data_ptr<float>(), l1->bias.data_ptr<float>(), l2->weight.data_ptr<float>(),
        l2->bias.data_ptr<float>(), l3->weight.data_ptr<float>(), l3->bias.data_ptr<float>(),
        static_cast<std::size_t>(l1->weight.size(1)), static_cast<std::size_t>(l1->weight.size(0)),
        static_cast<std::size_t>(l3->weight.size(0)), relu_out, x, y);
  }

  // The parameters in QPolicy::Weights order: w1, b1, w2, b2, w3, b3.
  std::vector<torch::Tensor> Ordered() const {
    return {l1->weight, l1->bias, l2->weight, l2->bias, l3->weight, l3->bias};
  }

  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr};
  bool relu_out;
};
TORCH_MODULE(QNet);

std::vector<const std::vector<float>*> Arrays(const QPolicy::Weights& w) {
  return {&w.w1, &w.b1, &w.w2, &w.b2, &w.w3, &w.b3};
}

// A float tensor of `rows` x `cols` from bytes (1 where nonzero).
torch::Tensor FromBytes(const std::vector<unsigned char>& v, std::int64_t rows, std::int64_t cols) {
  auto* data = const_cast<unsigned char*>(v.data());
  return torch::from_blob(data, {rows, cols}, torch::kUInt8).to(torch::kFloat);
}

// The TD targets r + gamma * max over allowed a' of q2(s', a'), or r alone for
// terminal transitions; `q2` is the target network's output on next_state.
torch::Tensor TdTargets(const torch::Tensor& q2, const DqnBatch& b, const DqnOptions& options) {
  const auto rows = static_cast<std::int64_t>(b.rows);
  const torch::Tensor mask = FromBytes(b.next_mask, rows, static_cast<std::int64_t>(b.num_actions));
  const torch::Tensor terminal = FromBytes(b.terminal, rows, 1).squeeze(1);
  const torch::Tensor reward = torch::from_blob(const_cast<float*>(b.reward.data()), {rows});
  torch::Tensor best;
  if (options.masking == MaskingMode::kAdditive) {
    best = std::get<0>(q2.masked_fill(mask == 0, -std::numeric_limits<float>::infinity()).max(1));
  } else {
    best = std::get<0>((q2 * mask).max(1));
  }
  best = torch::where(terminal > 0, torch::zeros_like(best), best);
  return reward + static_cast<float>(options.gamma) * best;
}

class TorchDqnLearner : public DqnLearner {
 public:
  TorchDqnLearner(std::size_t state_dim, std::size_t num_actions, const DqnOptions& options)
      : options_(options),
        state_dim_(static_cast<std::int64_t>(state_dim)),
        online_(state_dim_, options.hidden, static_cast<std::int64_t>(num_actions),
                options.masking == MaskingMode::kMultiplicative),
        target_(state_dim_, options.hidden, static_cast<std::int64_t>(num_actions),
                options.masking == MaskingMode::kMultiplicative),
        adam_(online_->Ordered(), options.learning_rate) {}

  void Load(const QPolicy::Weights& w) override {
    torch::NoGradGuard no_grad;
    const auto src = Arrays(w);
    const auto dst = online_->Ordered();
    for (std::size_t i = 0; i < dst.size(); ++i)
      std::copy(src[i]->begin(), src[i]->end(), dst[i].data_ptr<float>());
    SyncTarget();
  }
  void Save(QPolicy::Weights* w) const override {
    std::vector<float>* dst[] = {&w->w1, &w->b1, &w->w2, &w->b2, &w->w3, &w->b3};
    const auto src = online_->Ordered();
    for (std::size_t i = 0; i < src.size(); ++i) {
      const float* p = src[i].data_ptr<float>();
      dst[i]->assign(p, p + src[i].numel());
    }
  }
  void OnlineQ(const float* state, float* q) override { online_->Plain(state, q); }
  void TargetQ(const float* state, float* q) override { target_->Plain(state, q); }
  void SyncTarget() override {
    torch::NoGradGuard no_grad;
    const auto src = online_->parameters();
    auto dst = target_->parameters();
    for (std::size_t i = 0; i < src.size(); ++i) dst[i].copy_(src[i]);
  }
  double Update(const DqnBatch& b) override;

 private:
  DqnOptions options_;
  std::int64_t state_dim_;
  QNet online_, target_;
  FusedAdam adam_;
};

double TorchDqnLearner::Update(const DqnBatch& b) {
  const auto rows = static_cast<std::int64_t>(b.rows);
  auto* state = const_cast<float*>(b.state.data());
  auto* next_state = const_cast<float*>(b.next_state.data());
  auto* action = const_cast<std::int64_t*>(b.action.data());
  torch::Tensor y;
  {
    torch::NoGradGuard no_grad;
    y = TdTargets(target_->forward(torch::from_blob(next_state, {rows, state_dim_})), b, options_);
  }
  torch::Tensor q = online_->forward(torch::from_blob(state, {rows, state_dim_}))
                        .gather(1, torch::from_blob(action, {rows, 1}, torch::kInt64))
                        .squeeze(1);
  torch::Tensor loss = options_.huber ? torch::smooth_l1_loss(q, y) : torch::mse_loss(q, y);
  const double value = loss.item<double>();
  if (!std::isfinite(value)) return value;
  adam_.ZeroGrad();
  loss.backward();
  {
    torch::NoGradGuard no_grad;
    adam_.Step();
  }
  return value;
}

}  // namespace

std::unique_ptr<DqnLearner> MakeDqnLearnerWithTorch(std::size_t state_dim, std::size_t num_actions,
                                                    const DqnOptions& options) {
  return std::make_unique<TorchDqnLearner>(state_dim, num_actions, options);
}

}  // namespace screener
