#include "models/learn/adam_step.h"

#include <cmath>

#include "models/learn/cpu_dispatch.h"

namespace screener {

AdamConstants AdamConstantsAt(double lr, std::int64_t t) {
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999;
  const auto c1 = static_cast<float>(1.0 - std::pow(kBeta1, static_cast<double>(t)));
  const auto c2 = static_cast<float>(1.0 - std::pow(kBeta2, static_cast<double>(t)));
  return {static_cast<float>(lr) / c1, 1.0f / std::sqrt(c2)};
}

// Built with -fno-math-errno (models/learn/CMakeLists.txt) so that sqrt
// vectorises; v >= 0, so no call could have set errno.
SCREENER_CPU_CLONES void AdamUpdate(float* __restrict w, float* __restrict g, float* __restrict m,
                                    float* __restrict v, std::size_t n, AdamConstants c, float l2,
                                    bool clear_gradient) {
  constexpr float kBeta1 = 0.9f, kBeta2 = 0.999f, kEps = 1e-8f;
  constexpr float kOneMinusBeta1 = static_cast<float>(1 - 0.9),
                  kOneMinusBeta2 = static_cast<float>(1 - 0.999);
  if (l2 > 0)
    for (std::size_t i = 0; i < n; ++i) g[i] += 2 * l2 * w[i];
  for (std::size_t i = 0; i < n; ++i) {
    m[i] = kBeta1 * m[i] + kOneMinusBeta1 * g[i];
    v[i] = kBeta2 * v[i] + kOneMinusBeta2 * (g[i] * g[i]);
    w[i] -= c.step * m[i] / (std::sqrt(v[i]) * c.inv_sqrt_c2 + kEps);
    if (clear_gradient) g[i] = 0.0f;  // the branch is hoisted out of the loop
  }
}

}  // namespace screener
