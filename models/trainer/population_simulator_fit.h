// Fitting the bundle's population-level respondent for simulated sessions
// (models/agent/population_simulator.h) on every participant of an encoded
// corpus: per class and question, the mean scaled answer, shrunk towards the
// class's mean over all questions by `question_prior` pseudo-answers; per
// participant, the mean deviation of their answers from their class's
// question means, shrunk towards 0 by `person_prior` pseudo-answers.
// Closed form, no randomness: the same corpus gives the same bytes.
//
// Thread-safety: a pure function of its arguments.
#pragma once

#include <cstddef>

#include "common/status.h"
#include "models/agent/population_simulator.h"
#include "models/learn/response_space.h"

namespace screener {

struct PopulationSimulatorOptions {
  double question_prior = 5.0;  // pseudo-answers towards the class's overall mean
  double person_prior = 5.0;    // pseudo-answers towards no offset
};

// How well the model reproduces answers it was fitted on (training data, not
// a test figure): mean squared error per dimension over every answer, and
// the same error of the training population's overall mean (its baseline).
struct PopulationSimulatorFit {
  double train_mse = 0.0;
  double baseline_mse = 0.0;
};

// Errors: kInvalidArgument when the corpus has no answered turn, or a
// question index >= num_questions.
Result<PopulationSimulator> FitPopulationSimulator(const EncodedCorpus& corpus,
                                                   std::size_t num_questions,
                                                   const PopulationSimulatorOptions& options = {},
                                                   PopulationSimulatorFit* fit = nullptr);

}  // namespace screener
