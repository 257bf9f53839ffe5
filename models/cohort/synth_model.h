// Private to the synthetic cohort generator: the compiled model for one
// catalogue (answer templates per question, the interview plan, the
// questions the flow refers to by name) and the per-question diagnostic
// weights of a yield profile.
//
// Ownership: a Model points into the catalogue and the lexicon it was built
// from; both must outlive it. Thread-safety: immutable once built.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "common/catalogue.h"
#include "common/status.h"
#include "models/cohort/synth_lexicon.h"
#include "models/cohort/synth_text.h"
#include "models/cohort/synthetic_cohort.h"

namespace screener::synth {

// Seed of the alt profile's permutation of question weights. Frozen: the alt
// profile is documented in docs/synthetic-cohort.md and must not be retuned.
inline constexpr std::uint64_t kAltYieldSeed = 20190805;

struct Intent {
  const IntentSource* src = nullptr;
  double weight = 0;      // diagnostic weight, default profile (src->weight)
  double alt_weight = 0;  // diagnostic weight, alt profile (AltWeights)
  std::vector<Template> main;
  std::vector<Template> own_more;
  std::vector<const Template*> more;  // own + borrowed
  bool follows_previous = false;      // elaborates the previous topic when it has no own pool
  bool sets_topic = true;             // a topical question (not a follow-up or greeting)
  int topic = 0;                      // category of the key, for story repetition
};

enum Block : int {
  kTechBlock,
  kActivityBlock,
  kPictureBlock,
  kOccupationBlock,
  kHobbiesBlock,
  kFamilyBlock,
  kTravelBlock,
  kEntertainmentBlock,
  kSocialBlock,
  kLivingBlock,
  kPetsBlock,
  kBlockCount,
};

struct PlanItem {
  std::size_t question;
  double p;
  int needs_item = -1;  // index of an item in the same block that must have been asked
};

inline constexpr std::size_t kNone = std::string::npos;

// Questions the interview flow refers to by id (kNone when absent).
struct NamedQuestions {
  std::size_t went_to_place = kNone, still_do = kNone, had_good_time = kNone, is_that_right = kNone,
              say_again = kNone, elaborate = kNone, what_makes = kNone, why_do = kNone,
              what_mean = kNone, pet_name = kNone, how_long_pet = kNone, how_many_fit = kNone;
};

// (clang's implicit copy of the array members below names its loop variable
// __i0, which bugprone-reserved-identifier reports; not this code's name.)
// NOLINTNEXTLINE(bugprone-reserved-identifier)
struct Model {
  const QuestionCatalogue* cat = nullptr;
  const Lexicon* lex = nullptr;
  std::vector<Intent> intents;
  std::vector<std::size_t> intent_of_question;
  std::vector<Template> drift, forget, empty_units, tags, forget_tags;
  std::vector<PlanItem> blocks[kBlockCount];
  std::size_t follow_up[kBlockCount];                     // unspecified entry, or kNone
  std::vector<std::pair<std::size_t, double>> greetings;  // first turn
  std::vector<std::size_t> second_greetings;
  std::vector<std::size_t> confirmations, clarifications;
  std::size_t goodbye = 0;
  std::size_t scheduling = kNone, health = kNone, general = kNone;
  NamedQuestions q;
  // Slot lexicon by name.
  std::unordered_map<std::string, const std::vector<std::string>*> slot_values;

  const Intent& IntentOf(std::size_t question) const {
    return intents[intent_of_question[question]];
  }
  double Weight(const Intent& in, YieldProfile profile) const {
    return profile == YieldProfile::kAlt ? in.alt_weight : in.weight;
  }
};

// Compiles the embedded lexicon against `cat`, with the weights of both
// yield profiles. Errors: kInvalidArgument when the catalogue has no greetings entry;
// kInternal when the embedded lexicon is broken (a bug).
Result<Model> BuildModel(const QuestionCatalogue& cat);

// The alt profile's weight for each intent (same order as `intents`): the
// default weights of the question intents other than greetings and goodbye,
// permuted across categories (docs/synthetic-cohort.md, "Yield profiles");
// other intents keep theirs.
std::vector<double> AltWeights(const std::vector<Intent>& intents);

}  // namespace screener::synth
