// Private to the classifiers (classifier*.cpp): the random engine, stratified
// folds, AUC, input validation and the per-kind factories.
//
// Thread-safety: values and free functions; one Rng per use.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "common/random.h"
#include "common/status.h"
#include "models/learn/classifier.h"

namespace screener::classifier_internal {

// splitmix64 step (Steele, Lea & Flood 2014): advances *state, returns 64 bits.
std::uint64_t SplitMix64(std::uint64_t* state);

// A seed for the independent stream `stream` of `seed` (so that, e.g., the
// inner-CV folds and the model's own randomness never share draws).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

// Seed streams used inside Fit().
inline constexpr std::uint64_t kStreamInnerFolds = 1;
inline constexpr std::uint64_t kStreamPlattFolds = 2;
inline constexpr std::uint64_t kStreamModel = 3;

// The product's random engine (common/include/screener/common/random.h).
using Rng = ::screener::Rng;

// One train/test partition of row indices.
struct Fold {
  std::vector<std::size_t> train;
  std::vector<std::size_t> test;
};

// The number of stratified folds to use when `requested` are wanted: the
// minority-class count if that is smaller. kInvalidArgument, naming `what`
// (e.g. "lr_l1 inner cross-validation") and the counts, when it would be < 2.
// Precondition: y holds only 0/1.
Result<int> EffectiveFolds(const std::vector<int>& y, int requested, std::string_view what);

// `k` stratified folds of the rows of `y` (each class shuffled with `seed`
// and dealt round-robin; fold sizes differ by at most one per class). Index
// lists are sorted ascending. With k <= the minority count every test fold
// holds both classes and every train part too.
std::vector<Fold> StratifiedFolds(const std::vector<int>& y, int k, std::uint64_t seed);

// Area under the ROC curve of `scores` for labels `y` (1 = positive), ties
// counted 1/2 (Mann-Whitney). 0.5 when a class is absent.
double Auc(const std::vector<double>& scores, const std::vector<int>& y);

// The entries `indices` of `v`.
std::vector<int> Select(const std::vector<int>& v, const std::vector<std::size_t>& indices);

// Checks Fit() input: a well-formed matrix with rows == y.size() > 0 and
// cols > 0, labels 0/1 with both present, finite features. Messages start
// with `name`.
Status ValidateFitInput(std::string_view name, const Matrix& x, const std::vector<int>& y);
// Checks PredictProba() input: well-formed, `expected_cols` columns, finite.
Status ValidatePredictInput(std::string_view name, const Matrix& x, std::size_t expected_cols);

// Mean over `folds` of the AUC of the test-fold scores returned by
// `fit_and_score(train_rows, test_rows)`, or its error.
using FoldScorer = std::function<Result<std::vector<double>>(const Fold& fold)>;
Result<double> MeanFoldAuc(const std::vector<Fold>& folds, const std::vector<int>& y,
                           const FoldScorer& fit_and_score);

// Shortest decimal text that reads back as `v` (JSON number; v finite).
std::string JsonNumber(double v);

// Per-kind factories (options already validated and defaulted).
enum class LinearKind { kLogisticL1, kSvmL1, kSvmL2 };
std::unique_ptr<Classifier> MakeLinearClassifier(LinearKind kind,
                                                 const LinearClassifierOptions& options);
std::unique_ptr<Classifier> MakeRandomForestClassifier(const RandomForestOptions& options);
// "mlp" is trained by libtorch in the libtorch plugin (common/torch_plugin.h):
// kFailedPrecondition when the plugin cannot be opened.
Result<std::unique_ptr<Classifier>> MakeMlpClassifier(const MlpOptions& options);
// The plugin's entry point for it (models/torch/plugin.cpp).
inline constexpr char kMakeMlpClassifierSymbol[] = "screener_torch_make_mlp_classifier";
using MakeMlpClassifierFn = void (*)(const MlpOptions& options, std::unique_ptr<Classifier>* out);

}  // namespace screener::classifier_internal
