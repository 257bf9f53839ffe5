// A hand-built answer model for tests: one response dimension, and only
// question `signal` carries the label (class means -difference / +difference),
// every other question is noise.
#pragma once

#include <cmath>
#include <cstddef>

#include "models/agent/answer_model.h"

namespace screener::testing {

inline AnswerModel::Parameters OneSignalParameters(std::size_t questions, std::size_t signal,
                                                   double difference, double person_var) {
  AnswerModel::Parameters p;
  p.dim = 1;
  p.num_questions = questions;
  p.question_mean.assign(questions, 0.0);
  p.question_sd.assign(questions, 1.0);
  p.direction = {1.0};
  p.class_mean[0].assign(questions, 0.0);
  p.class_mean[1].assign(questions, 0.0);
  p.class_mean[0][signal] = -difference;
  p.class_mean[1][signal] = difference;
  p.noise_var.assign(questions, 1.0);
  p.person_var = person_var;
  p.prior_log_odds = 0.0;
  return p;
}

}  // namespace screener::testing
