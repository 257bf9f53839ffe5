// The embedded synthetic cohort: a documented, seedable generator of
// interview transcripts of older adults with MCI or normal ageing (NL).
//
// The generative model is documented in docs/synthetic-cohort.md. Output is
// a corpus directory (transcripts.jsonl, labels.csv) plus truth.json, the
// generation parameters and per-participant latent traits. truth.json is for
// auditing the generator only: no learning code may read it.
//
// Shape (defaults mirror the clinical trial): participants "S001", "S002", ...
// (zero-padded to at least 3 digits), 2-4 conversations each ("S001-C1", mean
// 2.8), 30-45 question turns per conversation with a long tail past 100. Each
// conversation opens with a greetings entry and closes with the goodbye entry;
// lines alternate interviewer / participant and `turn` is the 1-based line
// index within the conversation.
//
// Determinism: the same options (seed included), catalogue and generator
// version give byte-identical files. All randomness comes from one seeded
// engine (xoshiro256**) with distributions implemented here (not std::
// distributions, whose output is implementation-defined); see
// docs/synthetic-cohort.md, "Determinism", for the libm caveat.
//
// Thread-safety: GenerateCohort is a pure function of its arguments (apart
// from calling `on_line`); concurrent calls are safe.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"

namespace screener {

// Version of the generative model; bump on any change to its output.
inline constexpr int kSyntheticCohortVersion = 1;

// Which questions carry the MCI signal (docs/synthetic-cohort.md, "Yield
// profiles"). kDefault: the per-question weights of the lexicon. kAlt: the
// same weights permuted across questions of different categories (frozen
// seed synth::kAltYieldSeed), so that low-yield questions become high-yield
// and vice versa; participants, labels and the interviews' course are those
// of kDefault for the same seed, only the MCI participants' answers differ.
enum class YieldProfile { kDefault, kAlt };

// "default" / "alt".
std::string_view YieldProfileName(YieldProfile profile);
// Inverse of YieldProfileName; nullopt for any other name.
std::optional<YieldProfile> ParseYieldProfile(std::string_view name);

struct SynthOptions {
  // Seed of the single random engine. Default: the product's default seed.
  std::uint64_t seed = 20190804;
  // Number of participants. Default 41, as in the clinical trial behind the method.
  int participants = 41;
  // Fraction with MCI: round(participants * mci_fraction) participants, half
  // away from zero, assigned to seeded-shuffled participant indices. Default
  // 14/41 (14 of 41).
  double mci_fraction = 14.0 / 41.0;
  // Write question_id on interviewer lines (default off: import must map them).
  bool with_question_ids = false;
  // Per-question diagnostic weights (default kDefault, the output of
  // generator version 1 unchanged). Recorded in truth.json as
  // options.yield_profile when not kDefault (absent means default, so default
  // output stays byte-identical to what it was before profiles existed).
  YieldProfile yield_profile = YieldProfile::kDefault;
};

// Summary of what was generated (for the CLI and scripts/serve).
struct SynthSummary {
  YieldProfile yield_profile = YieldProfile::kDefault;
  int participants = 0;
  int mci = 0;
  int nl = 0;
  int conversations = 0;
  std::int64_t question_turns = 0;     // interviewer-participant exchanges
  int min_turns_per_conversation = 0;  // question turns, greeting and goodbye included
  int max_turns_per_conversation = 0;
  std::int64_t lines = 0;              // transcript lines (2 per question turn)
  std::int64_t participant_words = 0;  // words in participant lines
};

// Checks `options` as GenerateCohort does. Errors: kInvalidArgument for
// participants < 1 or mci_fraction outside [0, 1] (NaN included).
Status ValidateSynthOptions(const SynthOptions& options);

// Id of the index-th (0-based) participant of a cohort of `participants`:
// "S" and index + 1 zero-padded to max(3, digits of participants).
std::string SyntheticParticipantId(int index, int participants);

// Streams the cohort: calls `on_line` (may be empty) for every transcript line
// in order; lines are not kept, so memory does not grow with the transcript.
// Fills *labels and *truth_json (truth.json contents, pretty-printed with a
// fixed key order) when they are non-null; truth.json is held in memory
// (about 2.4 kB per participant). Errors: kInvalidArgument for participants < 1
// or mci_fraction outside [0, 1] (NaN included) or an empty catalogue;
// kInternal if a built-in answer template fails to compile (a bug).
Result<SynthSummary> GenerateCohort(const QuestionCatalogue& catalogue, const SynthOptions& options,
                                    const std::function<void(const TranscriptLine&)>& on_line,
                                    std::map<std::string, Label>* labels, std::string* truth_json);

// The generation options recorded in a truth.json text (its "options"),
// for the evaluation's live respondent only. Errors: kInvalidArgument for
// text that is not a truth.json of generator version kSyntheticCohortVersion
// (the message names the field), or options that do not validate.
Result<SynthOptions> SynthOptionsFromTruth(std::string_view truth_json);

// Generates and writes `dir`/transcripts.jsonl (FormatTranscriptLine + '\n',
// streamed to a temporary file that is fsync'ed and renamed), labels.csv
// (FormatLabels) and truth.json, each atomically, creating `dir` and its
// parents if needed. Options are validated before anything is created.
// Errors: as GenerateCohort, plus kIOError from the file system.
Result<SynthSummary> WriteSyntheticCohort(const QuestionCatalogue& catalogue,
                                          const SynthOptions& options, const std::string& dir);

}  // namespace screener
