// The live protocol's respondent (issue 11, part 1): the synthetic cohort
// generator answers any catalogue question afresh for a split's held-out
// participants and for fresh participants drawn with a seed disjoint from
// the corpus's (models/cohort/synthetic_panel.h). It lives in screener-lab,
// the one place allowed to read the generator: the evaluation
// (models/eval) only sees the Respondent interface.
//
// Thread-safety: the factory and the respondents it makes are const and safe
// to use from the evaluation's workers. Ownership: the catalogue must
// outlive them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/eval/respondent.h"

namespace screener {

struct LiveRespondentOptions {
  int fresh_per_split = 300;  // fresh participants per split
  // Seed of the fresh participants: split s draws with DeriveSeed(fresh_seed, s).
  std::uint64_t fresh_seed = 777;
};

struct LiveRespondent {
  RespondentFactory factory;
  std::string description;  // for the results document
  std::string yield_profile;
  std::vector<double> question_weights;  // the generator's, catalogue order (yield check only)
};

// The truth.json of a synthetic corpus: `truth` when given, else
// `corpus_dir`/truth.json when it exists, else "" (not a synthetic corpus).
std::string GeneratorTruthPath(const std::string& corpus_dir, const std::string& truth);

// The generator of `truth_path` (a truth.json) as a respondent. Errors:
// kNotFound without truth.json; kInvalidArgument for a truth.json this
// generator did not write (SynthOptionsFromTruth), a fresh seed equal to the
// corpus's, fewer than 0 fresh people.
Result<LiveRespondent> MakeLiveRespondent(const std::string& truth_path,
                                          const QuestionCatalogue& catalogue,
                                          const LiveRespondentOptions& options);

// Spearman's rank correlation (average ranks for ties); 0 when either
// side is constant or the sizes differ.
double SpearmanCorrelation(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace screener
