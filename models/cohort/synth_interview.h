// Private to the synthetic cohort generator: one question-and-answer
// exchange. The interviewer's surface form of a catalogue question (slots
// filled from the participant and the conversation) and the participant's
// answer (templates, personal facts and the MCI marker shifts), as documented
// in docs/synthetic-cohort.md ("Interviewer surface forms", "Answers", "How
// the MCI markers are shifted").
//
// Ownership: an Interview borrows the model and the engine; a Conversation
// points into the lexicon and the participant. Thread-safety: none; one
// Interview per engine.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "models/cohort/synth_model.h"
#include "models/cohort/synth_participant.h"
#include "models/cohort/synth_rng.h"

namespace screener::synth {

// What a conversation remembers between exchanges.
struct Conversation {
  double day_factor = 1.0;
  const Picture* picture = nullptr;
  std::vector<std::uint8_t> unit_used;
  std::string pic_year, pic_year2, pic_decade, pic_count;
  std::string_view pic_place, pic_people;
  const PictureObject* asked_object = nullptr;
  bool pic_prebirth = false;
  std::string social_topic, new_tech, tech_problem;
  std::string asked_place;
  bool asked_place_been = false;
  const Member* asked_member = nullptr;
  Member generic_member;
  std::string asked_activity, asked_hobby, asked_show;
  std::string last_place, last_travel, last_activity, last_hobby, last_show;
  struct Said {
    int topic;
    std::int64_t answer;  // index of the answer it was said in
    std::string text;
  };
  std::vector<Said> memory;  // clauses said so far (ring of 24)
  std::int64_t answers = 0;
  std::size_t memory_next = 0;
  const Intent* prev_topical = nullptr;
  std::string prev_first_clause;
  std::vector<std::string_view> pictures;
};

// Day factor of a new conversation: Normal(1, 0.15) clamped to [0.5, 1.5].
double DrawDayFactor(Rng* rng);

// Puts a new picture on screen (one the participant has not seen, if any).
void ShowPicture(Rng* rng, const Lexicon& lex, Participant* p, Conversation* c);

class Interview {
 public:
  // Answers use the diagnostic weights of `profile`.
  Interview(const Model& model, Rng* rng, YieldProfile profile)
      : model_(model), lex_(*model.lex), rng_(*rng), profile_(profile) {}

  // The interviewer's line for question `q` (lower-case, slots filled); sets
  // the slot context of *c that the answer refers to.
  std::string Question(std::size_t q, Participant* p, Conversation* c, bool after_topical);
  // The participant's answer to `q`; updates the memory of *c.
  std::string Answer(std::size_t q, Participant* p, Conversation* c);

 private:
  std::string FillSlot(const std::string& slot, Participant* p, Conversation* c);
  std::string SlotLexicon(const std::string& slot);
  std::string FillActivity(Participant* p, Conversation* c);
  std::string FillHobby(Participant* p, Conversation* c);
  std::string FillShow(Participant* p, Conversation* c);
  std::string FillPlace(Participant* p, Conversation* c);
  std::string FillFamilyMember(Participant* p, Conversation* c);
  std::string_view BaseText(const screener::Question& question);
  void SpokenVariation(const screener::Question& question, bool after_topical, std::string* text);
  const Template* PickTemplate(const std::vector<Template>& pool, const FactMask& mask);
  const Template* PickTemplate(const std::vector<const Template*>& pool, const FactMask& mask,
                               const std::vector<const Template*>& used);
  bool RepeatStory(int topic, const Conversation* c, Writer* w);

  friend class AnswerBuilder;
  const Model& model_;
  const Lexicon& lex_;
  Rng& rng_;
  YieldProfile profile_;
  std::size_t current_question_ = kNone;
  std::vector<std::size_t> scratch_;
};

}  // namespace screener::synth
