// Per-dimension scaling of response vectors to zero mean and unit sd: fitted
// on every answered turn of a corpus without labels (docs/method.md,
// "Response scaling"), stored in bundles as scaler.bin, applied to each
// encoded answer before the simulators, the scorer and the policy see it.
//
// Thread-safety: a plain value; const methods are safe to call concurrently.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

class ResponseScaler {
 public:
  // Fits on `rows` row-major vectors of `dim` floats; rows may be 0 (then
  // mean 0, sd 1).
  static ResponseScaler Fit(const std::vector<float>& data, std::size_t dim);
  std::size_t dim() const { return mean_.size(); }
  void Apply(float* v) const;  // in place, dim() floats
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& sd() const { return sd_; }

  std::string Serialize() const;
  // kCorruption for bad bytes.
  static Result<ResponseScaler> Deserialize(std::string_view bytes);

 private:
  std::vector<double> mean_, sd_;
};

}  // namespace screener
