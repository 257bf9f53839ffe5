// Fitting the partial-interview answer model (models/agent/answer_model.h) on
// the training participants of an encoded corpus, with its calibration fitted
// on partial interviews of training participants held out of the fit
// (grouped K-fold inside the training side: no test participant is read).
//
// Stages (FitAnswerModel):
//   1. question statistics: each question's mean and sd of the answers,
//      shrunk towards all answers by `question_prior` pseudo-answers;
//   2. direction: a discriminant on the question-normalised answers, each
//      labelled with its participant's label: "lda" (default; the shrinkage
//      linear discriminant, closed form, 10% shrinkage towards the mean
//      variance) or a linear classifier kind such as lr_l1 (cross-validated,
//      several hundred times slower on a 41-person cohort); its weights,
//      scaled so that the scores of all training answers have sd 1;
//   3. score model: class means per question (shrunk towards the class mean
//      by `class_prior` pseudo-answers), per-question noise (shrunk the same
//      way), person variance by the method of moments;
//   4. calibration: the same fit on K-1 (stratified) folds, log-odds of random partial
//      interviews (k answers, k in calibration_k) of the held-out fold, and
//      Platt scaling of those log-odds;
//   5. the outlook's spread: on the same folds' held-out paths (random orders
//      of a held-out participant's answers, each question once), the outlook after k = 1, 2, 3,
//      5, 8, 12, 20 answers over the questions the path asks next, against
//      the path's final P(MCI); the smallest spread in 0.7, 0.8, ..., 3.0
//      whose ranges hold the outlook's 80% (docs/method.md, "The outlook").
//
// Thread-safety: a pure function of its arguments.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "models/agent/answer_model.h"
#include "models/learn/classifier.h"
#include "models/learn/response_space.h"

namespace screener {

struct AnswerModelOptions {
  double question_prior = 10.0;  // pseudo-answers shrinking each question's mean and sd
  double class_prior = 10.0;     // pseudo-answers shrinking each question's class means and noise
  int calibration_folds = 5;     // grouped folds of the training participants
  // Interview lengths and draws per held-out participant for the calibration.
  std::vector<int> calibration_k = {1, 2, 3, 4, 5, 6, 8, 10, 12, 15, 20, 25, 30, 35};
  int calibration_draws = 6;
  // Held-out interview paths for choosing the stop rule: random orders of a
  // held-out participant's answers, up to path_length answers each.
  int path_draws = 4;
  int path_length = 36;
  std::string direction_classifier = "lda";  // "lda" or a linear kind (docs/classifiers.md)
  // A linear kind's options (default: the classifier's: 17 C values, 5 inner
  // folds); its cross-validation is then most of the fit's time.
  LinearClassifierOptions direction_options;
};

// One held-out partial interview of the calibration stage.
struct PartialInterview {
  std::size_t participant = 0;  // index into the corpus
  int answers = 0;              // k
  double log_odds = 0.0;        // the fold model's uncalibrated log-odds
  double p_mci = 0.5;           // after the final calibration
  int label = 0;
};

// One held-out interview in a random order: the calibrated P(MCI) after
// 0, 1, ..., n answers (p_mci[0] is the prior).
struct HeldOutPath {
  std::size_t participant = 0;  // index into the corpus
  int label = 0;
  std::vector<double> p_mci;
};

struct AnswerModelFitReport {
  std::vector<PartialInterview> held_out;  // the calibration's interviews
  std::vector<HeldOutPath> paths;          // for the stop rule (stop_rule_fit.h)
  // Stage 5: the share of held-out paths' final P(MCI) within the outlook at
  // the chosen spread (AnswerModel::Parameters::outlook_spread).
  double outlook_coverage = 0;
};

// The options of a pipeline profile (models/trainer/agent_pipeline.h):
// "default" and "paper" are AnswerModelOptions{}; "quick" calibrates on 3
// folds (and, for a linear direction kind, searches 3 C values with 2 inner
// folds). kInvalidArgument otherwise.
Result<AnswerModelOptions> AnswerModelProfile(std::string_view name);
// The options as a JSON object (the bundle manifest's "answer_model"):
// {"direction_classifier", "c_grid" ([] = the classifier's default grid),
//  "inner_folds", "calibration_folds", "calibration_draws", "path_draws",
//  "path_length"}.
std::string AnswerModelOptionsJson(const AnswerModelOptions& options);

// Fits on `train` (indices into corpus.participants; both labels present).
// Errors (kInvalidArgument): fewer than 2 participants per label, options out
// of range, a classifier that is not linear; a classifier failure otherwise.
Result<AnswerModel> FitAnswerModel(const EncodedCorpus& corpus,
                                   const std::vector<std::size_t>& train, std::size_t num_questions,
                                   const AnswerModelOptions& options, std::uint64_t seed,
                                   AnswerModelFitReport* report = nullptr);

// `count` score models refitted on bootstrap resamples of `train` (by
// participant, stratified by label), each with `model`'s question statistics
// and direction and its own class means, noise and person variance: the
// spread of what the training side can say about each question's yield.
// The agent's virtual participants are drawn from them
// (models/trainer/evidence_agent.h). Errors: as FitAnswerModel's options
// check; kInvalidArgument for count < 1.
Result<std::vector<AnswerModel::Parameters>> BootstrapScoreModels(
    const EncodedCorpus& corpus, const std::vector<std::size_t>& train, const AnswerModel& model,
    const AnswerModelOptions& options, int count, std::uint64_t seed);

}  // namespace screener
