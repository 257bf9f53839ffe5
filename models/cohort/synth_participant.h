// Private to the synthetic cohort generator: a participant's latent traits
// and personal facts, drawn from the one engine in a fixed order (see
// docs/synthetic-cohort.md, "Participants: latent traits").
//
// Ownership: a Participant points into the Lexicon it was drawn from (which
// must outlive it). Thread-safety: values; one engine per thread.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "common/corpus.h"
#include "models/cohort/synth_lexicon.h"
#include "models/cohort/synth_rng.h"
#include "models/cohort/synth_text.h"

namespace screener::synth {

inline constexpr int kReferenceYear = 2016;  // the interviews take place in 2016

struct Member {
  std::string name;
  std::string rel;    // "my daughter"
  std::string asked;  // "your daughter"
  bool female = false;
  std::string town;
};

struct Participant {
  std::string id;
  Label label = Label::kNL;
  double severity = 0.0;
  int age = 0, birth_year = 0;
  bool female = false;
  // Speech traits.
  double verbosity = 1, filler = 0, um_share = 0.5, pause = 0, indefinite = 0, pronoun = 0,
         vague = 0, repetition = 0, self_correction = 0, syn_alpha = 1;
  // Facts.
  const Occupation* occupation = nullptr;
  std::string_view workplace, first_job, wage;
  int start_age = 0, start_year = 0, years_worked = 0, retire_year = 0, grad_year = 0;
  std::string spouse;
  bool spouse_female = false, widowed = false;
  int met_year = 0, met_age = 0, married_year = 0, death_year = 0;
  std::string_view met_where;
  std::vector<Member> children, grandchildren, siblings;
  int num_grandchildren = 0, num_siblings = 0;
  std::string_view hometown, town;
  int moved_year = 0;
  std::vector<std::string> places, stores, activities, foods;
  std::vector<int> trip_years;  // one per travel place
  std::vector<const Hobby*> hobbies;
  std::vector<const Show*> shows;
  std::vector<std::string> friends;
  std::vector<bool> friend_female;
  bool has_pet = false, pet_female = false;
  std::string_view pet, pet_name;
  int pet_years = 0, hobby_years = 0;
  std::string_view movie, book, music;
  // Precomputed words.
  std::string w_start_age, w_start_year, w_years_worked, w_retire_year, w_years_retired,
      w_grad_year, w_met_year, w_met_age, w_married_year, w_years_married, w_death_year,
      w_num_children, w_num_grandchildren, w_num_siblings, w_years_here, w_moved_year,
      w_hobby_years, w_pet_years, w_age, w_children;
  FactMask available;
  std::vector<std::string_view> pictures_seen;
};

// Draws every trait and fact of *p (whose id and label are set) from `rng`.
void MakeParticipant(Rng* rng, const Lexicon& lex, Participant* p);

// truth.json's record of a participant, without "conversations".
nlohmann::ordered_json ParticipantTruth(const Participant& p);

double Clamp(double x, double lo, double hi);
double Round4(double x);  // rounded to 4 decimals, for truth.json

}  // namespace screener::synth
