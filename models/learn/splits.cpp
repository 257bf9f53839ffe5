#include "models/learn/splits.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/random.h"

namespace screener {

Result<std::vector<Split>> StratifiedShuffleSplits(const std::vector<int>& labels,
                                                   const SplitOptions& options) {
  if (options.splits < 1) return Status::InvalidArgument("splits must be >= 1");
  if (!(options.test_fraction > 0.0 && options.test_fraction < 1.0))
    return Status::InvalidArgument("test fraction must be in (0, 1)");
  std::vector<std::size_t> by_class[2];
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] != 0 && labels[i] != 1)
      return Status::InvalidArgument("label of participant " + std::to_string(i) + " is not 0/1");
    by_class[labels[i]].push_back(i);
  }
  static const char* kNames[2] = {"NL", "MCI"};
  for (int c = 0; c < 2; ++c) {
    if (by_class[c].empty())
      return Status::InvalidArgument(std::string("no participant of class ") + kNames[c] +
                                     ": stratified splits need both MCI and NL participants");
    if (by_class[c].size() < 2)
      return Status::InvalidArgument(std::string("class ") + kNames[c] + " has " +
                                     std::to_string(by_class[c].size()) +
                                     " participant; stratified splits need at least 2 per class");
  }
  Rng rng(options.seed);
  std::vector<Split> out;
  for (int s = 0; s < options.splits; ++s) {
    Split split;
    for (const std::vector<std::size_t>& of_class : by_class) {
      std::vector<std::size_t> members = of_class;
      rng.Shuffle(&members);
      const double want = options.test_fraction * static_cast<double>(members.size());
      std::size_t n_test = static_cast<std::size_t>(std::floor(want + 0.5));
      n_test = std::clamp<std::size_t>(n_test, 1, members.size() - 1);
      split.test.insert(split.test.end(), members.begin(), members.begin() + n_test);
      split.train.insert(split.train.end(), members.begin() + n_test, members.end());
    }
    std::sort(split.train.begin(), split.train.end());
    std::sort(split.test.begin(), split.test.end());
    out.push_back(std::move(split));
  }
  return out;
}

}  // namespace screener
