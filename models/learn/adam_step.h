// The Adam update as one pass over a parameter array: the arithmetic shared by
// FusedAdam (libtorch tensors) and BlasMlp (plain arrays). No libtorch here.
//
// Thread-safety: pure functions of their arguments.
#pragma once

#include <cstddef>
#include <cstdint>

namespace screener {

// The per-step constants of Adam (Kingma & Ba 2015) with beta1 0.9, beta2
// 0.999, eps 1e-8 after `t` steps (t >= 1), in the float arithmetic
// torch.optim.Adam uses: w -= (lr / c1) * m / (sqrt(v) / sqrt(c2) + eps).
struct AdamConstants {
  float step;         // lr / (1 - beta1^t)
  float inv_sqrt_c2;  // 1 / sqrt(1 - beta2^t)
};
AdamConstants AdamConstantsAt(double lr, std::int64_t t);

// One Adam update of `n` parameters `w` from gradients `g`, with the moment
// arrays `m` and `v` (zeros before the first step). `l2` > 0 first adds
// 2 * l2 * w to `g` (an L2 penalty of l2 * sum(w^2)); `clear_gradient` sets
// `g` to zero once read (for the next accumulation), otherwise it is read
// only. The loop is compiled for AVX2 and for baseline x86-64 and the one the
// processor supports is picked at load time; both give the same bits (no
// fused multiply-add contraction).
void AdamUpdate(float* w, float* g, float* m, float* v, std::size_t n, AdamConstants c,
                float l2 = 0.0f, bool clear_gradient = false);

}  // namespace screener
