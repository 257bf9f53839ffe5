// The embedded synthetic cohort: a documented, seedable generator of
// interview transcripts of older adults with MCI or normal ageing (NL).
//
// The generative model is documented in docs/synthetic-cohort.md. Output is
// a corpus directory (transcripts.jsonl, labels.csv) plus truth.json, the
// generation parameters and per-participant latent traits. truth.json is for
// auditing the generator only: no learning code may read it.
//
// Determinism: the same options (seed included) and generator version give
// byte-identical files. All randomness comes from one seeded engine with
// distributions implemented here (not std:: distributions, whose output is
// implementation-defined).
//
// Thread-safety: GenerateCohort is a pure function of its arguments.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "screener/common/catalogue.h"
#include "screener/common/corpus.h"
#include "screener/common/status.h"

namespace screener {

// Version of the generative model; bump on any change to its output.
inline constexpr int kSyntheticCohortVersion = 1;

struct SynthOptions {
  // Seed of the single random engine. Default: the product's default seed.
  std::uint64_t seed = 20190804;
  // Number of participants. Default 41, as in the clinical trial behind the method.
  int participants = 41;
  // Fraction with MCI (rounded to the nearest count). Default 14/41.
  double mci_fraction = 14.0 / 41.0;
  // Write question_id on interviewer lines (default off: import must map them).
  bool with_question_ids = false;
};

// Summary of what was generated (for the CLI and scripts/serve).
struct SynthSummary {
  int participants = 0;
  int mci = 0;
  int nl = 0;
  int conversations = 0;
  std::int64_t question_turns = 0;  // interviewer-participant exchanges
  int min_turns_per_conversation = 0;
  int max_turns_per_conversation = 0;
};

// Streams the cohort: calls `on_line` for every transcript line in order.
// Fills *labels and *truth_json (truth.json contents). Errors:
// kInvalidArgument for participants < 1 or mci_fraction outside [0, 1].
Result<SynthSummary> GenerateCohort(const QuestionCatalogue& catalogue, const SynthOptions& options,
                                    const std::function<void(const TranscriptLine&)>& on_line,
                                    std::map<std::string, Label>* labels, std::string* truth_json);

// Generates and writes `dir`/transcripts.jsonl, labels.csv and truth.json,
// each atomically (creating `dir` if needed).
Result<SynthSummary> WriteSyntheticCohort(const QuestionCatalogue& catalogue,
                                          const SynthOptions& options, const std::string& dir);

}  // namespace screener
