#include "models/learn/classifier.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

namespace screener {
namespace {

using ::testing::HasSubstr;

// --- Test helpers -------------------------------------------------------------

// AUC by counting pairs (ties 1/2): independent of the library's own.
double PairAuc(const std::vector<double>& scores, const std::vector<int>& y) {
  double wins = 0, pairs = 0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    if (y[i] != 1) continue;
    for (std::size_t j = 0; j < y.size(); ++j) {
      if (y[j] != 0) continue;
      pairs += 1;
      wins += scores[i] > scores[j] ? 1.0 : scores[i] == scores[j] ? 0.5 : 0.0;
    }
  }
  return pairs > 0 ? wins / pairs : 0.5;
}

// Test data from a fixed engine (mt19937_64's output is specified by the
// standard; the Gaussian is our own Box-Muller, so data are the same everywhere).
class TestRng {
 public:
  explicit TestRng(std::uint64_t seed) : engine_(seed) {}
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double Gaussian() {
    const double u = 1.0 - Uniform(), v = Uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
  std::size_t Below(std::size_t n) { return static_cast<std::size_t>(engine_() % n); }

 private:
  std::mt19937_64 engine_;
};

struct Dataset {
  Matrix x;
  std::vector<int> y;
};

// Gaussian features; label 1 iff x0 + 0.5 x1 > 0, with rows closer than
// `margin` to that boundary redrawn, so the classes are linearly separable.
Dataset Separable(std::size_t n, std::size_t p, std::uint64_t seed, double margin = 0.3) {
  TestRng rng(seed);
  Dataset d{Matrix(n, p), std::vector<int>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    double s = 0;
    do {
      for (std::size_t j = 0; j < p; ++j) d.x.at(i, j) = rng.Gaussian();
      s = d.x.at(i, 0) + 0.5 * d.x.at(i, 1);
    } while (std::fabs(s) < margin);
    d.y[i] = s > 0 ? 1 : 0;
  }
  return d;
}

// Gaussian features, labels independent of them with P(1) = `positive_rate`.
Dataset RandomLabels(std::size_t n, std::size_t p, std::uint64_t seed, double positive_rate = 0.5) {
  TestRng rng(seed);
  Dataset d{Matrix(n, p), std::vector<int>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j) d.x.at(i, j) = rng.Gaussian();
    d.y[i] = rng.Uniform() < positive_rate ? 1 : 0;
  }
  return d;
}

// The product's small cohort shape: `n` participants, exactly `mci` with label 1.
Dataset SmallCohort(std::size_t n, std::size_t mci, std::size_t p, std::uint64_t seed) {
  TestRng rng(seed);
  Dataset d{Matrix(n, p), std::vector<int>(n, 0)};
  for (std::size_t i = 0; i < mci; ++i) d.y[i] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j) {
      d.x.at(i, j) = rng.Gaussian() + (j < 3 && d.y[i] == 1 ? 0.8 : 0.0);
    }
  }
  return d;
}

struct HeldOutSplit {
  std::vector<std::size_t> train, test;
};

// Stratified shuffle split with `test_fraction` of each class held out.
HeldOutSplit StratifiedSplit(const std::vector<int>& y, double test_fraction, std::uint64_t seed) {
  TestRng rng(seed);
  HeldOutSplit s;
  for (int label : {0, 1}) {
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < y.size(); ++i) {
      if (y[i] == label) members.push_back(i);
    }
    for (std::size_t i = members.size(); i > 1; --i)
      std::swap(members[i - 1], members[rng.Below(i)]);
    const auto n_test = static_cast<std::size_t>(std::ceil(test_fraction * members.size()));
    s.test.insert(s.test.end(), members.begin(), members.begin() + n_test);
    s.train.insert(s.train.end(), members.begin() + n_test, members.end());
  }
  std::sort(s.train.begin(), s.train.end());
  std::sort(s.test.begin(), s.test.end());
  return s;
}

std::vector<int> Labels(const std::vector<int>& y, const std::vector<std::size_t>& idx) {
  std::vector<int> out;
  out.reserve(idx.size());
  for (std::size_t i : idx) out.push_back(y[i]);
  return out;
}

std::unique_ptr<Classifier> Make(const std::string& name) {
  Result<std::unique_ptr<Classifier>> c = MakeClassifier(name);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

// Default options except a shorter MLP training (60 epochs): for the tests of
// determinism and error paths, which do not depend on the epoch count. The
// default 200 epochs are exercised by the AUC tests and the JSON test.
std::unique_ptr<Classifier> MakeQuick(const std::string& name) {
  ClassifierOptions o;
  o.mlp.epochs = 60;
  Result<std::unique_ptr<Classifier>> c = MakeClassifier(name, o);
  EXPECT_TRUE(c.ok()) << c.status().ToString();
  return std::move(c).value();
}

// Standardises with training statistics, fits, and returns the test AUC.
double HeldOutAuc(Classifier& clf, const Dataset& d, const HeldOutSplit& s, std::uint64_t seed) {
  Standardizer st;
  st.Fit(d.x.Rows(s.train));
  const Status fit = clf.Fit(st.Transform(d.x.Rows(s.train)), Labels(d.y, s.train), seed);
  EXPECT_TRUE(fit.ok()) << fit.ToString();
  if (!fit.ok()) return 0.0;
  const Result<std::vector<double>> p = clf.PredictProba(st.Transform(d.x.Rows(s.test)));
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  if (!p.ok()) return 0.0;
  for (double v : *p) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  return PairAuc(*p, Labels(d.y, s.test));
}

// --- Matrix and Standardizer --------------------------------------------------

TEST(ClassifierMatrixTest, RowsSelectsInOrder) {
  Matrix m(3, 2);
  m.data = {1, 2, 3, 4, 5, 6};
  const Matrix r = m.Rows({2, 0, 2});
  ASSERT_EQ(r.rows, 3u);
  ASSERT_EQ(r.cols, 2u);
  EXPECT_EQ(r.data, (std::vector<double>{5, 6, 1, 2, 5, 6}));
  EXPECT_EQ(m.Rows({}).rows, 0u);
  EXPECT_THROW((void)m.Rows({3}), std::out_of_range);
}

TEST(ClassifierStandardizerTest, PopulationSdAndConstantColumn) {
  Matrix train(4, 3);
  // Column 0: 1,2,3,4 (mean 2.5, population sd sqrt(1.25)); column 1 constant
  // 0.1 (not exactly representable: must still give sd 0); column 2: 0,0,0,8.
  train.data = {1, 0.1, 0, 2, 0.1, 0, 3, 0.1, 0, 4, 0.1, 8};
  Standardizer st;
  st.Fit(train);
  EXPECT_DOUBLE_EQ(st.mean()[0], 2.5);
  EXPECT_DOUBLE_EQ(st.sd()[0], std::sqrt(1.25));
  EXPECT_EQ(st.sd()[1], 0.0);
  EXPECT_DOUBLE_EQ(st.mean()[2], 2.0);
  EXPECT_DOUBLE_EQ(st.sd()[2], std::sqrt(12.0));
  const Matrix z = st.Transform(train);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(z.at(i, 1), 0.0);
  double sum = 0, squares = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    sum += z.at(i, 0);
    squares += z.at(i, 0) * z.at(i, 0);
  }
  EXPECT_NEAR(sum, 0.0, 1e-12);
  EXPECT_NEAR(squares / 4, 1.0, 1e-12);

  // New data use the training statistics, including for the constant column.
  Matrix test(1, 3);
  test.data = {5, 7, 2};
  const Matrix zt = st.Transform(test);
  EXPECT_DOUBLE_EQ(zt.at(0, 0), 2.5 / std::sqrt(1.25));
  EXPECT_EQ(zt.at(0, 1), 0.0);
  EXPECT_DOUBLE_EQ(zt.at(0, 2), 0.0);
  // Wrong width: empty result (callers then fail the shape check).
  EXPECT_EQ(st.Transform(Matrix(2, 4)).rows, 0u);
}

// --- Factory --------------------------------------------------------------------

TEST(ClassifierFactoryTest, NamesInTableOrder) {
  EXPECT_EQ(ClassifierNames(),
            (std::vector<std::string>{"lr_l1", "svm_l1", "svm_l2", "rf", "mlp"}));
  for (const std::string& name : ClassifierNames()) {
    const auto c = MakeClassifier(name);
    ASSERT_TRUE(c.ok()) << name;
    EXPECT_EQ((*c)->name(), name);
    EXPECT_EQ((*c)->HyperparametersJson(), "{}");
  }
}

TEST(ClassifierFactoryTest, UnknownNameListsKnown) {
  const auto c = MakeClassifier("svm_rbf");
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(c.status().message(), HasSubstr("svm_rbf"));
  EXPECT_THAT(c.status().message(), HasSubstr("lr_l1, svm_l1, svm_l2, rf, mlp"));
}

TEST(ClassifierFactoryTest, RejectsBadOptions) {
  ClassifierOptions o;
  o.linear.c_grid = {1.0, -2.0};
  EXPECT_EQ(MakeClassifier("svm_l2", o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.linear.inner_folds = 1;
  EXPECT_EQ(MakeClassifier("lr_l1", o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.forest.trees_grid = {0};
  EXPECT_EQ(MakeClassifier("rf", o).status().code(), StatusCode::kInvalidArgument);
  o = {};
  o.mlp.dropout = 1.0;
  EXPECT_EQ(MakeClassifier("mlp", o).status().code(), StatusCode::kInvalidArgument);
}

// --- Every kind -------------------------------------------------------------------

class ClassifierKindTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ClassifierKindTest, LearnsLinearlySeparableData) {
  const Dataset d = Separable(200, 10, 11);
  const HeldOutSplit s = StratifiedSplit(d.y, 0.35, 12);
  const auto clf = Make(GetParam());
  const double auc = HeldOutAuc(*clf, d, s, 7);
  EXPECT_GE(auc, 0.95) << clf->HyperparametersJson();
  RecordProperty("auc", std::to_string(auc));
}

TEST_P(ClassifierKindTest, RandomLabelsGiveChanceAuc) {
  // 20 splits for the fast linear kinds; fewer for rf / mlp (slower fits;
  // the mean of 3 splits still has sd ~0.04 here, far inside the band).
  const int splits = GetParam() == "mlp" ? 3 : GetParam() == "rf" ? 5 : 20;
  const Dataset d = RandomLabels(200, 10, 21);
  double total = 0;
  for (int r = 0; r < splits; ++r) {
    const auto clf = Make(GetParam());
    total += HeldOutAuc(*clf, d, StratifiedSplit(d.y, 0.35, 100 + r), 1000 + r);
  }
  const double mean = total / splits;
  RecordProperty("mean_auc", std::to_string(mean));
  EXPECT_GE(mean, 0.35);
  EXPECT_LE(mean, 0.65);
}

TEST_P(ClassifierKindTest, SameSeedSameProbabilities) {
  const Dataset d = SmallCohort(41, 14, 30, 31);
  const HeldOutSplit s = StratifiedSplit(d.y, 0.35, 32);  // 26 train (9 MCI), 15 test
  ASSERT_EQ(s.train.size(), 26u);
  Standardizer st;
  st.Fit(d.x.Rows(s.train));
  const Matrix train = st.Transform(d.x.Rows(s.train));
  const Matrix test = st.Transform(d.x.Rows(s.test));
  const std::vector<int> y = Labels(d.y, s.train);
  ASSERT_EQ(std::count(y.begin(), y.end(), 1), 9);

  const auto a = MakeQuick(GetParam());
  const auto b = MakeQuick(GetParam());
  ASSERT_TRUE(a->Fit(train, y, 42).ok());
  ASSERT_TRUE(b->Fit(train, y, 42).ok());
  const auto pa = a->PredictProba(test);
  const auto pb = b->PredictProba(test);
  ASSERT_TRUE(pa.ok());
  ASSERT_TRUE(pb.ok());
  EXPECT_EQ(*pa, *pb);  // bit-identical
  EXPECT_EQ(a->HyperparametersJson(), b->HyperparametersJson());
  for (double p : *pa) {
    EXPECT_TRUE(std::isfinite(p));
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
  }
  // Refitting the same object reproduces it too.
  ASSERT_TRUE(a->Fit(train, y, 42).ok());
  EXPECT_EQ(*a->PredictProba(test), *pa);
}

// liblinear's rand() and libtorch's thread setting are process-wide; fits on
// two threads at once must still equal a fit alone.
TEST_P(ClassifierKindTest, ConcurrentFitsMatchSequential) {
  const Dataset d = SmallCohort(20, 7, 6, 91);
  const auto alone = MakeQuick(GetParam());
  ASSERT_TRUE(alone->Fit(d.x, d.y, 5).ok());
  const std::vector<double> expected = *alone->PredictProba(d.x);

  const auto a = MakeQuick(GetParam());
  const auto b = MakeQuick(GetParam());
  Status sa, sb;
  std::thread ta([&] { sa = a->Fit(d.x, d.y, 5); });
  std::thread tb([&] { sb = b->Fit(d.x, d.y, 5); });
  ta.join();
  tb.join();
  ASSERT_TRUE(sa.ok()) << sa.ToString();
  ASSERT_TRUE(sb.ok()) << sb.ToString();
  EXPECT_EQ(*a->PredictProba(d.x), expected);
  EXPECT_EQ(*b->PredictProba(d.x), expected);
}

TEST_P(ClassifierKindTest, HyperparametersJsonNamesChoice) {
  const Dataset d = SmallCohort(26, 9, 12, 41);
  const auto clf = Make(GetParam());
  ASSERT_TRUE(clf->Fit(d.x, d.y, 3).ok());
  const std::string json = clf->HyperparametersJson();
  EXPECT_EQ(json.front(), '{');
  EXPECT_EQ(json.back(), '}');
  if (GetParam() == "rf") {
    EXPECT_THAT(json, HasSubstr("\"trees\": "));
    EXPECT_THAT(json, HasSubstr("\"max_depth\": "));
  } else if (GetParam() == "mlp") {
    EXPECT_THAT(json, HasSubstr("\"hidden\": "));
    EXPECT_THAT(json, HasSubstr("\"epochs\": 200"));
  } else {
    EXPECT_THAT(json, HasSubstr("\"C\": "));
  }
}

TEST_P(ClassifierKindTest, RefusesClassWithOneMember) {
  Dataset d = SmallCohort(20, 1, 5, 51);
  const auto clf = Make(GetParam());
  const Status st = clf->Fit(d.x, d.y, 1);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("at least 2 members of each class"));
  EXPECT_THAT(st.message(), HasSubstr("1 MCI"));
  EXPECT_FALSE(clf->PredictProba(d.x).ok());
}

TEST_P(ClassifierKindTest, TwoPerClassUsesTwoFolds) {
  Dataset d = SmallCohort(12, 2, 4, 52);
  const auto clf = MakeQuick(GetParam());
  const Status st = clf->Fit(d.x, d.y, 1);
  EXPECT_TRUE(st.ok()) << st.ToString();
  EXPECT_TRUE(clf->PredictProba(d.x).ok());
}

TEST_P(ClassifierKindTest, RejectsBadShapesAndLabels) {
  const Dataset d = SmallCohort(20, 8, 4, 53);
  const auto clf = MakeQuick(GetParam());
  std::vector<int> short_y(d.y.begin(), d.y.end() - 1);
  Status st = clf->Fit(d.x, short_y, 1);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("20 feature rows but 19 labels"));

  EXPECT_EQ(clf->Fit(Matrix(), {}, 1).code(), StatusCode::kInvalidArgument);

  std::vector<int> one_class(d.y.size(), 0);
  st = clf->Fit(d.x, one_class, 1);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("both classes"));

  std::vector<int> bad_label = d.y;
  bad_label[3] = 2;
  st = clf->Fit(d.x, bad_label, 1);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("row 3"));

  Matrix ragged = d.x;
  ragged.data.pop_back();
  EXPECT_EQ(clf->Fit(ragged, d.y, 1).code(), StatusCode::kInvalidArgument);

  // After a good fit, PredictProba checks the width.
  ASSERT_TRUE(clf->Fit(d.x, d.y, 1).ok());
  const auto wrong = clf->PredictProba(Matrix(2, 5));
  EXPECT_EQ(wrong.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong.status().message(), HasSubstr("fitted on 4"));
  const auto empty = clf->PredictProba(Matrix(0, 4));
  ASSERT_TRUE(empty.ok());
  EXPECT_TRUE(empty->empty());
}

TEST_P(ClassifierKindTest, RejectsNonFiniteFeatures) {
  Dataset d = SmallCohort(20, 8, 4, 54);
  const auto clf = MakeQuick(GetParam());
  Matrix nan = d.x;
  nan.at(5, 2) = std::nan("");
  Status st = clf->Fit(nan, d.y, 1);
  EXPECT_EQ(st.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(st.message(), HasSubstr("row 5, column 2"));

  ASSERT_TRUE(clf->Fit(d.x, d.y, 1).ok());
  Matrix inf = d.x.Rows({0, 1});
  inf.at(1, 3) = INFINITY;
  const auto p = clf->PredictProba(inf);
  EXPECT_EQ(p.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(p.status().message(), HasSubstr("row 1, column 3"));
}

TEST_P(ClassifierKindTest, PredictBeforeFitFails) {
  const auto clf = Make(GetParam());
  const auto p = clf->PredictProba(Matrix(1, 3));
  EXPECT_EQ(p.status().code(), StatusCode::kFailedPrecondition);
}

TEST_P(ClassifierKindTest, FailedFitForgetsPreviousModel) {
  const Dataset d = SmallCohort(20, 8, 4, 55);
  const auto clf = MakeQuick(GetParam());
  ASSERT_TRUE(clf->Fit(d.x, d.y, 1).ok());
  EXPECT_FALSE(clf->Fit(d.x, std::vector<int>(20, 1), 1).ok());
  EXPECT_EQ(clf->PredictProba(d.x).status().code(), StatusCode::kFailedPrecondition);
}

INSTANTIATE_TEST_SUITE_P(Classifier, ClassifierKindTest, ::testing::ValuesIn(ClassifierNames()),
                         [](const auto& info) { return info.param; });

// --- Kind-specific ------------------------------------------------------------------

// Along a single informative feature, the SVMs' Platt probabilities and LR's
// probabilities rise monotonically.
TEST(ClassifierLinearTest, ProbabilitiesMonotoneInDecision) {
  Dataset d = Separable(120, 3, 61, 0.0);
  for (const std::string name : {"lr_l1", "svm_l1", "svm_l2"}) {
    const auto clf = Make(name);
    ASSERT_TRUE(clf->Fit(d.x, d.y, 5).ok()) << name;
    Matrix grid(41, 3);
    for (std::size_t i = 0; i < grid.rows; ++i) grid.at(i, 0) = -4.0 + 0.2 * i;
    const auto p = clf->PredictProba(grid);
    ASSERT_TRUE(p.ok());
    for (std::size_t i = 1; i < p->size(); ++i) EXPECT_GE((*p)[i], (*p)[i - 1]) << name << " " << i;
    EXPECT_LT(p->front(), 0.2) << name;
    EXPECT_GT(p->back(), 0.8) << name;
  }
}

TEST(ClassifierLinearTest, CustomGridIsUsed) {
  ClassifierOptions o;
  o.linear.c_grid = {0.5};
  const auto clf = MakeClassifier("svm_l2", o);
  ASSERT_TRUE(clf.ok());
  const Dataset d = SmallCohort(26, 9, 6, 62);
  ASSERT_TRUE((*clf)->Fit(d.x, d.y, 1).ok());
  EXPECT_THAT((*clf)->HyperparametersJson(), HasSubstr("\"C\": 0.5,"));
  EXPECT_THAT((*clf)->HyperparametersJson(), HasSubstr("\"platt_a\": -"));
}

TEST(ClassifierLinearTest, SeedChangesOnlyThroughFolds) {
  // Different seeds give different inner folds; both fits must still work
  // and give valid probabilities (they may or may not differ).
  const Dataset d = SmallCohort(26, 9, 6, 63);
  const auto a = Make("svm_l2");
  const auto b = Make("svm_l2");
  ASSERT_TRUE(a->Fit(d.x, d.y, 1).ok());
  ASSERT_TRUE(b->Fit(d.x, d.y, 2).ok());
  ASSERT_TRUE(a->PredictProba(d.x).ok());
  ASSERT_TRUE(b->PredictProba(d.x).ok());
}

TEST(ClassifierForestTest, DepthLimitAndUnlimitedBothFit) {
  for (int depth : {0, 1, 5}) {
    ClassifierOptions o;
    o.forest.trees_grid = {20};
    o.forest.max_depth_grid = {depth};
    const auto clf = MakeClassifier("rf", o);
    ASSERT_TRUE(clf.ok());
    const Dataset d = Separable(100, 4, 71);
    ASSERT_TRUE((*clf)->Fit(d.x, d.y, 9).ok());
    const std::string json = (*clf)->HyperparametersJson();
    EXPECT_THAT(json, HasSubstr("\"trees\": 20"));
    EXPECT_THAT(json, HasSubstr(depth == 0 ? "\"max_depth\": null"
                                           : "\"max_depth\": " + std::to_string(depth)));
    const auto p = (*clf)->PredictProba(d.x);
    ASSERT_TRUE(p.ok());
    EXPECT_GT(PairAuc(*p, d.y), depth == 1 ? 0.8 : 0.95) << depth;
  }
}

TEST(ClassifierForestTest, ConstantFeaturesGiveConstantProbability) {
  Matrix x(10, 3);  // all zero
  std::vector<int> y = {0, 1, 0, 1, 0, 1, 0, 1, 0, 0};
  ClassifierOptions o;
  o.forest.trees_grid = {10};
  const auto clf = MakeClassifier("rf", o);
  ASSERT_TRUE(clf.ok());
  ASSERT_TRUE((*clf)->Fit(x, y, 1).ok());
  const auto p = (*clf)->PredictProba(x);
  ASSERT_TRUE(p.ok());
  for (double v : *p) EXPECT_DOUBLE_EQ(v, (*p)[0]);
}

TEST(ClassifierMlpTest, DifferentSeedsDiffer) {
  ClassifierOptions o;
  o.mlp.hidden_grid = {8};
  o.mlp.epochs = 50;
  const Dataset d = SmallCohort(26, 9, 6, 81);
  const auto a = MakeClassifier("mlp", o);
  const auto b = MakeClassifier("mlp", o);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_TRUE((*a)->Fit(d.x, d.y, 1).ok());
  ASSERT_TRUE((*b)->Fit(d.x, d.y, 2).ok());
  EXPECT_NE(*(*a)->PredictProba(d.x), *(*b)->PredictProba(d.x));
}

}  // namespace
}  // namespace screener
