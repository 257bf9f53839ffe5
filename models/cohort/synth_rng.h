// The synthetic cohort draws from the product's random engine
// (common/include/screener/common/random.h); this alias keeps the
// generator's sources short.
#pragma once

#include "common/random.h"

namespace screener::synth {
using Rng = ::screener::Rng;
}  // namespace screener::synth
