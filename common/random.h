// The product's random engine and the distributions drawn from it. One seed
// (from options or the command line) seeds one engine per run; components that
// need independent streams derive child seeds with DeriveSeed().
//
// The engine is xoshiro256** (Blackman & Vigna 2018) seeded through
// splitmix64. Every distribution is implemented here from 64-bit integer
// output so the streams do not depend on the standard library's
// implementation-defined <random> distributions. Continuous draws use
// std::log/std::sqrt/std::cos/std::exp, which glibc computes identically on
// every x86-64 and aarch64 build (see docs/synthetic-cohort.md,
// "Determinism").
//
// Thread-safety: none; one engine per thread or task.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace screener {

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    std::uint64_t x = seed;
    for (auto& s : state_) s = SplitMix64(&x);
  }

  // Next 64 random bits (xoshiro256**).
  std::uint64_t Next() {
    const std::uint64_t result = Rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = Rotl(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Uniform integer in [0, n), unbiased (modulo with rejection of the low
  // 2^64 mod n values). n > 0.
  std::uint64_t Below(std::uint64_t n) {
    const std::uint64_t threshold = (0 - n) % n;
    std::uint64_t r = Next();
    while (r < threshold) r = Next();
    return r % n;
  }
  std::size_t Index(std::size_t n) { return static_cast<std::size_t>(Below(n)); }
  // Uniform integer in [lo, hi] (inclusive); lo <= hi.
  int Int(int lo, int hi) {
    return lo + static_cast<int>(Below(static_cast<std::uint64_t>(hi - lo) + 1));
  }

  bool Bernoulli(double p) { return p > 0.0 && (p >= 1.0 || Uniform() < p); }

  // Normal via the Box-Muller transform (one value per call, the sine partner
  // is discarded so every call consumes exactly two draws).
  double Normal(double mean = 0.0, double sd = 1.0) {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    const double z = std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
    return mean + sd * z;
  }
  // exp(Normal(mu, sigma)): median exp(mu).
  double LogNormal(double mu, double sigma) { return std::exp(Normal(mu, sigma)); }
  // Normal clamped to [lo, hi].
  double ClampedNormal(double mean, double sd, double lo, double hi) {
    const double v = Normal(mean, sd);
    return v < lo ? lo : (v > hi ? hi : v);
  }

  // Poisson by Knuth's product of uniforms (fine for lambda below ~30).
  int Poisson(double lambda) {
    const double limit = std::exp(-lambda);
    double p = Uniform();
    int k = 0;
    while (p > limit) {
      ++k;
      p *= Uniform();
    }
    return k;
  }

  // Index drawn with probability proportional to weights[i] (all >= 0, sum > 0).
  std::size_t Categorical(const double* weights, std::size_t n) {
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) total += weights[i];
    double u = Uniform() * total;
    for (std::size_t i = 0; i < n; ++i) {
      u -= weights[i];
      if (u < 0.0) return i;
    }
    return n - 1;
  }
  template <std::size_t N>
  std::size_t Categorical(const double (&weights)[N]) {
    return Categorical(weights, N);
  }

  template <typename T>
  const T& Pick(const std::vector<T>& v) {
    return v[Index(v.size())];
  }
  template <typename T, std::size_t N>
  const T& Pick(const T (&v)[N]) {
    return v[Index(N)];
  }

  // Fisher-Yates shuffle.
  template <typename T>
  void Shuffle(std::vector<T>* v) {
    for (std::size_t i = v->size(); i > 1; --i) std::swap((*v)[i - 1], (*v)[Index(i)]);
  }

 private:
  static std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  static std::uint64_t SplitMix64(std::uint64_t* x) {
    std::uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

  std::uint64_t state_[4];
};

// A child seed for stream `stream` of a run seeded with `seed` (splitmix64 of
// both), so components draw independent, reproducible streams.
inline std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed ^ (0x9e3779b97f4a7c15ULL * (stream + 1));
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace screener
