// Binary classifiers of MCI (1) vs NL (0) on participant-level features.
//
// Kinds (docs/classifiers.md): "lr_l1" (logistic regression, L1), "svm_l1" and
// "svm_l2" (linear SVM with L1 / L2 penalty; liblinear, the solvers behind
// scikit-learn's LogisticRegression/LinearSVC), "rf" (random forest), "mlp"
// (libtorch). Hyper-parameters (C, trees, hidden sizes) are chosen by inner
// cross-validation on the training data given to Fit() only. SVM
// probabilities come from Platt scaling fitted by internal cross-validation on
// the same training data (libsvm's improved Platt algorithm, Lin et al. 2007).
//
// Features given to Fit() and PredictProba() are expected standardised with
// training statistics (Standardizer below); classifiers do not look at test
// data in any way.
//
// Thread-safety: Fit() mutates; PredictProba() is const and safe to call
// concurrently after Fit(). Fit()s of different objects may run concurrently
// and stay deterministic: liblinear training (which draws from the C
// library's rand()) is serialised process-wide; the forest and the MLP use
// only randomness owned by the fit.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

// Row-major dense matrix of doubles.
struct Matrix {
  std::size_t rows = 0;
  std::size_t cols = 0;
  std::vector<double> data;  // rows * cols

  Matrix() = default;
  Matrix(std::size_t r, std::size_t c) : rows(r), cols(c), data(r * c, 0.0) {}
  double* row(std::size_t i) { return data.data() + i * cols; }
  const double* row(std::size_t i) const { return data.data() + i * cols; }
  double& at(std::size_t i, std::size_t j) { return data[i * cols + j]; }
  double at(std::size_t i, std::size_t j) const { return data[i * cols + j]; }
  // The rows `indices` of this matrix, in that order (repeats allowed).
  // Throws std::out_of_range for an index >= rows (a caller bug).
  Matrix Rows(const std::vector<std::size_t>& indices) const;
};

// Per-column standardisation (x - mean) / sd with statistics of the data given
// to Fit(); sd is the population sd (divisor n, as scikit-learn's
// StandardScaler). A constant column (sd 0) maps to 0, also for new data.
// Fit() on 0 rows gives mean 0 and sd 0 for every column. Transform() of a
// matrix whose width differs from the fitted one returns an empty 0 x 0
// matrix (classifiers then reject it); non-finite inputs pass through as
// non-finite (classifiers reject those with the row and column).
//
// Thread-safety: Transform() is const and safe to call concurrently.
class Standardizer {
 public:
  void Fit(const Matrix& x);
  Matrix Transform(const Matrix& x) const;
  const std::vector<double>& mean() const { return mean_; }
  const std::vector<double>& sd() const { return sd_; }

 private:
  std::vector<double> mean_, sd_;
};

// A linear classifier's fitted function on standardised features:
// decision = weights . x + bias (> 0 leans MCI); P(MCI) = 1 / (1 + exp(-decision))
// for logistic regression, Platt's 1 / (1 + exp(platt_a * decision + platt_b)) for SVMs.
struct LinearExport {
  std::vector<double> weights;
  double bias = 0.0;
  bool platt = false;
  double platt_a = 0.0, platt_b = 0.0;
};

class Classifier {
 public:
  virtual ~Classifier() = default;
  // "lr_l1", "svm_l1", "svm_l2", "rf" or "mlp".
  virtual const std::string& name() const = 0;
  // Fits on `x` (rows = participants) and labels `y` (0 = NL, 1 = MCI), with
  // all randomness from `seed`: the same data and seed give bit-identical
  // probabilities. Errors: kInvalidArgument when sizes disagree, a label is
  // not 0/1, a class is missing, a feature is not finite (the message names
  // its row and column), or a class has fewer members than the inner
  // cross-validation needs (2; the message says so and gives the counts);
  // kInternal for a solver failure (e.g. a non-finite MLP loss). A failed
  // Fit() leaves the classifier unfitted.
  virtual Status Fit(const Matrix& x, const std::vector<int>& y, std::uint64_t seed) = 0;
  // P(MCI) for each row; always finite, in [0, 1]. kFailedPrecondition before
  // Fit(); kInvalidArgument for a column count other than Fit()'s or a
  // non-finite feature.
  virtual Result<std::vector<double>> PredictProba(const Matrix& x) const = 0;
  // The hyper-parameters Fit() chose, as a JSON object text (for result
  // files), "{}" before Fit(). Keys per kind (docs/classifiers.md):
  //   lr_l1:  {"C": 0.25, "inner_cv_auc": ...}
  //   svm_*:  {"C": ..., "inner_cv_auc": ..., ["solver": "dual"|"primal",]
  //            "platt_a": ..., "platt_b": ...}
  //   rf:     {"trees": 100, "max_depth": 5 | null, "min_samples_leaf": 1,
  //            "features_per_split": ..., "inner_cv_auc": ...}
  //   mlp:    {"hidden": 64, "epochs": 200, "dropout": ..., "learning_rate": ...,
  //            "weight_decay": ..., "inner_cv_auc": ...}
  virtual std::string HyperparametersJson() const = 0;

  // The fitted decision function of a linear kind, for plain-C++ scoring
  // (MciScorer, bundles). kFailedPrecondition for "rf" and "mlp" (not
  // linear) and before Fit().
  virtual Result<LinearExport> ExportLinear() const;
};

// Options of the liblinear kinds ("lr_l1", "svm_l1", "svm_l2").
struct LinearClassifierOptions {
  // Candidate C values (inverse regularisation strength), tried in this order
  // after sorting ascending; CV-AUC ties go to the smaller C. Default: 2^-10,
  // 2^-9, ..., 2^6 (17 values).
  std::vector<double> c_grid;
  // Folds of the inner stratified cross-validation that picks C. Default 5;
  // reduced to the minority-class count when that is smaller (but >= 2).
  int inner_folds = 5;
  // Folds of the internal cross-validation whose decision values fit the
  // Platt sigmoid (SVM kinds only; libsvm uses 5). Same reduction rule.
  int platt_folds = 5;
  // liblinear stopping tolerance; 1e-4 is scikit-learn's `tol` default
  // (liblinear's own command-line defaults are looser: 0.01 / 0.1).
  double tolerance = 1e-4;
};

// Options of "rf" (our own CART forest; docs/classifiers.md).
struct RandomForestOptions {
  // Candidate forest sizes; CV-AUC ties go to the smaller. Default {100, 300}.
  std::vector<int> trees_grid;
  // Candidate depth limits; 0 means unlimited (scikit-learn's None). CV-AUC
  // ties go to the shallower (an unlimited depth counts as deepest).
  // Default {0, 5}.
  std::vector<int> max_depth_grid;
  // Minimum bootstrap samples in a leaf (scikit-learn default 1).
  int min_samples_leaf = 1;
  // Features tried per split; 0 = max(1, floor(sqrt(features))).
  int features_per_split = 0;
  // Folds of the inner stratified cross-validation (as for the linear kinds).
  int inner_folds = 5;
};

// Options of "mlp" (libtorch; docs/classifiers.md).
struct MlpOptions {
  // Candidate hidden-layer sizes; CV-AUC ties go to the smaller. Default {16, 64}.
  std::vector<int> hidden_grid;
  // Full-batch Adam epochs (fixed; no early stopping, see the docs). Default 200.
  int epochs = 200;
  double learning_rate = 1e-3;
  // Adam's L2 weight decay (scikit-learn's MLPClassifier alpha default).
  double weight_decay = 1e-4;
  // Dropout on the hidden layer during training; 0 disables it.
  double dropout = 0.2;
  // Folds of the inner stratified cross-validation (as for the linear kinds).
  int inner_folds = 5;
  // libtorch intra-op threads of the calling thread while Fit() runs
  // (restored afterwards; per thread with libtorch's OpenMP backend). 0 leaves
  // libtorch's setting alone. 1 (default): results do not depend on the
  // machine's core count, and parallel harness workers do not oversubscribe.
  int num_threads = 1;
};

// Options of every kind; MakeClassifier() uses the part for the kind asked
// for. Empty grids are replaced by the defaults above.
struct ClassifierOptions {
  LinearClassifierOptions linear;
  RandomForestOptions forest;
  MlpOptions mlp;
};

// The classifier of kind `name` with default options; kInvalidArgument for an
// unknown name (the message lists the known ones).
Result<std::unique_ptr<Classifier>> MakeClassifier(std::string_view name);
// As above with `options`; kInvalidArgument also for invalid options (a
// non-positive or non-finite grid value, fewer than 2 folds, ...).
Result<std::unique_ptr<Classifier>> MakeClassifier(std::string_view name,
                                                   const ClassifierOptions& options);
// Names of every kind, in the order of the method's Table 1.
const std::vector<std::string>& ClassifierNames();

}  // namespace screener
