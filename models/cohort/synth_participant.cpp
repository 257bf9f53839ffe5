#include "models/cohort/synth_participant.h"

#include <algorithm>
#include <cmath>

namespace screener::synth {
namespace {

namespace sf = synth;  // fact ids

// Per-participant base rates (same distribution for NL and MCI): median, and
// sigma of the log-normal spread between speakers. Documented in
// docs/synthetic-cohort.md; change both together and bump kSyntheticCohortVersion.
struct TraitPrior {
  double median;
  double sigma;
};
constexpr TraitPrior kVerbosity = {1.0, 0.40};
constexpr TraitPrior kFiller = {0.035, 0.45};
constexpr TraitPrior kPause = {0.03, 0.50};
constexpr TraitPrior kIndefinite = {0.08, 0.40};
constexpr TraitPrior kPronoun = {0.15, 0.40};
constexpr TraitPrior kVague = {0.10, 0.40};
constexpr TraitPrior kRepetition = {0.035, 0.50};
constexpr TraitPrior kSelfCorrection = {0.02, 0.50};
constexpr TraitPrior kSynAlpha = {1.6, 0.30};
constexpr double kUmShareMean = 0.50, kUmShareSd = 0.15;
constexpr double kUmShareShift = 0.25;  // um/(um+uh) lowered by this x severity

// MCI severity: Normal(0.55, 0.20) clamped to [0.15, 1.0]; NL: 0.
constexpr double kSeverityMean = 0.55, kSeveritySd = 0.20;

double Draw(Rng* rng, TraitPrior prior) {
  return rng->LogNormal(std::log(prior.median), prior.sigma);
}

template <typename T>
std::vector<T> PickDistinct(Rng* rng, const std::vector<T>& pool, std::size_t n) {
  std::vector<std::size_t> idx(pool.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  rng->Shuffle(&idx);
  std::vector<T> out;
  for (std::size_t i = 0; i < n && i < idx.size(); ++i) out.push_back(pool[idx[i]]);
  return out;
}

template <typename T>
std::vector<const T*> PickDistinctOf(Rng* rng, const std::vector<T>& pool, std::size_t n) {
  std::vector<const T*> all;
  all.reserve(pool.size());
  for (const auto& x : pool) all.push_back(&x);
  return PickDistinct(rng, all, n);
}

std::string_view PickName(Rng* rng, bool female, const std::vector<std::string>& f,
                          const std::vector<std::string>& m,
                          const std::vector<std::string>& avoid) {
  const auto& pool = female ? f : m;
  for (int attempt = 0; attempt < 8; ++attempt) {
    std::string_view n = rng->Pick(pool);
    if (std::find(avoid.begin(), avoid.end(), n) == avoid.end()) return n;
  }
  return rng->Pick(pool);
}

std::string JoinNames(const std::vector<Member>& people) {
  std::string out;
  for (std::size_t i = 0; i < people.size(); ++i) {
    if (i > 0) out += (i + 1 == people.size()) ? " and " : ", ";
    out += people[i].name;
  }
  return out;
}

// Where a kind of relative comes from: name pools, towns, kin nouns.
struct Kin {
  const std::vector<std::string>& female_names;
  const std::vector<std::string>& male_names;
  const std::vector<std::string>& towns;
  std::string_view female_noun, male_noun;  // "daughter", "son"
};

// One relative; its name avoids *used and joins it.
Member DrawMember(Rng* rng, const Kin& kin, std::vector<std::string>* used) {
  Member m;
  m.female = rng->Bernoulli(0.5);
  m.name = std::string(PickName(rng, m.female, kin.female_names, kin.male_names, *used));
  used->push_back(m.name);
  const std::string_view noun = m.female ? kin.female_noun : kin.male_noun;
  m.rel = "my " + std::string(noun);
  m.asked = "your " + std::string(noun);
  m.town = std::string(rng->Pick(kin.towns));
  return m;
}

void DrawSpeech(Rng* rng, Participant* p) {
  p->severity =
      p->label == Label::kMCI ? Clamp(rng->Normal(kSeverityMean, kSeveritySd), 0.15, 1.0) : 0.0;
  p->age = static_cast<int>(std::lround(rng->ClampedNormal(79.0, 6.0, 66.0, 97.0)));
  p->birth_year = kReferenceYear - p->age;
  p->female = rng->Bernoulli(0.65);
  p->verbosity = Draw(rng, kVerbosity);
  p->filler = Draw(rng, kFiller);
  p->um_share =
      Clamp(rng->Normal(kUmShareMean, kUmShareSd) - kUmShareShift * p->severity, 0.05, 0.95);
  p->pause = Draw(rng, kPause);
  p->indefinite = Draw(rng, kIndefinite);
  p->pronoun = Draw(rng, kPronoun);
  p->vague = Draw(rng, kVague);
  p->repetition = Draw(rng, kRepetition);
  p->self_correction = Draw(rng, kSelfCorrection);
  p->syn_alpha = Draw(rng, kSynAlpha);
}

void DrawWork(Rng* rng, const Lexicon& lex, Participant* p) {
  const auto& occs = lex.occupations;
  if (!p->female && rng->Bernoulli(0.7)) {
    // Avoid homemaker for most men of this generation; otherwise uniform.
    do {
      p->occupation = &rng->Pick(occs);
    } while (p->occupation->lexicon == "being a homemaker");
  } else {
    p->occupation = &rng->Pick(occs);
  }
  p->workplace = rng->Pick(p->occupation->workplaces);
  p->first_job = rng->Pick(lex.words.first_jobs);
  p->wage = rng->Pick(lex.words.wages);
  p->start_age = rng->Int(14, 22);
  p->start_year = p->birth_year + p->start_age;
  p->years_worked = rng->Int(15, 45);
  int retire_age = std::min({p->start_age + p->years_worked, 70, p->age - 2});
  if (retire_age < p->start_age + 5) retire_age = p->start_age + 5;
  p->years_worked = retire_age - p->start_age;
  p->retire_year = p->birth_year + retire_age;
  p->grad_year = p->birth_year + 18;
}

void DrawSpouse(Rng* rng, const Lexicon& lex, Participant* p) {
  p->spouse_female = !p->female;
  p->spouse =
      std::string(rng->Pick(p->spouse_female ? lex.words.female_names : lex.words.male_names));
  p->widowed = rng->Bernoulli(0.40);
  p->met_age = rng->Int(16, 28);
  p->met_year = p->birth_year + p->met_age;
  p->married_year = p->met_year + rng->Int(0, 3);
  p->met_where = rng->Pick(lex.words.met_wheres);
  if (p->widowed) p->death_year = rng->Int(std::min(p->married_year + 20, 2014), 2014);
}

// Children (0 or 2-6), grandchildren (0 or 2-12, up to four named), siblings
// (0 or 2-7, two named); the friends' names avoid all of them (*used).
void DrawFamily(Rng* rng, const Lexicon& lex, Participant* p, std::vector<std::string>* used) {
  const WordLists& w = lex.words;
  static constexpr double kChildWeights[] = {0.08, 0.30, 0.30, 0.20, 0.08, 0.04};
  static constexpr int kChildCounts[] = {0, 2, 3, 4, 5, 6};
  const int nchildren = kChildCounts[rng->Categorical(kChildWeights)];
  const Kin child{w.child_female_names, w.child_male_names, w.child_towns, "daughter", "son"};
  for (int i = 0; i < nchildren; ++i) p->children.push_back(DrawMember(rng, child, used));
  if (nchildren > 0 && rng->Bernoulli(0.85)) {
    p->num_grandchildren = rng->Int(2, 12);
    const Kin grandchild{w.grandchild_female_names, w.grandchild_male_names, w.child_towns,
                         "granddaughter", "grandson"};
    for (int i = 0; i < std::min(p->num_grandchildren, 4); ++i)
      p->grandchildren.push_back(DrawMember(rng, grandchild, used));
  }
  if (rng->Bernoulli(0.85)) {
    p->num_siblings = rng->Int(2, 7);
    const Kin sibling{w.female_names, w.male_names, w.hometowns, "sister", "brother"};
    for (int i = 0; i < std::min(p->num_siblings, 2); ++i)
      p->siblings.push_back(DrawMember(rng, sibling, used));
  }
}

void DrawPlaces(Rng* rng, const Lexicon& lex, Participant* p) {
  p->hometown = rng->Pick(lex.words.hometowns);
  p->town = rng->Pick(lex.words.towns);
  p->moved_year = rng->Int(std::min(p->birth_year + 25, 2012), 2012);
  p->places = PickDistinct(rng, lex.words.travel_places, 3 + rng->Index(2));
  for (std::size_t i = 0; i < p->places.size(); ++i)
    p->trip_years.push_back(rng->Int(std::min(std::max(p->birth_year + 25, 1960), 2014), 2014));
  p->stores = PickDistinct(rng, lex.words.stores, 4);
  p->activities = PickDistinct(rng, lex.words.activities, 2 + rng->Index(2));
  p->foods = PickDistinct(rng, lex.words.foods, 4);
}

void DrawInterests(Rng* rng, const Lexicon& lex, Participant* p, std::vector<std::string>* used) {
  p->hobbies = PickDistinctOf(rng, lex.hobbies, 2 + rng->Index(2));
  p->shows = PickDistinctOf(rng, lex.shows, 3);
  for (int i = 0; i < 2; ++i) {
    const bool f = rng->Bernoulli(p->female ? 0.85 : 0.3);
    p->friends.emplace_back(PickName(rng, f, lex.words.female_names, lex.words.male_names, *used));
    used->push_back(p->friends.back());
    p->friend_female.push_back(f);
  }
  p->has_pet = rng->Bernoulli(0.45);
  p->pet = rng->Pick(lex.words.pet_kinds);
  p->pet_name = rng->Pick(lex.words.pet_names);
  p->pet_female = rng->Bernoulli(0.5);
  p->pet_years = rng->Int(2, 14);
  p->hobby_years = rng->Int(3, 60);
  p->movie = rng->Pick(lex.words.movies);
  p->book = rng->Pick(lex.words.books);
  p->music = rng->Pick(lex.words.music_kinds);
}

// Years and numbers as the participant says them.
void SpellFacts(Participant* p) {
  p->w_start_age = NumberWords(p->start_age);
  p->w_start_year = YearWords(p->start_year);
  p->w_years_worked = NumberWords(p->years_worked);
  p->w_retire_year = YearWords(p->retire_year);
  p->w_years_retired = NumberWords(std::max(2, kReferenceYear - p->retire_year));
  p->w_grad_year = YearWords(p->grad_year);
  p->w_met_year = YearWords(p->met_year);
  p->w_met_age = NumberWords(p->met_age);
  p->w_married_year = YearWords(p->married_year);
  p->w_years_married = NumberWords(kReferenceYear - p->married_year);
  p->w_death_year = YearWords(p->death_year);
  p->w_num_children = NumberWords(static_cast<int>(p->children.size()));
  p->w_num_grandchildren = NumberWords(p->num_grandchildren);
  p->w_num_siblings = NumberWords(p->num_siblings);
  p->w_years_here = NumberWords(std::max(2, kReferenceYear - p->moved_year));
  p->w_moved_year = YearWords(p->moved_year);
  p->w_hobby_years = NumberWords(p->hobby_years);
  p->w_pet_years = NumberWords(p->pet_years);
  p->w_age = NumberWords(p->age);
  p->w_children = JoinNames(p->children);
}

// Which facts and conditions the participant's templates may use.
void SetAvailability(Participant* p) {
  FactMask& m = p->available;
  for (int i = 0; i < sf::kFactCount; ++i) m.Set(i);
  const bool kids = !p->children.empty();
  for (int f :
       {sf::kChild, sf::kChildRel, sf::kChildTown, sf::kChildren, sf::kNumChildren, sf::kCondKids})
    m.Set(f, kids);
  m.Set(sf::kCondNoKids, !kids);
  const bool gk = !p->grandchildren.empty();
  for (int f : {sf::kGrandchild, sf::kGrandchildRel, sf::kNumGrandchildren, sf::kCondGrandkids})
    m.Set(f, gk);
  const bool sib = !p->siblings.empty();
  for (int f : {sf::kSibling, sf::kSiblingRel, sf::kNumSiblings, sf::kCondSiblings}) m.Set(f, sib);
  m.Set(sf::kCondNoSiblings, !sib);
  m.Set(sf::kCondMarried, !p->widowed);
  m.Set(sf::kYearsMarried, !p->widowed);
  m.Set(sf::kCondWidowed, p->widowed);
  m.Set(sf::kSpouseDeathYear, p->widowed);
  m.Set(sf::kCondPets, p->has_pet);
  m.Set(sf::kCondNoPets, !p->has_pet);
  // Per-answer conditions start off.
  for (int f : {sf::kCondBeen, sf::kCondNotBeen, sf::kCondPreBirth, sf::kCondPostBirth,
                sf::kPicUnit, sf::kPicObject, sf::kPicUse, sf::kPicYear, sf::kPicYear2,
                sf::kPicDecade, sf::kPicPlace, sf::kPicCount, sf::kPicPeople})
    m.Set(f, false);
}

nlohmann::ordered_json TraitsTruth(const Participant& p) {
  nlohmann::ordered_json traits;
  traits["verbosity"] = Round4(p.verbosity);
  traits["filler_rate"] = Round4(p.filler);
  traits["um_share"] = Round4(p.um_share);
  traits["pause_rate"] = Round4(p.pause);
  traits["indefinite_prob"] = Round4(p.indefinite);
  traits["pronoun_prob"] = Round4(p.pronoun);
  traits["vague_prob"] = Round4(p.vague);
  traits["repetition_rate"] = Round4(p.repetition);
  traits["self_correction_rate"] = Round4(p.self_correction);
  traits["synonym_alpha"] = Round4(p.syn_alpha);
  return traits;
}

template <typename T, typename F>
nlohmann::ordered_json Names(const std::vector<T>& v, F name) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& x : v) a.push_back(name(x));
  return a;
}

nlohmann::ordered_json FactsTruth(const Participant& p) {
  nlohmann::ordered_json facts;
  facts["occupation"] = p.occupation->lexicon;
  facts["occupation_in_catalogue"] = p.occupation->in_catalogue;
  facts["workplace"] = std::string(p.workplace);
  facts["start_working_year"] = p.start_year;
  facts["start_working_age"] = p.start_age;
  facts["years_worked"] = p.years_worked;
  facts["retire_year"] = p.retire_year;
  facts["spouse"] = p.spouse;
  facts["widowed"] = p.widowed;
  facts["met_year"] = p.met_year;
  facts["met_where"] = std::string(p.met_where);
  facts["married_year"] = p.married_year;
  facts["children"] = Names(p.children, [](const Member& m) { return m.name; });
  facts["grandchildren_named"] = Names(p.grandchildren, [](const Member& m) { return m.name; });
  facts["grandchildren_count"] = p.num_grandchildren;
  facts["siblings_count"] = p.num_siblings;
  facts["hometown"] = std::string(p.hometown);
  facts["town"] = std::string(p.town);
  facts["travel_places"] = p.places;
  facts["local_places"] = p.stores;
  facts["activities"] = p.activities;
  facts["hobbies"] = Names(p.hobbies, [](const Hobby* h) { return h->name; });
  facts["shows"] = Names(p.shows, [](const Show* s) { return s->name; });
  facts["friends"] = p.friends;
  facts["pet"] = p.has_pet ? std::string(p.pet) + " " + std::string(p.pet_name) : "";
  return facts;
}

}  // namespace

double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
double Round4(double x) { return std::round(x * 1e4) / 1e4; }

void MakeParticipant(Rng* rng, const Lexicon& lex, Participant* p) {
  DrawSpeech(rng, p);
  DrawWork(rng, lex, p);
  DrawSpouse(rng, lex, p);
  std::vector<std::string> used_names = {p->spouse};
  DrawFamily(rng, lex, p, &used_names);
  DrawPlaces(rng, lex, p);
  DrawInterests(rng, lex, p, &used_names);
  SpellFacts(p);
  SetAvailability(p);
}

nlohmann::ordered_json ParticipantTruth(const Participant& p) {
  nlohmann::ordered_json j;
  j["id"] = p.id;
  j["label"] = std::string(LabelName(p.label));
  j["severity"] = Round4(p.severity);
  j["age"] = p.age;
  j["sex"] = p.female ? "female" : "male";
  j["traits"] = TraitsTruth(p);
  j["facts"] = FactsTruth(p);
  return j;
}

}  // namespace screener::synth
