// Matrix, Standardizer, the classifier factory and the helpers shared by the
// kinds (classifier_internal.h).
#include "models/learn/classifier.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/torch_plugin.h"
#include "models/learn/classifier_internal.h"

namespace screener {

Matrix Matrix::Rows(const std::vector<std::size_t>& indices) const {
  Matrix out(indices.size(), cols);
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (indices[k] >= rows) {
      throw std::out_of_range("Matrix::Rows: row " + std::to_string(indices[k]) + " of " +
                              std::to_string(rows));
    }
    std::copy(row(indices[k]), row(indices[k]) + cols, out.row(k));
  }
  return out;
}

void Standardizer::Fit(const Matrix& x) {
  mean_.assign(x.cols, 0.0);
  sd_.assign(x.cols, 0.0);
  if (x.rows == 0) {
    return;
  }
  const double n = static_cast<double>(x.rows);
  for (std::size_t j = 0; j < x.cols; ++j) {
    // An exactly constant column gets sd 0 (the two-pass sums below could
    // leave a rounding-sized sd and blow it up to +-1 outputs).
    bool constant = true;
    double sum = 0.0;
    for (std::size_t i = 0; i < x.rows; ++i) {
      sum += x.at(i, j);
      constant = constant && x.at(i, j) == x.at(0, j);
    }
    if (constant) {
      mean_[j] = x.at(0, j);
      continue;
    }
    const double mean = sum / n;
    double squares = 0.0;
    for (std::size_t i = 0; i < x.rows; ++i) {
      const double d = x.at(i, j) - mean;
      squares += d * d;
    }
    mean_[j] = mean;
    sd_[j] = std::sqrt(squares / n);  // population sd (ddof 0), as scikit-learn
  }
}

Matrix Standardizer::Transform(const Matrix& x) const {
  if (x.cols != mean_.size() || x.data.size() != x.rows * x.cols) {
    return Matrix();
  }
  Matrix out(x.rows, x.cols);
  for (std::size_t i = 0; i < x.rows; ++i) {
    for (std::size_t j = 0; j < x.cols; ++j) {
      out.at(i, j) = sd_[j] > 0.0 ? (x.at(i, j) - mean_[j]) / sd_[j] : 0.0;
    }
  }
  return out;
}

namespace classifier_internal {

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t s = seed ^ (0xd1b54a32d192ed03ULL * (stream + 1));
  SplitMix64(&s);
  return SplitMix64(&s);
}

Result<int> EffectiveFolds(const std::vector<int>& y, int requested, std::string_view what) {
  std::size_t counts[2] = {0, 0};
  for (int label : y) {
    ++counts[label == 1 ? 1 : 0];
  }
  const std::size_t minority = std::min(counts[0], counts[1]);
  const int k =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(requested), minority));
  if (k < 2) {
    return Status::InvalidArgument(
        std::string(what) + " needs at least 2 members of each class (stratified folds), got " +
        std::to_string(counts[0]) + " NL (0) and " + std::to_string(counts[1]) + " MCI (1)");
  }
  return k;
}

std::vector<Fold> StratifiedFolds(const std::vector<int>& y, int k, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<std::size_t>> test(static_cast<std::size_t>(k));
  std::size_t next_fold = 0;  // continue dealing where the previous class ended
  for (int label : {0, 1}) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (y[i] == label) {
        members.push_back(i);
      }
    }
    rng.Shuffle(&members);
    for (std::size_t m : members) {
      test[next_fold].push_back(m);
      next_fold = (next_fold + 1) % test.size();
    }
  }
  std::vector<Fold> folds(test.size());
  std::vector<int> fold_of(y.size(), 0);
  for (std::size_t f = 0; f < test.size(); ++f) {
    for (std::size_t i : test[f]) {
      fold_of[i] = static_cast<int>(f);
    }
  }
  for (std::size_t f = 0; f < test.size(); ++f) {
    for (std::size_t i = 0; i < y.size(); ++i) {
      (fold_of[i] == static_cast<int>(f) ? folds[f].test : folds[f].train).push_back(i);
    }
  }
  return folds;
}

double Auc(const std::vector<double>& scores, const std::vector<int>& y) {
  std::vector<std::size_t> order(scores.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
  }
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  // Sum of the (mid-)ranks of the positives.
  double positive_rank_sum = 0.0;
  double positives = 0.0;
  for (std::size_t start = 0; start < order.size();) {
    std::size_t end = start;
    while (end < order.size() && scores[order[end]] == scores[order[start]]) {
      ++end;
    }
    const double mid_rank = 0.5 * static_cast<double>(start + 1 + end);  // ranks start+1..end
    for (std::size_t k = start; k < end; ++k) {
      if (y[order[k]] == 1) {
        positive_rank_sum += mid_rank;
        positives += 1.0;
      }
    }
    start = end;
  }
  const double negatives = static_cast<double>(scores.size()) - positives;
  if (positives == 0.0 || negatives == 0.0) {
    return 0.5;
  }
  return (positive_rank_sum - positives * (positives + 1.0) / 2.0) / (positives * negatives);
}

std::vector<int> Select(const std::vector<int>& v, const std::vector<std::size_t>& indices) {
  std::vector<int> out;
  out.reserve(indices.size());
  for (std::size_t i : indices) {
    out.push_back(v[i]);
  }
  return out;
}

namespace {

Status ValidateMatrix(std::string_view name, const Matrix& x) {
  if (x.data.size() != x.rows * x.cols) {
    return Status::InvalidArgument(std::string(name) + ": matrix is " + std::to_string(x.rows) +
                                   " x " + std::to_string(x.cols) + " but holds " +
                                   std::to_string(x.data.size()) + " values");
  }
  for (std::size_t i = 0; i < x.rows; ++i) {
    for (std::size_t j = 0; j < x.cols; ++j) {
      if (!std::isfinite(x.at(i, j))) {
        return Status::InvalidArgument(std::string(name) + ": feature at row " + std::to_string(i) +
                                       ", column " + std::to_string(j) + " is not finite");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Status ValidateFitInput(std::string_view name, const Matrix& x, const std::vector<int>& y) {
  const std::string n(name);
  if (x.rows != y.size()) {
    return Status::InvalidArgument(n + ": " + std::to_string(x.rows) + " feature rows but " +
                                   std::to_string(y.size()) + " labels");
  }
  if (x.rows == 0 || x.cols == 0) {
    return Status::InvalidArgument(n + ": empty training data (" + std::to_string(x.rows) + " x " +
                                   std::to_string(x.cols) + ")");
  }
  bool seen[2] = {false, false};
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] != 0 && y[i] != 1) {
      return Status::InvalidArgument(n + ": label of row " + std::to_string(i) + " is " +
                                     std::to_string(y[i]) + ", expected 0 (NL) or 1 (MCI)");
    }
    seen[y[i]] = true;
  }
  if (!seen[0] || !seen[1]) {
    return Status::InvalidArgument(n + ": training labels hold only class " +
                                   std::string(seen[1] ? "MCI (1)" : "NL (0)") +
                                   "; both classes are needed");
  }
  return ValidateMatrix(name, x);
}

Status ValidatePredictInput(std::string_view name, const Matrix& x, std::size_t expected_cols) {
  if (x.cols != expected_cols) {
    return Status::InvalidArgument(std::string(name) + ": " + std::to_string(x.cols) +
                                   " feature columns, the model was fitted on " +
                                   std::to_string(expected_cols));
  }
  return ValidateMatrix(name, x);
}

Result<double> MeanFoldAuc(const std::vector<Fold>& folds, const std::vector<int>& y,
                           const FoldScorer& fit_and_score) {
  double total = 0.0;
  for (const Fold& fold : folds) {
    Result<std::vector<double>> scores = fit_and_score(fold);
    if (!scores.ok()) {
      return scores.status();
    }
    total += Auc(*scores, Select(y, fold.test));
  }
  return total / static_cast<double>(folds.size());
}

std::string JsonNumber(double v) {
  char buf[64];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) {
    return "null";
  }
  return std::string(buf, end);
}

}  // namespace classifier_internal

namespace {

using classifier_internal::LinearKind;

std::vector<double> DefaultCGrid() {
  std::vector<double> grid;
  for (int e = -10; e <= 6; ++e) {
    grid.push_back(std::ldexp(1.0, e));
  }
  return grid;
}

Status CheckFolds(std::string_view field, int folds) {
  if (folds < 2) {
    return Status::InvalidArgument("classifier options: " + std::string(field) + " is " +
                                   std::to_string(folds) + ", must be >= 2");
  }
  return Status::Ok();
}

// Fills empty grids with the defaults, sorts them and checks every value.
// The linear kinds' options: the default C grid when empty, sorted and
// unique; positive values, tolerance and valid fold counts.
Status NormalizeLinear(LinearClassifierOptions* lin) {
  if (lin->c_grid.empty()) {
    lin->c_grid = DefaultCGrid();
  }
  for (double c : lin->c_grid) {
    if (!std::isfinite(c) || c <= 0) {
      return Status::InvalidArgument("classifier options: C grid value " +
                                     classifier_internal::JsonNumber(c) + " must be positive");
    }
  }
  std::sort(lin->c_grid.begin(), lin->c_grid.end());
  lin->c_grid.erase(std::unique(lin->c_grid.begin(), lin->c_grid.end()), lin->c_grid.end());
  SCREENER_RETURN_IF_ERROR(CheckFolds("linear.inner_folds", lin->inner_folds));
  SCREENER_RETURN_IF_ERROR(CheckFolds("linear.platt_folds", lin->platt_folds));
  if (!std::isfinite(lin->tolerance) || lin->tolerance <= 0) {
    return Status::InvalidArgument("classifier options: linear.tolerance must be positive");
  }
  return Status::Ok();
}

// The forest's grids (defaults when empty; depth 0 = unlimited sorts last,
// so ties go to the simpler forest) and limits.
Status NormalizeForest(RandomForestOptions* rf) {
  if (rf->trees_grid.empty()) {
    rf->trees_grid = {100, 300};
  }
  if (rf->max_depth_grid.empty()) {
    rf->max_depth_grid = {0, 5};
  }
  for (int t : rf->trees_grid) {
    if (t <= 0) {
      return Status::InvalidArgument("classifier options: forest trees must be > 0");
    }
  }
  for (int d : rf->max_depth_grid) {
    if (d < 0) {
      return Status::InvalidArgument("classifier options: forest max_depth must be >= 0");
    }
  }
  std::sort(rf->trees_grid.begin(), rf->trees_grid.end());
  rf->trees_grid.erase(std::unique(rf->trees_grid.begin(), rf->trees_grid.end()),
                       rf->trees_grid.end());
  const auto depth_key = [](int d) { return d == 0 ? std::numeric_limits<int>::max() : d; };
  std::sort(rf->max_depth_grid.begin(), rf->max_depth_grid.end(),
            [&](int a, int b) { return depth_key(a) < depth_key(b); });
  rf->max_depth_grid.erase(std::unique(rf->max_depth_grid.begin(), rf->max_depth_grid.end()),
                           rf->max_depth_grid.end());
  if (rf->min_samples_leaf < 1) {
    return Status::InvalidArgument("classifier options: forest min_samples_leaf must be >= 1");
  }
  if (rf->features_per_split < 0) {
    return Status::InvalidArgument("classifier options: forest features_per_split must be >= 0");
  }
  return CheckFolds("forest.inner_folds", rf->inner_folds);
}

// The MLP's hidden-size grid (default when empty, sorted, unique) and its
// training options.
Status NormalizeMlp(MlpOptions* mlp) {
  if (mlp->hidden_grid.empty()) {
    mlp->hidden_grid = {16, 64};
  }
  for (int h : mlp->hidden_grid) {
    if (h <= 0) {
      return Status::InvalidArgument("classifier options: mlp hidden sizes must be > 0");
    }
  }
  std::sort(mlp->hidden_grid.begin(), mlp->hidden_grid.end());
  mlp->hidden_grid.erase(std::unique(mlp->hidden_grid.begin(), mlp->hidden_grid.end()),
                         mlp->hidden_grid.end());
  if (mlp->epochs < 1) {
    return Status::InvalidArgument("classifier options: mlp epochs must be >= 1");
  }
  if (!std::isfinite(mlp->learning_rate) || mlp->learning_rate <= 0) {
    return Status::InvalidArgument("classifier options: mlp learning_rate must be positive");
  }
  if (!std::isfinite(mlp->weight_decay) || mlp->weight_decay < 0) {
    return Status::InvalidArgument("classifier options: mlp weight_decay must be >= 0");
  }
  if (!(mlp->dropout >= 0 && mlp->dropout < 1)) {
    return Status::InvalidArgument("classifier options: mlp dropout must be in [0, 1)");
  }
  if (mlp->num_threads < 0) {
    return Status::InvalidArgument("classifier options: mlp num_threads must be >= 0");
  }
  return CheckFolds("mlp.inner_folds", mlp->inner_folds);
}

Result<ClassifierOptions> Normalize(ClassifierOptions o) {
  SCREENER_RETURN_IF_ERROR(NormalizeLinear(&o.linear));
  SCREENER_RETURN_IF_ERROR(NormalizeForest(&o.forest));
  SCREENER_RETURN_IF_ERROR(NormalizeMlp(&o.mlp));
  return o;
}

}  // namespace

Result<std::unique_ptr<Classifier>> classifier_internal::MakeMlpClassifier(
    const MlpOptions& options) {
  SCREENER_ASSIGN_OR_RETURN(
      auto make, TorchPluginFunction<classifier_internal::MakeMlpClassifierFn>(
                     classifier_internal::kMakeMlpClassifierSymbol, "the mlp classifier"));
  std::unique_ptr<Classifier> out;
  make(options, &out);
  return out;
}

const std::vector<std::string>& ClassifierNames() {
  static const std::vector<std::string> names = {"lr_l1", "svm_l1", "svm_l2", "rf", "mlp"};
  return names;
}

Result<std::unique_ptr<Classifier>> MakeClassifier(std::string_view name) {
  return MakeClassifier(name, ClassifierOptions{});
}

Result<std::unique_ptr<Classifier>> MakeClassifier(std::string_view name,
                                                   const ClassifierOptions& options) {
  SCREENER_ASSIGN_OR_RETURN(ClassifierOptions o, Normalize(options));
  if (name == "lr_l1") {
    return classifier_internal::MakeLinearClassifier(LinearKind::kLogisticL1, o.linear);
  }
  if (name == "svm_l1") {
    return classifier_internal::MakeLinearClassifier(LinearKind::kSvmL1, o.linear);
  }
  if (name == "svm_l2") {
    return classifier_internal::MakeLinearClassifier(LinearKind::kSvmL2, o.linear);
  }
  if (name == "rf") {
    return classifier_internal::MakeRandomForestClassifier(o.forest);
  }
  if (name == "mlp") {
    return classifier_internal::MakeMlpClassifier(o.mlp);
  }
  std::string known;
  for (const std::string& n : ClassifierNames()) {
    known += (known.empty() ? "" : ", ") + n;
  }
  return Status::InvalidArgument("unknown classifier '" + std::string(name) + "' (known: " + known +
                                 ")");
}

}  // namespace screener

namespace screener {

Result<LinearExport> Classifier::ExportLinear() const {
  return Status::FailedPrecondition(name() + " is not linear: it cannot be exported as weights");
}

}  // namespace screener
