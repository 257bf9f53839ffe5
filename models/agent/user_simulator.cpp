// UserSimulator: inference on exported weights (training is
// models/torch/user_simulator_trainer.cpp).
#include "models/agent/user_simulator.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace screener {
namespace {

constexpr char kSimulatorMagic[8] = {'S', 'C', 'R', 'U', 'S', 'I', 'M', '1'};

}  // namespace

Result<UserSimulator> UserSimulator::FromWeights(Weights w, const UserSimulatorReport& report) {
  const std::size_t d = w.num_questions, c = w.dim, h = w.hidden;
  if (d == 0 || c == 0 || h == 0 || w.w1.size() != h * d || w.b1.size() != h ||
      w.w2.size() != h * h || w.b2.size() != h || w.w3.size() != c * h || w.b3.size() != c)
    return Status::InvalidArgument("user simulator: weight shapes disagree");
  UserSimulator sim;
  sim.num_questions_ = d;
  sim.dim_ = c;
  sim.hidden_ = h;
  sim.w1_ = std::move(w.w1);
  sim.b1_ = std::move(w.b1);
  sim.w2_ = std::move(w.w2);
  sim.b2_ = std::move(w.b2);
  sim.w3_ = std::move(w.w3);
  sim.b3_ = std::move(w.b3);
  sim.report_ = report;
  return sim;
}

void UserSimulator::Predict(std::size_t question, float* out) const {
  const std::size_t h = hidden_;
  std::vector<float> a1(h), a2(h);
  for (std::size_t i = 0; i < h; ++i)
    a1[i] = std::max(0.0f, w1_[i * num_questions_ + question] + b1_[i]);
  for (std::size_t i = 0; i < h; ++i) {
    float s = b2_[i];
    const float* w = w2_.data() + i * h;
    for (std::size_t j = 0; j < h; ++j) s += w[j] * a1[j];
    a2[i] = std::max(0.0f, s);
  }
  for (std::size_t k = 0; k < dim_; ++k) {
    float s = b3_[k];
    const float* w = w3_.data() + k * h;
    for (std::size_t j = 0; j < h; ++j) s += w[j] * a2[j];
    out[k] = s;
  }
}

std::vector<float> UserSimulator::FirstLayerSummary(std::size_t question) const {
  std::vector<float> out(hidden_);
  for (std::size_t i = 0; i < hidden_; ++i) out[i] = w1_[i * num_questions_ + question];
  return out;
}

std::string UserSimulator::Serialize() const {
  std::string out(kSimulatorMagic, sizeof(kSimulatorMagic));
  auto put_u64 = [&](std::uint64_t v) { out.append(reinterpret_cast<const char*>(&v), 8); };
  auto put_vec = [&](const std::vector<float>& v) {
    out.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  };
  put_u64(num_questions_);
  put_u64(dim_);
  put_u64(hidden_);
  for (const auto* v : {&w1_, &b1_, &w2_, &b2_, &w3_, &b3_}) put_vec(*v);
  return out;
}

Result<UserSimulator> UserSimulator::Deserialize(std::string_view bytes) {
  if (bytes.size() < sizeof(kSimulatorMagic) + 24 ||
      std::memcmp(bytes.data(), kSimulatorMagic, sizeof(kSimulatorMagic)) != 0)
    return Status::Corruption("user simulator: not a serialized simulator (bad magic or size)");
  std::size_t pos = sizeof(kSimulatorMagic);
  auto get_u64 = [&] {
    std::uint64_t v;
    std::memcpy(&v, bytes.data() + pos, 8);
    pos += 8;
    return v;
  };
  UserSimulator sim;
  sim.num_questions_ = get_u64();
  sim.dim_ = get_u64();
  sim.hidden_ = get_u64();
  const std::size_t d = sim.num_questions_, c = sim.dim_, h = sim.hidden_;
  if (d == 0 || c == 0 || h == 0 || d > (1u << 20) || c > (1u << 20) || h > (1u << 16))
    return Status::Corruption("user simulator: implausible shape");
  const std::size_t sizes[6] = {h * d, h, h * h, h, c * h, c};
  std::size_t total = 0;
  for (std::size_t s : sizes) total += s;
  if (bytes.size() != pos + total * sizeof(float))
    return Status::Corruption("user simulator: " + std::to_string(bytes.size()) +
                              " bytes, expected " + std::to_string(pos + total * sizeof(float)));
  std::vector<float>* dst[6] = {&sim.w1_, &sim.b1_, &sim.w2_, &sim.b2_, &sim.w3_, &sim.b3_};
  for (int i = 0; i < 6; ++i) {
    dst[i]->resize(sizes[i]);
    std::memcpy(dst[i]->data(), bytes.data() + pos, sizes[i] * sizeof(float));
    pos += sizes[i] * sizeof(float);
    for (float v : *dst[i])
      if (!std::isfinite(v)) return Status::Corruption("user simulator: non-finite weight");
  }
  return sim;
}

}  // namespace screener
