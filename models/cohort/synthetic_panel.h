// The synthetic generator as a live respondent (issue 11, part 1, cohort
// side): an evaluation interviews synthetic participants afresh, asking any
// catalogue question at any turn, and gets the answer the generator would
// have given in an interview (the same templates, personal facts and MCI
// marker shifts, with the weights of options.yield_profile), plus each
// participant's label. Only models/tools (the evaluation's respondent) may
// use it; no learning target links screener_cohort.
//
// Draws. Every answer is a fresh draw from its own engine, seeded by
//   DeriveSeed(DeriveSeed(DeriveSeed(panel seed, participant index),
//                         Fnv1a64(question id)), turn)
// (panel seed: options.seed for FromCohort, `seed` for Fresh; participant
// index 0-based), so the answer to (participant, question, turn) does not
// depend on what was asked before: two policies that ask the same question at
// the same turn get the same answer. Each draw starts a new conversation
// state: a day factor, a picture on screen for picture questions, no memory
// of earlier answers (follow-ups such as confirmations answer from their own
// templates; nothing is retold).
//
// Thread-safety: Answer and the accessors are const and safe to call
// concurrently; a panel is cheap to copy (shared immutable state).
// Ownership: the panel borrows `catalogue`, which must outlive it.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/status.h"
#include "models/cohort/synthetic_cohort.h"

namespace screener {

struct SyntheticReply {
  std::string question_text;  // the interviewer's line (slots filled), lower-case
  std::string answer;         // the participant's answer
};

class SyntheticPanel {
 public:
  // The participants of the cohort that GenerateCohort(catalogue, options)
  // writes: same ids ("S001", ...), labels and latent traits. Runs the
  // generator once without output to reach them (about 0.5 ms of CPU per
  // participant). Errors: as GenerateCohort (kInvalidArgument for bad
  // options or an empty catalogue).
  static Result<SyntheticPanel> FromCohort(const QuestionCatalogue& catalogue,
                                           const SynthOptions& options);

  // `count` fresh participants drawn from the generator with `seed` (not
  // options.seed; options give mci_fraction and yield_profile): ids "F001",
  // ..., round(count x mci_fraction) of them MCI at seeded-shuffled indices.
  // Errors: kInvalidArgument for count < 1 or bad options.
  static Result<SyntheticPanel> Fresh(const QuestionCatalogue& catalogue,
                                      const SynthOptions& options, std::uint64_t seed, int count);

  // Participant ids in order.
  const std::vector<std::string>& ids() const;
  // The participant's label. Errors: kNotFound for an unknown id.
  Result<Label> LabelOf(std::string_view participant_id) const;

  // The interviewer's line and the participant's answer for catalogue
  // question `question_id` asked at `turn` (0-based question turn of the
  // conversation, 0 = the opening). Errors: kNotFound for an unknown
  // participant or question id; kInvalidArgument for turn < 0.
  Result<SyntheticReply> Answer(std::string_view participant_id, std::string_view question_id,
                                int turn) const;

  // The generator's diagnostic weight of each catalogue question under the
  // panel's yield profile (catalogue order): ground truth, for checking what
  // a policy learned (the evaluation's yield check), never for learning.
  std::vector<double> QuestionWeights() const;

  struct State;  // private

 private:
  explicit SyntheticPanel(std::shared_ptr<const State> state) : state_(std::move(state)) {}
  std::shared_ptr<const State> state_;
};

}  // namespace screener
