#include "models/text/response_scaler.h"

#include <cmath>

#include "common/binary_io.h"

namespace screener {
namespace {
constexpr std::string_view kScalerMagic = "SCRSCAL1";
}

ResponseScaler ResponseScaler::Fit(const std::vector<float>& data, std::size_t dim) {
  ResponseScaler s;
  s.mean_.assign(dim, 0.0);
  s.sd_.assign(dim, 1.0);
  const std::size_t rows = dim ? data.size() / dim : 0;
  if (rows == 0) return s;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < dim; ++j) s.mean_[j] += data[i * dim + j];
  for (double& m : s.mean_) m /= static_cast<double>(rows);
  std::vector<double> var(dim, 0.0);
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < dim; ++j) {
      const double d = data[i * dim + j] - s.mean_[j];
      var[j] += d * d;
    }
  for (std::size_t j = 0; j < dim; ++j) s.sd_[j] = std::sqrt(var[j] / static_cast<double>(rows));
  return s;
}

void ResponseScaler::Apply(float* v) const {
  for (std::size_t j = 0; j < mean_.size(); ++j)
    v[j] = sd_[j] > 0 ? static_cast<float>((v[j] - mean_[j]) / sd_[j]) : 0.0f;
}

std::string ResponseScaler::Serialize() const {
  binary_io::Writer w(kScalerMagic);
  w.Array(mean_);
  w.Array(sd_);
  return w.Take();
}

Result<ResponseScaler> ResponseScaler::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kScalerMagic);
  ResponseScaler s;
  if (!r.ok() || !r.Array(&s.mean_) || !r.Array(&s.sd_) || !r.at_end() ||
      s.mean_.size() != s.sd_.size())
    return Status::Corruption("response scaler: truncated or not a scaler file");
  for (std::size_t j = 0; j < s.mean_.size(); ++j)
    if (!std::isfinite(s.mean_[j]) || !std::isfinite(s.sd_[j]) || s.sd_[j] < 0)
      return Status::Corruption("response scaler: bad statistics in dimension " +
                                std::to_string(j));
  return s;
}

}  // namespace screener
