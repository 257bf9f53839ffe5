#include "screener/models/mci_scorer.h"

#include <cmath>

#include "binary_io.h"
#include "screener/models/platt.h"

namespace screener {
namespace {
constexpr std::string_view kMagic = "SCRMCI1\n";
}

Result<MciScorer> MciScorer::FromFitted(const Standardizer& standardizer,
                                        const Classifier& classifier) {
  SCREENER_ASSIGN_OR_RETURN(LinearExport lin, classifier.ExportLinear());
  const std::size_t n = lin.weights.size();
  if (standardizer.mean().size() != n || standardizer.sd().size() != n)
    return Status::InvalidArgument("MCI scorer: standardizer has " +
                                   std::to_string(standardizer.mean().size()) +
                                   " columns, classifier " + std::to_string(n));
  MciScorer s;
  s.kind_ = classifier.name();
  s.weights_.assign(n, 0.0);
  s.bias_ = lin.bias;
  for (std::size_t j = 0; j < n; ++j) {
    const double sd = standardizer.sd()[j];
    if (sd > 0) {
      s.weights_[j] = lin.weights[j] / sd;
      s.bias_ -= lin.weights[j] * standardizer.mean()[j] / sd;
    }
  }
  s.platt_ = lin.platt;
  s.platt_a_ = lin.platt_a;
  s.platt_b_ = lin.platt_b;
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
    PlattSigmoid sig;
    sig.a = platt_a_;
    sig.b = platt_b_;
    p = sig.Probability(d);
  } else {
    p = d >= 0 ? 1.0 / (1.0 + std::exp(-d)) : std::exp(d) / (1.0 + std::exp(d));
  }
  return std::isfinite(p) ? p : 0.5;
}

std::string MciScorer::Serialize() const {
  binary_io::Writer w(kMagic);
  w.Str(kind_);
  w.Array(weights_);
  w.F64(bias_);
  w.U64(platt_ ? 1 : 0);
  w.F64(platt_a_);
  w.F64(platt_b_);
  return w.Take();
}

Result<MciScorer> MciScorer::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kMagic);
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
