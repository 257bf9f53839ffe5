// Private to the synthetic cohort generator: the cohort's participants as
// drawn, for the live respondent (synthetic_panel.h). Implemented in
// synthetic_cohort.cpp, beside the generator it runs.
#pragma once

#include <vector>

#include "models/cohort/synth_model.h"
#include "models/cohort/synth_participant.h"
#include "models/cohort/synthetic_cohort.h"

namespace screener::synth {

// The participants of the cohort GenerateCohort writes for `options`, in
// order, each as drawn before its first conversation. Runs the whole
// generator without output. Precondition: ValidateSynthOptions(options).ok().
std::vector<Participant> CohortParticipants(const Model& model, const SynthOptions& options);

}  // namespace screener::synth
