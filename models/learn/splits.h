// Stratified shuffle splits by participant (the method's evaluation protocol:
// 10 splits, 65% train / 35% test, every participant on one side of a split).
//
// Thread-safety: pure functions.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "common/status.h"

namespace screener {

struct Split {
  std::vector<std::size_t> train;  // indices into the label vector, sorted
  std::vector<std::size_t> test;   // sorted; disjoint from train
};

struct SplitOptions {
  int splits = 10;              // number of splits (default 10)
  double test_fraction = 0.35;  // share of participants in each test side (default 0.35)
  std::uint64_t seed = 20190804;
};

// Stratified shuffle splits of participants with `labels` (0/1): each split
// draws, per class, round-half-up(test_fraction * class size) test members
// (at least one, leaving at least one in train), the rest train. Errors
// (kInvalidArgument): fewer than 2 classes, or a class with fewer than two
// members (the message names the class and its size).
Result<std::vector<Split>> StratifiedShuffleSplits(const std::vector<int>& labels,
                                                   const SplitOptions& options);

}  // namespace screener
