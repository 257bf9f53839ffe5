// "lr_l1", "svm_l1", "svm_l2": liblinear models with C chosen by inner
// stratified cross-validation (AUC of decision values) and, for the SVMs,
// Platt-scaled probabilities (docs/classifiers.md).
//
// liblinear's coordinate-descent solvers shuffle with the C library's
// rand(); every train() call here reseeds it with srand() under a
// process-wide mutex, so fits are deterministic even when several run on
// different threads (they are serialised while inside liblinear).
#include <linear.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "models/learn/classifier_internal.h"
#include "models/learn/platt.h"

namespace screener::classifier_internal {
namespace {

// liblinear's bias feature value: 1, like scikit-learn's intercept_scaling=1.
// As in scikit-learn, the bias weight is regularised like the others.
constexpr double kBias = 1.0;

std::mutex& LiblinearMutex() {
  static std::mutex mu;
  return mu;
}

void SilenceLiblinear() {
  static std::once_flag once;
  std::call_once(once, [] { set_print_string_function([](const char*) {}); });
}

struct ModelDeleter {
  void operator()(model* m) const { free_and_destroy_model(&m); }
};
using ModelPtr = std::unique_ptr<model, ModelDeleter>;

// Fills `nodes` with row `row` of `x` in liblinear's sparse format (every
// column, then the bias feature, then the terminator).
void RowToNodes(const Matrix& x, std::size_t row, std::vector<feature_node>* nodes) {
  nodes->resize(x.cols + 2);
  const double* values = x.row(row);
  for (std::size_t j = 0; j < x.cols; ++j) {
    (*nodes)[j] = {static_cast<int>(j) + 1, values[j]};
  }
  (*nodes)[x.cols] = {static_cast<int>(x.cols) + 1, kBias};
  (*nodes)[x.cols + 1] = {-1, 0.0};
}

// A trained liblinear model with its decision values oriented towards MCI.
class LinearModel {
 public:
  // Trains on the rows `rows` of `x` with labels `y` (indexed like x).
  static Result<LinearModel> Train(const Matrix& x, const std::vector<int>& y,
                                   const std::vector<std::size_t>& rows, int solver, double c,
                                   double tolerance, std::uint64_t seed) {
    const std::size_t stride = x.cols + 2;
    std::vector<feature_node> storage(rows.size() * stride);
    std::vector<feature_node*> instances(rows.size());
    std::vector<double> labels(rows.size());
    std::vector<feature_node> nodes;
    for (std::size_t k = 0; k < rows.size(); ++k) {
      RowToNodes(x, rows[k], &nodes);
      std::copy(nodes.begin(), nodes.end(),
                storage.begin() + static_cast<std::ptrdiff_t>(k * stride));
      instances[k] = storage.data() + k * stride;
      labels[k] = y[rows[k]];
    }
    problem prob{};
    prob.l = static_cast<int>(rows.size());
    prob.n = static_cast<int>(x.cols) + 1;  // + the bias feature
    prob.y = labels.data();
    prob.x = instances.data();
    prob.bias = kBias;

    parameter param{};
    param.solver_type = solver;
    param.eps = tolerance;
    param.C = c;
    param.nr_weight = 0;
    param.weight_label = nullptr;
    param.weight = nullptr;
    param.p = 0.1;  // unused by classification solvers
    param.init_sol = nullptr;

    SilenceLiblinear();
    if (const char* error = check_parameter(&prob, &param)) {
      return Status::Internal(std::string("liblinear rejected parameters: ") + error);
    }
    ModelPtr m;
    {
      std::lock_guard<std::mutex> lock(LiblinearMutex());
      std::srand(static_cast<unsigned>(seed ^ (seed >> 32)));
      m.reset(train(&prob, &param));
    }
    if (!m) {
      return Status::Internal("liblinear train() returned no model");
    }
    LinearModel out;
    out.cols_ = x.cols;
    out.mci_is_first_ = m->label[0] == 1;
    out.model_ = std::shared_ptr<model>(m.release(), ModelDeleter());
    return out;
  }

  // w.x + b for row `row` of `x`; > 0 means MCI is predicted.
  double Decision(const Matrix& x, std::size_t row, std::vector<feature_node>* nodes) const {
    RowToNodes(x, row, nodes);
    double value = 0.0;
    predict_values(model_.get(), nodes->data(), &value);
    return mci_is_first_ ? value : -value;
  }

  // liblinear's P(MCI) (logistic regression solvers only).
  double Probability(const Matrix& x, std::size_t row, std::vector<feature_node>* nodes) const {
    RowToNodes(x, row, nodes);
    double estimates[2] = {0.5, 0.5};
    predict_probability(model_.get(), nodes->data(), estimates);
    return mci_is_first_ ? estimates[0] : estimates[1];
  }

  std::size_t cols() const { return cols_; }

  // Weights and bias oriented towards MCI (liblinear keeps the bias weight
  // last, multiplied by the bias feature kBias).
  void Export(std::vector<double>* w, double* b) const {
    const double sign = mci_is_first_ ? 1.0 : -1.0;
    w->assign(cols_, 0.0);
    for (std::size_t j = 0; j < cols_; ++j) (*w)[j] = sign * model_->w[j];
    *b = sign * model_->w[cols_] * kBias;
  }

 private:
  std::shared_ptr<model> model_;
  std::size_t cols_ = 0;
  bool mci_is_first_ = true;
};

// Decision values of `m` for the rows `rows` of `x`.
std::vector<double> Decisions(const LinearModel& m, const Matrix& x,
                              const std::vector<std::size_t>& rows) {
  std::vector<double> out;
  out.reserve(rows.size());
  std::vector<feature_node> nodes;
  for (std::size_t r : rows) {
    out.push_back(m.Decision(x, r, &nodes));
  }
  return out;
}

double Clamp01(double p) {
  if (!std::isfinite(p)) {
    return 0.5;
  }
  return std::clamp(p, 0.0, 1.0);
}

class LinearClassifier final : public Classifier {
 public:
  LinearClassifier(LinearKind kind, LinearClassifierOptions options)
      : kind_(kind), options_(std::move(options)) {
    switch (kind_) {
      case LinearKind::kLogisticL1:
        name_ = "lr_l1";
        solver_ = L1R_LR;
        break;
      case LinearKind::kSvmL1:
        name_ = "svm_l1";
        solver_ = L1R_L2LOSS_SVC;
        break;
      case LinearKind::kSvmL2:
        name_ = "svm_l2";
        solver_ = L2R_L2LOSS_SVC_DUAL;  // per Fit(): see SvmL2Solver()
        break;
    }
  }

  const std::string& name() const override { return name_; }

  Status Fit(const Matrix& x, const std::vector<int>& y, std::uint64_t seed) override {
    model_.reset();
    SCREENER_RETURN_IF_ERROR(ValidateFitInput(name_, x, y));
    if (kind_ == LinearKind::kSvmL2) {
      solver_ = SvmL2Solver(x);
    }
    SCREENER_ASSIGN_OR_RETURN(const int inner_k, EffectiveFolds(y, options_.inner_folds,
                                                                name_ + " inner cross-validation"));
    int platt_k = 0;
    if (UsesPlatt()) {
      SCREENER_ASSIGN_OR_RETURN(
          platt_k, EffectiveFolds(y, options_.platt_folds, name_ + " Platt cross-validation"));
    }
    const std::uint64_t model_seed = DeriveSeed(seed, kStreamModel);

    // C by inner CV: mean test-fold AUC of the decision values; the grid is
    // ascending and only a strictly better AUC replaces the incumbent, so
    // ties go to the smaller C (stronger regularisation).
    const std::vector<Fold> folds =
        StratifiedFolds(y, inner_k, DeriveSeed(seed, kStreamInnerFolds));
    double best_c = options_.c_grid.front();
    double best_auc = -1.0;
    for (double c : options_.c_grid) {
      SCREENER_ASSIGN_OR_RETURN(const double auc, CrossValidatedAuc(x, y, folds, c, model_seed));
      if (auc > best_auc + 1e-12) {
        best_auc = auc;
        best_c = c;
      }
    }

    std::vector<std::size_t> all(x.rows);
    for (std::size_t i = 0; i < all.size(); ++i) {
      all[i] = i;
    }
    SCREENER_ASSIGN_OR_RETURN(
        LinearModel final_model,
        LinearModel::Train(x, y, all, solver_, best_c, options_.tolerance, model_seed));

    PlattSigmoid sigmoid;
    if (UsesPlatt()) {
      // As libsvm's svm_binary_svc_probability: out-of-fold decision values
      // of the chosen C on fresh folds of the training data, then the sigmoid.
      std::vector<double> decisions(x.rows, 0.0);
      for (const Fold& fold : StratifiedFolds(y, platt_k, DeriveSeed(seed, kStreamPlattFolds))) {
        SCREENER_ASSIGN_OR_RETURN(
            LinearModel m,
            LinearModel::Train(x, y, fold.train, solver_, best_c, options_.tolerance, model_seed));
        const std::vector<double> d = Decisions(m, x, fold.test);
        for (std::size_t k = 0; k < fold.test.size(); ++k) {
          decisions[fold.test[k]] = d[k];
        }
      }
      SCREENER_ASSIGN_OR_RETURN(sigmoid, FitPlattSigmoid(decisions, y));
    }

    c_ = best_c;
    inner_auc_ = best_auc;
    sigmoid_ = sigmoid;
    model_ = std::make_unique<LinearModel>(std::move(final_model));
    return Status::Ok();
  }

  Result<std::vector<double>> PredictProba(const Matrix& x) const override {
    if (!model_) {
      return Status::FailedPrecondition(name_ + ": PredictProba() before Fit()");
    }
    SCREENER_RETURN_IF_ERROR(ValidatePredictInput(name_, x, model_->cols()));
    std::vector<double> out(x.rows);
    std::vector<feature_node> nodes;
    for (std::size_t i = 0; i < x.rows; ++i) {
      out[i] = Clamp01(UsesPlatt() ? sigmoid_.Probability(model_->Decision(x, i, &nodes))
                                   : model_->Probability(x, i, &nodes));
    }
    return out;
  }

  std::string HyperparametersJson() const override {
    if (!model_) {
      return "{}";
    }
    std::string json =
        "{\"C\": " + JsonNumber(c_) + ", \"inner_cv_auc\": " + JsonNumber(inner_auc_);
    if (kind_ == LinearKind::kSvmL2) {
      json += std::string(", \"solver\": ") +
              (solver_ == L2R_L2LOSS_SVC_DUAL ? "\"dual\"" : "\"primal\"");
    }
    if (UsesPlatt()) {
      json +=
          ", \"platt_a\": " + JsonNumber(sigmoid_.a) + ", \"platt_b\": " + JsonNumber(sigmoid_.b);
    }
    return json + "}";
  }

  Result<LinearExport> ExportLinear() const override {
    if (!model_) return Status::FailedPrecondition(name_ + ": ExportLinear() before Fit()");
    LinearExport out;
    model_->Export(&out.weights, &out.bias);
    out.platt = UsesPlatt();
    out.platt_a = sigmoid_.a;
    out.platt_b = sigmoid_.b;
    return out;
  }

 private:
  bool UsesPlatt() const { return kind_ != LinearKind::kLogisticL1; }

  // L2-penalised squared hinge has two liblinear solvers for the same
  // optimum: dual coordinate descent (scikit-learn LinearSVC's historical
  // default) and primal trust-region Newton. As scikit-learn's dual="auto",
  // the dual is used when samples <= features (the product's case: tens of
  // participants, hundreds to thousands of features) and the primal
  // otherwise, where the dual runs into its iteration cap at large C.
  static int SvmL2Solver(const Matrix& x) {
    return x.rows <= x.cols ? L2R_L2LOSS_SVC_DUAL : L2R_L2LOSS_SVC;
  }

  // Mean test-fold AUC of the decision values of models with `c`.
  Result<double> CrossValidatedAuc(const Matrix& x, const std::vector<int>& y,
                                   const std::vector<Fold>& folds, double c,
                                   std::uint64_t seed) const {
    return MeanFoldAuc(folds, y, [&](const Fold& fold) -> Result<std::vector<double>> {
      Result<LinearModel> m =
          LinearModel::Train(x, y, fold.train, solver_, c, options_.tolerance, seed);
      if (!m.ok()) {
        return m.status();
      }
      return Decisions(*m, x, fold.test);
    });
  }

  LinearKind kind_;
  LinearClassifierOptions options_;
  std::string name_;
  int solver_ = L2R_L2LOSS_SVC_DUAL;
  // Fitted state (model_ null before a successful Fit()).
  std::unique_ptr<LinearModel> model_;
  double c_ = 0.0;
  double inner_auc_ = 0.0;
  PlattSigmoid sigmoid_;
};

}  // namespace

std::unique_ptr<Classifier> MakeLinearClassifier(LinearKind kind,
                                                 const LinearClassifierOptions& options) {
  return std::make_unique<LinearClassifier>(kind, options);
}

}  // namespace screener::classifier_internal
