// The partial-interview answer model: P(MCI) after any number of answers to
// any questions, and how much the next question is expected to tell
// (docs/method.md, "Predictions after k answers").
//
// Each answer vector v (scaled response space) to question q is first judged
// against how the training population answered that question,
// z = (v - mean_q) / sd_q, then projected on one discriminant direction,
// s = w . z. The scores of one person are modelled as
//
//   s_i = mu[c][q_i] + b + e_i,   b ~ N(0, tau2),   e_i ~ N(0, var[q_i]),
//
// for class c (0 = NL, 1 = MCI): a per-question class mean, a person effect b
// shared by all of that person's answers, and per-question noise. The person
// effect is what makes a person's answers correlated, so k answers are not
// counted as k independent pieces of evidence. The model's log-odds L (class
// prior included) are recalibrated on the training side as
// P(MCI) = 1 / (1 + exp(-(a L + b))), fitted on partial interviews of held-out
// training participants (models/trainer/answer_model_fit.h).
//
// Thread-safety: AnswerModel is immutable after construction and safe to
// share; Evidence is a value owned by one session.
#pragma once

#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

namespace screener {

class AnswerModel {
 public:
  // Everything fitted, in the scaled response space of one bundle.
  struct Parameters {
    std::size_t dim = 0;            // response dimension
    std::size_t num_questions = 0;  // catalogue size
    // num_questions x dim: the training population's mean and sd of the
    // answers to each question (shrunk towards all answers for rare ones).
    std::vector<double> question_mean, question_sd;
    std::vector<double> direction;                  // dim: the discriminant direction w on z
    std::array<std::vector<double>, 2> class_mean;  // num_questions each: mu[c][q]
    std::vector<double> noise_var;                  // num_questions: var[q] > 0
    double person_var = 0.0;                        // tau2 >= 0
    double prior_log_odds = 0.0;                    // log(P(MCI) / P(NL)) of the training side
    double calibration_a = 1.0, calibration_b = 0.0;
    // The outlook's spread: each class's sd of the final log-odds is
    // multiplied by it, fitted on held-out training paths so that the range
    // holds its coverage there (models/trainer/answer_model_fit.h); 1 in
    // files written before it existed.
    double outlook_spread = 1.0;
  };

  // Errors (kInvalidArgument): sizes that disagree, a non-finite value, a
  // non-positive sd or variance, a negative person variance, an outlook
  // spread outside [0.1, 100].
  static Result<AnswerModel> Create(Parameters parameters);

  std::size_t dim() const { return p_.dim; }
  std::size_t num_questions() const { return p_.num_questions; }
  const Parameters& parameters() const { return p_; }

  // The evidence of the answers so far (sufficient statistics per class).
  struct Evidence {
    int answers = 0;
    double precision = 0.0;                  // W = sum of 1 / var[q_i]
    double weighted_sum[2] = {0.0, 0.0};     // B_c = sum r_ci / var[q_i]
    double weighted_square[2] = {0.0, 0.0};  // A_c = sum r_ci^2 / var[q_i]
  };

  // The projected score s of `answer` (dim() floats) to `question`.
  // Precondition: question < num_questions().
  double Score(std::size_t question, const float* answer) const;
  // `evidence` with one more answer of score `score` to `question`.
  Evidence Add(const Evidence& evidence, std::size_t question, double score) const;
  // The model's log-odds of MCI before calibration (prior included).
  double LogOdds(const Evidence& evidence) const;
  // Calibrated P(MCI); the prior alone (calibrated) when there is no answer.
  double ProbabilityMci(const Evidence& evidence) const;
  // Expected reduction of the entropy (nats) of P(MCI) from one answer to
  // `question`, under the model's predictive distribution of that answer
  // (a 10-node Gauss-Hermite rule per class; the node entropies in single
  // precision, so within 1e-7 nats of the same rule in double).
  double ExpectedInformation(const Evidence& evidence, std::size_t question) const;
  // The same for each of `questions` (out[i] for questions[i]), the
  // evidence's own terms computed once: equal, bit for bit, to the calls one
  // by one. Precondition: out.size() == questions.size(), each question <
  // num_questions().
  void ExpectedInformation(const Evidence& evidence, std::span<const std::size_t> questions,
                           std::span<double> out) const;

  // The outlook: the central `coverage` range of P(MCI) after `ahead` more
  // answers to questions drawn uniformly without replacement from
  // `candidates` (all of them, each once, when ahead == candidates.size()),
  // under the model's own predictive distribution (docs/method.md, "The
  // outlook"). Given the class (weighted by the calibrated P(MCI)) the final
  // log-odds are linear in the future scores, so each class contributes one
  // Gaussian (moments over the candidates with the finite-population
  // correction, the person effect at its posterior); the range is the
  // mixture's quantiles mapped through the calibration. low == high ==
  // ProbabilityMci(evidence) when ahead <= 0 or candidates is empty; ahead
  // is capped at candidates.size(). Preconditions: distinct candidates, each
  // < num_questions(); 0 < coverage < 1.
  struct Range {
    double low = 0.0, high = 0.0;
  };
  // The coverage the product's outlooks use (server, page, evaluation).
  static constexpr double kOutlookCoverage = 0.8;
  Range Outlook(const Evidence& evidence, const std::vector<std::size_t>& candidates, int ahead,
                double coverage) const;

  // A self-describing binary form (for bundles) and its inverse
  // (kCorruption for truncated or inconsistent bytes).
  std::string Serialize() const;
  static Result<AnswerModel> Deserialize(std::string_view bytes);

 private:
  explicit AnswerModel(Parameters p) : p_(std::move(p)) {}
  double Calibrated(double log_odds) const;
  struct EvidenceTerms;  // ExpectedInformation's terms of the evidence alone
  EvidenceTerms TermsOf(const Evidence& evidence) const;
  double InformationOf(const EvidenceTerms& terms, const Evidence& evidence,
                       std::size_t question) const;
  Parameters p_;
};

}  // namespace screener
