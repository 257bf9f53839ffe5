// "rf": a small random forest (Breiman 2001) written here, following
// scikit-learn's RandomForestClassifier defaults where they matter:
//  - each tree is a CART tree grown on a bootstrap sample (n draws with
//    replacement) of the training rows;
//  - a split minimises the weighted Gini impurity n_L G_L + n_R G_R over
//    thresholds midway between consecutive distinct values, x <= t going left;
//  - at each node the features are visited in a fresh random order and the
//    best split over the first `features_per_split` (default
//    max(1, floor(sqrt(features)))) is taken; when none of those admits a
//    valid split (both sides >= min_samples_leaf) more features are visited
//    until one does (scikit-learn does the same);
//  - a node is a leaf when it is pure, at max_depth, or too small to split;
//    its value is the MCI fraction of the bootstrap samples in it;
//  - P(MCI) is the mean leaf value over the trees.
// The number of trees and max_depth are chosen by inner stratified CV (mean
// test-fold AUC). Tree t of a fit draws from its own stream DeriveSeed(seed, t),
// so the first 100 trees of a 300-tree forest are the 100-tree forest: the CV
// grows max(trees_grid) trees once per (fold, depth) and scores every prefix.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "models/learn/classifier_internal.h"

namespace screener::classifier_internal {
namespace {

struct TreeParams {
  int max_depth = 0;  // 0 = unlimited
  int min_samples_leaf = 1;
  int features_per_split = 1;
};

class DecisionTree {
 public:
  // Grows a tree on the rows `samples` of `x` (repeats allowed).
  static DecisionTree Grow(const Matrix& x, const std::vector<int>& y,
                           std::vector<std::size_t> samples, const TreeParams& params, Rng* rng) {
    DecisionTree tree;
    Grower grower{x, y, params, rng, &tree.nodes_};
    grower.Build(&samples, 0);
    return tree;
  }

  // The leaf value (MCI fraction) reached by `row`.
  double Predict(const double* row) const {
    int n = 0;
    while (nodes_[n].feature >= 0) {
      const Node& node = nodes_[n];
      n = row[node.feature] <= node.threshold ? node.left : node.right;
    }
    return nodes_[n].value;
  }

 private:
  struct Node {
    int feature = -1;  // -1 for a leaf
    double threshold = 0.0;
    int left = -1, right = -1;
    double value = 0.0;  // MCI fraction of the node's samples
  };

  struct Split {
    int feature = -1;
    double threshold = 0.0;
    double impurity = std::numeric_limits<double>::infinity();  // n_L G_L + n_R G_R
  };

  struct Grower {
    const Matrix& x;
    const std::vector<int>& y;
    const TreeParams& params;
    Rng* rng;
    std::vector<Node>* nodes;

    // Appends the subtree of `samples` (reordered freely); returns its index.
    int Build(std::vector<std::size_t>* samples, int depth) {
      const std::size_t n = samples->size();
      std::size_t positives = 0;
      for (std::size_t s : *samples) {
        positives += static_cast<std::size_t>(y[s]);
      }
      const int index = static_cast<int>(nodes->size());
      nodes->push_back(Node{});
      (*nodes)[index].value = static_cast<double>(positives) / static_cast<double>(n);

      const std::size_t min_leaf = static_cast<std::size_t>(params.min_samples_leaf);
      const bool pure = positives == 0 || positives == n;
      const bool at_depth = params.max_depth > 0 && depth >= params.max_depth;
      if (pure || at_depth || n < 2 * min_leaf || n < 2) {
        return index;
      }

      const Split split = FindSplit(*samples);
      if (split.feature < 0) {
        return index;
      }

      const auto goes_left = [&](std::size_t s) {
        return x.at(s, static_cast<std::size_t>(split.feature)) <= split.threshold;
      };
      std::vector<std::size_t> left, right;
      for (std::size_t s : *samples) {
        (goes_left(s) ? left : right).push_back(s);
      }
      samples->clear();
      samples->shrink_to_fit();
      const int l = Build(&left, depth + 1);
      const int r = Build(&right, depth + 1);
      Node& node = (*nodes)[index];
      node.feature = split.feature;
      node.threshold = split.threshold;
      node.left = l;
      node.right = r;
      return index;
    }

    Split FindSplit(const std::vector<std::size_t>& samples) {
      const std::size_t n = samples.size();
      const std::size_t min_leaf = static_cast<std::size_t>(params.min_samples_leaf);
      double total_positives = 0;
      for (std::size_t s : samples) {
        total_positives += y[s];
      }

      std::vector<std::size_t> features(x.cols);
      for (std::size_t j = 0; j < x.cols; ++j) {
        features[j] = j;
      }
      std::vector<std::pair<double, int>> column(n);
      Split best;
      for (std::size_t visited = 0; visited < x.cols; ++visited) {
        if (visited >= static_cast<std::size_t>(params.features_per_split) && best.feature >= 0) {
          break;
        }
        // Lazy Fisher-Yates: the next feature of a uniformly random order.
        std::swap(features[visited], features[visited + rng->Below(x.cols - visited)]);
        const std::size_t j = features[visited];

        for (std::size_t k = 0; k < n; ++k) {
          column[k] = {x.at(samples[k], j), y[samples[k]]};
        }
        std::sort(column.begin(), column.end());
        double left_positives = 0;
        for (std::size_t k = 0; k + 1 < n; ++k) {  // left = column[0..k]
          left_positives += column[k].second;
          const std::size_t n_left = k + 1, n_right = n - n_left;
          if (n_left < min_leaf || n_right < min_leaf) {
            continue;
          }
          if (!(column[k].first < column[k + 1].first)) {
            continue;
          }
          const double nl = static_cast<double>(n_left), nr = static_cast<double>(n_right);
          const double pl = left_positives / nl;
          const double pr = (total_positives - left_positives) / nr;
          // n G = n * 2 p (1 - p) for two classes.
          const double impurity = nl * 2.0 * pl * (1.0 - pl) + nr * 2.0 * pr * (1.0 - pr);
          if (impurity < best.impurity) {
            best.impurity = impurity;
            best.feature = static_cast<int>(j);
            double t = 0.5 * (column[k].first + column[k + 1].first);
            if (!(t < column[k + 1].first)) {
              t = column[k].first;  // rounding guard
            }
            best.threshold = t;
          }
        }
      }
      return best;
    }
  };

  std::vector<Node> nodes_;
};

// Trees grown on the rows `rows` of `x`, tree t from stream DeriveSeed(seed, t).
std::vector<DecisionTree> GrowForest(const Matrix& x, const std::vector<int>& y,
                                     const std::vector<std::size_t>& rows, int trees,
                                     const TreeParams& params, std::uint64_t seed) {
  std::vector<DecisionTree> forest;
  forest.reserve(static_cast<std::size_t>(trees));
  for (int t = 0; t < trees; ++t) {
    Rng rng(DeriveSeed(seed, static_cast<std::uint64_t>(t)));
    std::vector<std::size_t> bootstrap(rows.size());
    for (auto& s : bootstrap) {
      s = rows[rng.Below(rows.size())];
    }
    forest.push_back(DecisionTree::Grow(x, y, std::move(bootstrap), params, &rng));
  }
  return forest;
}

class RandomForestClassifier final : public Classifier {
 public:
  explicit RandomForestClassifier(RandomForestOptions options) : options_(std::move(options)) {}

  const std::string& name() const override { return name_; }

  Status Fit(const Matrix& x, const std::vector<int>& y, std::uint64_t seed) override {
    forest_.clear();
    SCREENER_RETURN_IF_ERROR(ValidateFitInput(name_, x, y));
    SCREENER_ASSIGN_OR_RETURN(
        const int k, EffectiveFolds(y, options_.inner_folds, name_ + " inner cross-validation"));
    const std::vector<Fold> folds = StratifiedFolds(y, k, DeriveSeed(seed, kStreamInnerFolds));
    const std::uint64_t model_seed = DeriveSeed(seed, kStreamModel);
    const int max_trees = options_.trees_grid.back();  // sorted ascending

    // auc[t][d]: summed test-fold AUC for trees_grid[t] and max_depth_grid[d].
    const std::size_t n_trees = options_.trees_grid.size();
    const std::size_t n_depths = options_.max_depth_grid.size();
    std::vector<std::vector<double>> auc(n_trees, std::vector<double>(n_depths, 0.0));
    for (std::size_t d = 0; d < n_depths; ++d) {
      const TreeParams params = Params(x.cols, options_.max_depth_grid[d]);
      for (const Fold& fold : folds) {
        const std::vector<DecisionTree> forest =
            GrowForest(x, y, fold.train, max_trees, params, model_seed);
        const std::vector<int> y_test = Select(y, fold.test);
        std::vector<double> sums(fold.test.size(), 0.0);
        std::size_t next = 0;  // trees_grid index to score next
        for (int t = 0; t < max_trees && next < n_trees; ++t) {
          for (std::size_t i = 0; i < fold.test.size(); ++i) {
            sums[i] += forest[static_cast<std::size_t>(t)].Predict(x.row(fold.test[i]));
          }
          if (t + 1 == options_.trees_grid[next]) {
            // The mean is a monotone transform of the sum: same AUC.
            auc[next][d] += Auc(sums, y_test);
            ++next;
          }
        }
      }
    }
    // Ties go to fewer trees, then to the shallower depth (grids sorted so).
    std::size_t best_t = 0, best_d = 0;
    for (std::size_t t = 0; t < n_trees; ++t) {
      for (std::size_t d = 0; d < n_depths; ++d) {
        if (auc[t][d] > auc[best_t][best_d] + 1e-12) {
          best_t = t;
          best_d = d;
        }
      }
    }

    std::vector<std::size_t> all(x.rows);
    for (std::size_t i = 0; i < all.size(); ++i) {
      all[i] = i;
    }
    trees_ = options_.trees_grid[best_t];
    params_ = Params(x.cols, options_.max_depth_grid[best_d]);
    inner_auc_ = auc[best_t][best_d] / static_cast<double>(folds.size());
    cols_ = x.cols;
    forest_ = GrowForest(x, y, all, trees_, params_, model_seed);
    return Status::Ok();
  }

  Result<std::vector<double>> PredictProba(const Matrix& x) const override {
    if (forest_.empty()) {
      return Status::FailedPrecondition(name_ + ": PredictProba() before Fit()");
    }
    SCREENER_RETURN_IF_ERROR(ValidatePredictInput(name_, x, cols_));
    std::vector<double> out(x.rows, 0.0);
    for (std::size_t i = 0; i < x.rows; ++i) {
      double sum = 0.0;
      for (const DecisionTree& tree : forest_) {
        sum += tree.Predict(x.row(i));
      }
      out[i] = std::clamp(sum / static_cast<double>(forest_.size()), 0.0, 1.0);
    }
    return out;
  }

  std::string HyperparametersJson() const override {
    if (forest_.empty()) {
      return "{}";
    }
    const std::string depth =
        params_.max_depth == 0 ? std::string("null") : std::to_string(params_.max_depth);
    return "{\"trees\": " + std::to_string(trees_) + ", \"max_depth\": " + depth +
           ", \"min_samples_leaf\": " + std::to_string(params_.min_samples_leaf) +
           ", \"features_per_split\": " + std::to_string(params_.features_per_split) +
           ", \"inner_cv_auc\": " + JsonNumber(inner_auc_) + "}";
  }

 private:
  TreeParams Params(std::size_t cols, int max_depth) const {
    TreeParams p;
    p.max_depth = max_depth;
    p.min_samples_leaf = options_.min_samples_leaf;
    p.features_per_split =
        options_.features_per_split > 0
            ? std::min(options_.features_per_split, static_cast<int>(cols))
            : std::max(1, static_cast<int>(std::floor(std::sqrt(static_cast<double>(cols)))));
    return p;
  }

  const std::string name_ = "rf";
  RandomForestOptions options_;
  // Fitted state (forest_ empty before a successful Fit()).
  std::vector<DecisionTree> forest_;
  int trees_ = 0;
  TreeParams params_;
  double inner_auc_ = 0.0;
  std::size_t cols_ = 0;
};

}  // namespace

std::unique_ptr<Classifier> MakeRandomForestClassifier(const RandomForestOptions& options) {
  return std::make_unique<RandomForestClassifier>(options);
}

}  // namespace screener::classifier_internal
