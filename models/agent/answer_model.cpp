#include "models/agent/answer_model.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/binary_io.h"

namespace screener {
namespace {

constexpr std::string_view kAnswerModelMagic = "SCRANSW1";

// 10-point Gauss-Hermite rule for the integral of exp(-x^2) f(x).
constexpr double kHermiteNodes[] = {-3.4361591188377376, -2.5327316742327897, -1.7566836492998818,
                                    -1.0366108297895136, -0.3429013272237046, 0.3429013272237046,
                                    1.0366108297895136,  1.7566836492998818,  2.5327316742327897,
                                    3.4361591188377376};
constexpr double kHermiteWeights[] = {
    7.640432855232621e-06, 0.0013436457467812327, 0.033874394455481063, 0.2401386110823147,
    0.6108626337353258,    0.6108626337353258,    0.2401386110823147,   0.033874394455481063,
    0.0013436457467812327, 7.640432855232621e-06};

double Logistic(double z) {
  return z >= 0 ? 1.0 / (1.0 + std::exp(-z)) : std::exp(z) / (1.0 + std::exp(z));
}

double Entropy(double p) {
  if (p <= 0.0 || p >= 1.0) return 0.0;
  return -p * std::log(p) - (1.0 - p) * std::log(1.0 - p);
}

// Bounds far outside any trained model (the trainer floors variances at
// 1e-6) that keep every score, log-odds and P(MCI) finite for any float
// answer. Without them, finite but extreme values (a question mean of 1e51
// over an sd of 1e-309) gave P(MCI) = NaN (found by
// tests/fuzz/binary_readers_fuzzer.cpp).
constexpr double kMaxMagnitude = 1e9;
constexpr double kMinSd = 1e-4;
constexpr double kMinNoiseVar = 1e-7;

bool AllWithin(const std::vector<double>& v, double lo, double hi) {
  for (double x : v)
    if (!(x >= lo && x <= hi)) return false;  // NaN fails too
  return true;
}

Status CheckSizes(const AnswerModel::Parameters& p) {
  const std::size_t qd = p.num_questions * p.dim;
  if (p.dim == 0 || p.num_questions == 0)
    return Status::InvalidArgument("answer model: empty dimensions");
  if (p.question_mean.size() != qd || p.question_sd.size() != qd || p.direction.size() != p.dim ||
      p.class_mean[0].size() != p.num_questions || p.class_mean[1].size() != p.num_questions ||
      p.noise_var.size() != p.num_questions)
    return Status::InvalidArgument("answer model: parameter sizes disagree");
  return Status::Ok();
}

Status CheckValues(const AnswerModel::Parameters& p) {
  constexpr double kMax = kMaxMagnitude;
  for (const auto* v : {&p.question_mean, &p.direction, &p.class_mean[0], &p.class_mean[1]})
    if (!AllWithin(*v, -kMax, kMax))
      return Status::InvalidArgument("answer model: a mean or weight is not finite or beyond 1e9");
  if (!AllWithin(p.question_sd, kMinSd, kMax))
    return Status::InvalidArgument("answer model: question sd must be in [1e-4, 1e9]");
  if (!AllWithin(p.noise_var, kMinNoiseVar, kMax))
    return Status::InvalidArgument("answer model: noise variance must be in [1e-7, 1e9]");
  if (!AllWithin({p.person_var}, 0.0, kMax))
    return Status::InvalidArgument("answer model: person variance must be in [0, 1e9]");
  if (!AllWithin({p.prior_log_odds, p.calibration_a, p.calibration_b}, -kMax, kMax))
    return Status::InvalidArgument("answer model: a scalar is not finite or beyond 1e9");
  if (!AllWithin({p.outlook_spread}, 0.1, 100.0))
    return Status::InvalidArgument("answer model: the outlook spread must be in [0.1, 100]");
  return Status::Ok();
}

// One class's final log-odds: mean and variance of a Gaussian.
struct ClassMoments {
  double mean = 0.0, var = 0.0;
};

double NormalCdf(double x, double mean, double var) {
  if (var <= 0.0) return x >= mean ? 1.0 : 0.0;
  return 0.5 * std::erfc(-(x - mean) / std::sqrt(2.0 * var));
}

double NormalPdf(double x, double mean, double var) {
  if (var <= 0.0) return 0.0;
  const double z = x - mean;
  return std::exp(-z * z / (2.0 * var)) / std::sqrt(2.0 * std::numbers::pi * var);
}

// The `q` quantile of the two-class mixture: Newton's method on its CDF,
// kept inside a bracket that each step narrows, with a bisection step
// whenever Newton's would leave it (or the density vanishes); stops when a
// step moves less than 1e-12 (in log-odds) or the bracket is that narrow.
double MixtureQuantile(const ClassMoments (&m)[2], double weight_mci, double q) {
  const auto cdf = [&](double x) {
    return (1.0 - weight_mci) * NormalCdf(x, m[0].mean, m[0].var) +
           weight_mci * NormalCdf(x, m[1].mean, m[1].var);
  };
  const auto pdf = [&](double x) {
    return (1.0 - weight_mci) * NormalPdf(x, m[0].mean, m[0].var) +
           weight_mci * NormalPdf(x, m[1].mean, m[1].var);
  };
  const double reach = 9.0 * std::sqrt(std::max(m[0].var, m[1].var)) + 1e-9;
  double lo = std::min(m[0].mean, m[1].mean) - reach;
  double hi = std::max(m[0].mean, m[1].mean) + reach;
  double x = (1.0 - weight_mci) * m[0].mean + weight_mci * m[1].mean;
  constexpr double kTolerance = 1e-12;
  for (int i = 0; i < 100 && hi - lo > kTolerance; ++i) {
    const double f = cdf(x) - q;
    (f < 0 ? lo : hi) = x;
    const double density = pdf(x);
    double next = density > 0 ? x - f / density : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool converged = std::abs(next - x) < kTolerance;
    x = next;
    if (converged) break;
  }
  return x;
}

}  // namespace

Result<AnswerModel> AnswerModel::Create(Parameters parameters) {
  SCREENER_RETURN_IF_ERROR(CheckSizes(parameters));
  SCREENER_RETURN_IF_ERROR(CheckValues(parameters));
  return AnswerModel(std::move(parameters));
}

double AnswerModel::Score(std::size_t question, const float* answer) const {
  const double* mean = p_.question_mean.data() + question * p_.dim;
  const double* sd = p_.question_sd.data() + question * p_.dim;
  double s = 0.0;
  for (std::size_t j = 0; j < p_.dim; ++j) s += p_.direction[j] * (answer[j] - mean[j]) / sd[j];
  return s;
}

AnswerModel::Evidence AnswerModel::Add(const Evidence& evidence, std::size_t question,
                                       double score) const {
  Evidence e = evidence;
  const double w = 1.0 / p_.noise_var[question];
  ++e.answers;
  e.precision += w;
  for (int c = 0; c < 2; ++c) {
    const double r = score - p_.class_mean[c][question];
    e.weighted_sum[c] += w * r;
    e.weighted_square[c] += w * r * r;
  }
  return e;
}

double AnswerModel::LogOdds(const Evidence& e) const {
  // log N(r | 0, D + tau2 11') per class, without the terms both share.
  const double shrink = p_.person_var / (1.0 + p_.person_var * e.precision);
  double loglik[2];
  for (int c = 0; c < 2; ++c)
    loglik[c] = -0.5 * (e.weighted_square[c] - shrink * e.weighted_sum[c] * e.weighted_sum[c]);
  return p_.prior_log_odds + loglik[1] - loglik[0];
}

double AnswerModel::Calibrated(double log_odds) const {
  return Logistic(p_.calibration_a * log_odds + p_.calibration_b);
}

double AnswerModel::ProbabilityMci(const Evidence& evidence) const {
  return Calibrated(LogOdds(evidence));
}

// The terms of ExpectedInformation that depend on the evidence alone.
struct AnswerModel::EvidenceTerms {
  double p = 0;            // calibrated P(MCI) now
  double entropy = 0;      // its binary entropy
  double denom = 0;        // 1 + tau2 * precision
  double class_weight[2];  // P(class) / sqrt(pi), the Gauss-Hermite rule's weight
};

AnswerModel::EvidenceTerms AnswerModel::TermsOf(const Evidence& e) const {
  EvidenceTerms t;
  t.p = ProbabilityMci(e);
  t.entropy = Entropy(t.p);
  t.denom = 1.0 + p_.person_var * e.precision;
  for (int c = 0; c < 2; ++c)
    t.class_weight[c] = (c == 1 ? t.p : 1.0 - t.p) / std::sqrt(std::numbers::pi);
  return t;
}

// After one more answer s to `question` the log-odds are linear in s: both
// classes' log-likelihoods have the same s^2 term (the same precision
// w - shrink w^2), so it cancels in their difference, L(s) = alpha + beta s
// (LogOdds of Add, expanded). Each class's predictive distribution of s is
// Gaussian; its Gauss-Hermite nodes s = centre + spread x_i give
// z = a L(s) + b = u + v x_i, and the binary entropy of the calibrated
// P = logistic(z) is log(1 + exp(-|z|)) + |z| exp(-|z|) / (1 + exp(-|z|)).
// Both classes' ten nodes are one array of 20 (Eigen's packet exp and log).
double AnswerModel::InformationOf(const EvidenceTerms& t, const Evidence& e,
                                  std::size_t question) const {
  const double tau2 = p_.person_var, w = 1.0 / p_.noise_var[question];
  const double spread = std::sqrt(2.0 * (p_.noise_var[question] + tau2 / t.denom));
  const double k = tau2 / (1.0 + tau2 * (e.precision + w));  // shrink after the answer
  const double quad = w - k * w * w;
  const double m[2] = {p_.class_mean[0][question], p_.class_mean[1][question]};
  const double(&a)[2] = e.weighted_square;
  const double(&b)[2] = e.weighted_sum;
  const double beta = quad * (m[1] - m[0]) + k * w * (b[1] - b[0]);
  const double alpha =
      p_.prior_log_odds -
      0.5 * (a[1] - k * b[1] * b[1] + quad * m[1] * m[1] + 2.0 * k * w * b[1] * m[1]) +
      0.5 * (a[0] - k * b[0] * b[0] + quad * m[0] * m[0] + 2.0 * k * w * b[0] * m[0]);
  constexpr Eigen::Index kNodes = std::size(kHermiteNodes);
  using Nodes = Eigen::Array<double, kNodes, 1>;
  using Lanes = Eigen::Array<double, 2 * kNodes, 1>;
  const Nodes nodes = Eigen::Map<const Nodes>(kHermiteNodes);
  const Nodes weights = Eigen::Map<const Nodes>(kHermiteWeights);
  const double v = p_.calibration_a * beta * spread;
  Lanes z, lane_weights;
  for (int c = 0; c < 2; ++c) {
    const double centre = m[c] + tau2 * b[c] / t.denom;
    const double u = p_.calibration_a * (alpha + beta * centre) + p_.calibration_b;
    z.segment<kNodes>(c * kNodes) = (u + v * nodes).abs();
    lane_weights.segment<kNodes>(c * kNodes) = t.class_weight[c] * weights;
  }
  using Floats = Eigen::Array<float, 2 * kNodes, 1>;
  const Floats zf = z.cast<float>();
  const Floats ex = (-zf).exp();
  const Floats entropy = (1.0f + ex).log() + zf * ex / (1.0f + ex);
  return t.entropy - (lane_weights * entropy.cast<double>()).sum();
}

double AnswerModel::ExpectedInformation(const Evidence& e, std::size_t question) const {
  return InformationOf(TermsOf(e), e, question);
}

void AnswerModel::ExpectedInformation(const Evidence& e, std::span<const std::size_t> questions,
                                      std::span<double> out) const {
  const EvidenceTerms t = TermsOf(e);
  for (std::size_t i = 0; i < questions.size() && i < out.size(); ++i)
    out[i] = InformationOf(t, e, questions[i]);
}

// Notation (docs/method.md, "The outlook"): d_q = mu[1][q] - mu[0][q],
// w_q = 1 / var[q]. After the future answers the log-odds are
//   L = L0' + sum_j beta_j (sign_c d_j / 2 + b + e_j)   given class c,
// with beta_q = w_q (d_q + shrink' delta'), where shrink' and delta' (the
// difference of the classes' weighted residual sums) take their expected
// values after `ahead` answers, and L0' is the current statistics'
// log-odds under them.
AnswerModel::Range AnswerModel::Outlook(const Evidence& e,
                                        const std::vector<std::size_t>& candidates, int ahead,
                                        double coverage) const {
  const double p = ProbabilityMci(e);
  if (ahead <= 0 || candidates.empty()) return {p, p};
  const double m = std::min<double>(ahead, candidates.size()), tau2 = p_.person_var,
               n = static_cast<double>(candidates.size());
  double mean_w = 0, mean_wd = 0;
  for (std::size_t q : candidates) {
    mean_w += 1.0 / p_.noise_var[q] / n;
    mean_wd += (p_.class_mean[1][q] - p_.class_mean[0][q]) / p_.noise_var[q] / n;
  }
  const double shrink = tau2 / (1.0 + tau2 * (e.precision + m * mean_w));
  const double delta = e.weighted_sum[1] - e.weighted_sum[0] - m * mean_wd;
  const double base = p_.prior_log_odds - 0.5 * (e.weighted_square[1] - e.weighted_square[0]) +
                      0.5 * shrink * delta * (e.weighted_sum[1] + e.weighted_sum[0]);
  const double post_var = tau2 / (1.0 + tau2 * e.precision);
  ClassMoments moments[2];
  for (int c = 0; c < 2; ++c) {
    const double sign = c == 1 ? 1.0 : -1.0;
    const double b = tau2 * e.weighted_sum[c] / (1.0 + tau2 * e.precision);
    // Per candidate: beta, its mean contribution x = beta * centre and its
    // noise variance beta^2 var; averaged over the candidates.
    double e_beta = 0, e_x = 0, e_x2 = 0, e_noise = 0;
    for (std::size_t q : candidates) {
      const double d = p_.class_mean[1][q] - p_.class_mean[0][q];
      const double beta = (d + shrink * delta) / p_.noise_var[q];
      const double x = beta * (sign * d / 2 + b);
      e_beta += beta / n;
      e_x += x / n;
      e_x2 += x * x / n;
      e_noise += beta * beta * p_.noise_var[q] / n;
    }
    // Which questions are drawn: m of n without replacement.
    const double fpc = n > 1 ? (n - m) / (n - 1) : 0.0;
    moments[c].mean = base + m * e_x;
    moments[c].var = (m * e_noise + m * std::max(0.0, e_x2 - e_x * e_x) * fpc +
                      post_var * (m * e_beta) * (m * e_beta)) *
                     p_.outlook_spread * p_.outlook_spread;
  }
  const double tail = (1.0 - coverage) / 2;
  return {Calibrated(MixtureQuantile(moments, p, tail)),
          Calibrated(MixtureQuantile(moments, p, 1.0 - tail))};
}

std::string AnswerModel::Serialize() const {
  binary_io::Writer w(kAnswerModelMagic);
  w.U64(p_.dim);
  w.U64(p_.num_questions);
  for (const auto* v : {&p_.question_mean, &p_.question_sd, &p_.direction, &p_.class_mean[0],
                        &p_.class_mean[1], &p_.noise_var})
    w.Array(*v);
  for (double x :
       {p_.person_var, p_.prior_log_odds, p_.calibration_a, p_.calibration_b, p_.outlook_spread})
    w.F64(x);
  return w.Take();
}

Result<AnswerModel> AnswerModel::Deserialize(std::string_view bytes) {
  binary_io::Reader r(bytes, kAnswerModelMagic);
  Parameters p;
  std::uint64_t dim = 0, nq = 0;
  if (!r.ok() || !r.U64(&dim) || !r.U64(&nq))
    return Status::Corruption("answer model: not an answer model file");
  p.dim = dim;
  p.num_questions = nq;
  for (auto* v : {&p.question_mean, &p.question_sd, &p.direction, &p.class_mean[0],
                  &p.class_mean[1], &p.noise_var})
    if (!r.Array(v)) return Status::Corruption("answer model: truncated");
  for (double* x : {&p.person_var, &p.prior_log_odds, &p.calibration_a, &p.calibration_b})
    if (!r.F64(x)) return Status::Corruption("answer model: truncated");
  // The outlook spread came later: files without it read as 1.
  if (!r.at_end() && !r.F64(&p.outlook_spread))
    return Status::Corruption("answer model: truncated");
  if (!r.at_end()) return Status::Corruption("answer model: trailing bytes");
  auto m = Create(std::move(p));
  if (!m.ok()) return Status::Corruption(m.status().message());
  return m;
}

}  // namespace screener
