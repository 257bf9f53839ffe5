#include "models/agent/mci_scorer.h"

#include <cmath>

#include "common/binary_io.h"

namespace screener {
namespace {
constexpr std::string_view kScorerMagic = "SCRMCI1\n";
}

Result<MciScorer> MciScorer::FromParts(Parts parts) {
  if (parts.weights.empty()) return Status::InvalidArgument("MCI scorer: no weights");
  for (double v : parts.weights)
    if (!std::isfinite(v)) return Status::InvalidArgument("MCI scorer: non-finite weight");
  if (!std::isfinite(parts.bias) || !std::isfinite(parts.platt_a) || !std::isfinite(parts.platt_b))
    return Status::InvalidArgument("MCI scorer: non-finite bias or Platt parameter");
  MciScorer s;
  s.kind_ = std::move(parts.kind);
  s.weights_ = std::move(parts.weights);
  s.bias_ = parts.bias;
  s.platt_ = parts.platt;
  s.platt_a_ = parts.platt_a;
  s.platt_b_ = parts.platt_b;
  return s;
}

Result<MciScorer> MciScorer::FromWeights(std::vector<double> weights, double bias) {
  if (weights.empty()) return Status::InvalidArgument("MCI scorer: no weights");
  for (double v : weights)
    if (!std::isfinite(v)) return Status::InvalidArgument("MCI scorer: non-finite weight");
  if (!std::isfinite(bias)) return Status::InvalidArgument("MCI scorer: non-finite bias");
  MciScorer s;
  s.kind_ = "logistic";
  s.weights_ = std::move(weights);
  s.bias_ = bias;
  return s;
}

double MciScorer::Decision(const float* x) const {
  double d = bias_;
  for (std::size_t j = 0; j < weights_.size(); ++j) d += weights_[j] * x[j];
  return d;
}

double MciScorer::ProbabilityMci(const float* x) const {
  const double d = Decision(x);
  double p;
  if (platt_) {
    // Platt's sigmoid 1 / (1 + exp(A d + B)), computed without overflow (as
    // models/learn/platt.cpp fits it).
    const double z = platt_a_ * d + platt_b_;
    p = z >= 0 ? std::exp(-z) / (1.0 + std::exp(-z)) : 1.0 / (1.0 + std::exp(z));
  } else {
    p = d >= 0 ? 1.0 / (1.0 + std::exp(-d)) : std::exp(d) / (1.0 + std::exp(d));
  }
  return std::isfinite(p) ? p : 0.5;
}

std::string MciScorer::Serialize() const {
  binary_io::Writer w(kScorerMagic);
  w.Str(kind_);
  w.Array(weights_);
  w.F64(bias_);
  w.U64(platt_ ? 1 : 0);
  w.F64(platt_a_);
  w.F64(platt_b_);
  return w.Take();
}

Result<MciScorer> MciScorer::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kScorerMagic);
  MciScorer s;
  std::uint64_t platt = 0;
  if (!r.ok() || !r.Str(&s.kind_) || !r.Array(&s.weights_) || !r.F64(&s.bias_) || !r.U64(&platt) ||
      !r.F64(&s.platt_a_) || !r.F64(&s.platt_b_) || !r.at_end() || platt > 1)
    return Status::Corruption("MCI scorer: truncated or not a scorer file");
  s.platt_ = platt == 1;
  for (double v : s.weights_)
    if (!std::isfinite(v)) return Status::Corruption("MCI scorer: non-finite weight");
  if (!std::isfinite(s.bias_) || !std::isfinite(s.platt_a_) || !std::isfinite(s.platt_b_))
    return Status::Corruption("MCI scorer: non-finite parameter");
  return s;
}

}  // namespace screener
