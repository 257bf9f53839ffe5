#include "models/cohort/synthetic_cohort.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "models/cohort/synth_lexicon.h"
#include "models/cohort/synth_rng.h"
#include "models/cohort/synth_text.h"

namespace screener {
namespace {

using synth::FactMask;
using synth::FactSource;
using synth::FactValue;
using synth::IntentSource;
using synth::MarkerRates;
using synth::Rng;
using synth::Template;
using synth::ValueClass;
using synth::Writer;
namespace sf = synth;  // fact ids

// ---------------------------------------------------------------------------
// Model constants. Every number here is documented in docs/synthetic-cohort.md
// ("Generative model"); change both together and bump kSyntheticCohortVersion.
// ---------------------------------------------------------------------------
constexpr int kReferenceYear = 2016;  // the interviews take place in 2016

// Per-participant base rates (same distribution for NL and MCI): median, and
// sigma of the log-normal spread between speakers.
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

// MCI severity: Normal(0.55, 0.20) clamped to [0.15, 1.0]; NL: 0.
constexpr double kSeverityMean = 0.55, kSeveritySd = 0.20;

// Shifts per unit of expressed impairment e = severity x question weight x
// day factor x answer noise (0 for NL). Multiplicative gains apply as
// rate x (1 + gain x e); additive ones as rate + gain x e.
constexpr double kFillerGain = 0.8;          // multiplicative
constexpr double kPauseGain = 1.5;           // multiplicative
constexpr double kRepetitionGain = 1.5;      // multiplicative
constexpr double kSelfCorrectionGain = 2.0;  // multiplicative (direction UNVERIFIED)
constexpr double kSynAlphaGain = 0.50;       // multiplicative (weak, as in MCI studies)
constexpr double kAltSkew = 0.8;             // phrasing choices follow the vocabulary skew
constexpr double kIndefiniteGain = 0.08;     // additive probability
constexpr double kPronounGain = 0.15;        // additive probability
constexpr double kVagueGain = 0.15;          // additive probability (direction UNVERIFIED)
constexpr double kUmShareShift = 0.25;       // um/(um+uh) lowered by this x severity
constexpr double kForgetBase = 0.03, kForgetGain = 0.22;  // recall questions only
constexpr double kDriftBase = 0.03, kDriftGain = 0.06;    // per elaboration clause
constexpr double kStoryRepeatBase = 0.01, kStoryRepeatGain = 0.08;
constexpr double kEmptyUnitBase = 0.10, kEmptyUnitGain = 0.30;  // picture description
constexpr double kEchoBase = 0.03, kEchoGain = 0.08;            // "it was nice, real nice"
constexpr double kEmptyTagBase = 0.06, kEmptyTagGain = 0.08;    // "and stuff", "or something"
constexpr double kRecallLengthGain = 0.30;                      // recall answers: x (1 - gain x e)
constexpr double kOpenLengthGain = 0.12;  // open answers: x (1 + gain x e) (Dodge 2015)
constexpr double kLengthScale = 1.6;      // all intents' median clause counts
// Per-answer noise (sigma of log-normal multipliers).
constexpr double kAnswerRateNoise = 0.50;
constexpr double kAnswerProbNoise = 0.35;
constexpr double kAnswerLengthNoise = 0.45;
constexpr double kAnswerImpairmentNoise = 0.25;
constexpr double kDayFactorSd = 0.15;
constexpr int kMaxAnswerWords = 80;
constexpr int kMinAnswerWords = 5;

// Conversation length: question turns (greeting and goodbye included) from a
// mixture of log-normals: 88% median 37 (sigma 0.2), 12% median 75 (0.3).
constexpr double kLongConversationShare = 0.12;

double Round4(double x) { return std::round(x * 1e4) / 1e4; }
double Clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }
double Draw(Rng* rng, TraitPrior prior) {
  return rng->LogNormal(std::log(prior.median), prior.sigma);
}

std::string Lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

// ---------------------------------------------------------------------------
// Participants
// ---------------------------------------------------------------------------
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
  const synth::Occupation* occupation = nullptr;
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
  std::vector<const synth::Hobby*> hobbies;
  std::vector<const synth::Show*> shows;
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

template <typename T>
std::vector<T> PickDistinct(Rng* rng, const std::vector<T>& pool, std::size_t n) {
  std::vector<std::size_t> idx(pool.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  rng->Shuffle(&idx);
  std::vector<T> out;
  for (std::size_t i = 0; i < n && i < idx.size(); ++i) out.push_back(pool[idx[i]]);
  return out;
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

void MakeParticipant(Rng* rng, const synth::Lexicon& lex, Participant* p) {
  using synth::NumberWords;
  using synth::YearWords;
  p->severity =
      p->label == Label::kMCI ? Clamp(rng->Normal(kSeverityMean, kSeveritySd), 0.15, 1.0) : 0.0;
  p->age = static_cast<int>(std::lround(rng->ClampedNormal(79.0, 6.0, 66.0, 97.0)));
  p->birth_year = kReferenceYear - p->age;
  p->female = rng->Bernoulli(0.65);
  // Speech traits.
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

  // Work.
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

  // Spouse.
  p->spouse_female = !p->female;
  p->spouse =
      std::string(rng->Pick(p->spouse_female ? lex.words.female_names : lex.words.male_names));
  p->widowed = rng->Bernoulli(0.40);
  p->met_age = rng->Int(16, 28);
  p->met_year = p->birth_year + p->met_age;
  p->married_year = p->met_year + rng->Int(0, 3);
  p->met_where = rng->Pick(lex.words.met_wheres);
  if (p->widowed) p->death_year = rng->Int(std::min(p->married_year + 20, 2014), 2014);

  // Children (0 or 2-6), grandchildren (0 or 2-12), siblings (0 or 2-7).
  static constexpr double kChildWeights[] = {0.08, 0.30, 0.30, 0.20, 0.08, 0.04};
  static constexpr int kChildCounts[] = {0, 2, 3, 4, 5, 6};
  const int nchildren = kChildCounts[rng->Categorical(kChildWeights)];
  std::vector<std::string> used_names = {p->spouse};
  for (int i = 0; i < nchildren; ++i) {
    Member m;
    m.female = rng->Bernoulli(0.5);
    m.name = std::string(PickName(rng, m.female, lex.words.child_female_names,
                                  lex.words.child_male_names, used_names));
    used_names.push_back(m.name);
    m.rel = m.female ? "my daughter" : "my son";
    m.asked = m.female ? "your daughter" : "your son";
    m.town = std::string(rng->Pick(lex.words.child_towns));
    p->children.push_back(std::move(m));
  }
  if (nchildren > 0 && rng->Bernoulli(0.85)) {
    p->num_grandchildren = rng->Int(2, 12);
    const int named = std::min(p->num_grandchildren, 4);
    for (int i = 0; i < named; ++i) {
      Member m;
      m.female = rng->Bernoulli(0.5);
      m.name = std::string(PickName(rng, m.female, lex.words.grandchild_female_names,
                                    lex.words.grandchild_male_names, used_names));
      used_names.push_back(m.name);
      m.rel = m.female ? "my granddaughter" : "my grandson";
      m.asked = m.female ? "your granddaughter" : "your grandson";
      m.town = std::string(rng->Pick(lex.words.child_towns));
      p->grandchildren.push_back(std::move(m));
    }
  }
  if (rng->Bernoulli(0.85)) {
    p->num_siblings = rng->Int(2, 7);
    const int named = std::min(p->num_siblings, 2);
    for (int i = 0; i < named; ++i) {
      Member m;
      m.female = rng->Bernoulli(0.5);
      m.name = std::string(
          PickName(rng, m.female, lex.words.female_names, lex.words.male_names, used_names));
      used_names.push_back(m.name);
      m.rel = m.female ? "my sister" : "my brother";
      m.asked = m.female ? "your sister" : "your brother";
      m.town = std::string(rng->Pick(lex.words.hometowns));
      p->siblings.push_back(std::move(m));
    }
  }

  // Places and interests.
  p->hometown = rng->Pick(lex.words.hometowns);
  p->town = rng->Pick(lex.words.towns);
  p->moved_year = rng->Int(std::min(p->birth_year + 25, 2012), 2012);
  p->places = PickDistinct(rng, lex.words.travel_places, 3 + rng->Index(2));
  for (std::size_t i = 0; i < p->places.size(); ++i)
    p->trip_years.push_back(rng->Int(std::min(std::max(p->birth_year + 25, 1960), 2014), 2014));
  p->stores = PickDistinct(rng, lex.words.stores, 4);
  p->activities = PickDistinct(rng, lex.words.activities, 2 + rng->Index(2));
  p->foods = PickDistinct(rng, lex.words.foods, 4);
  {
    std::vector<const synth::Hobby*> all;
    for (const auto& h : lex.hobbies) all.push_back(&h);
    p->hobbies = PickDistinct(rng, all, 2 + rng->Index(2));
    std::vector<const synth::Show*> shows;
    for (const auto& s : lex.shows) shows.push_back(&s);
    p->shows = PickDistinct(rng, shows, 3);
  }
  for (int i = 0; i < 2; ++i) {
    const bool f = rng->Bernoulli(p->female ? 0.85 : 0.3);
    p->friends.emplace_back(
        PickName(rng, f, lex.words.female_names, lex.words.male_names, used_names));
    used_names.push_back(p->friends.back());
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

  // Words.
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

  // Availability of facts and conditions.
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

// ---------------------------------------------------------------------------
// Compiled model (templates and interview plan) for one catalogue
// ---------------------------------------------------------------------------
struct Intent {
  const IntentSource* src = nullptr;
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

struct Model {
  const QuestionCatalogue* cat = nullptr;
  const synth::Lexicon* lex = nullptr;
  std::vector<Intent> intents;
  std::vector<std::size_t> intent_of_question;
  std::vector<Template> drift, forget, empty_units, tags, forget_tags;
  std::vector<PlanItem> blocks[kBlockCount];
  std::size_t follow_up[kBlockCount];                     // unspecified entry, or npos
  std::vector<std::pair<std::size_t, double>> greetings;  // first turn
  std::vector<std::size_t> second_greetings;
  std::vector<std::size_t> confirmations, clarifications;
  std::size_t goodbye = 0;
  std::size_t scheduling = std::string::npos, health = std::string::npos,
              general = std::string::npos;
  // Slot lexicon by name.
  std::unordered_map<std::string, const std::vector<std::string>*> slot_values;
  // Frequently used question indices.
  std::size_t q_went_to_place = std::string::npos, q_still_do = std::string::npos,
              q_had_good_time = std::string::npos, q_is_that_right = std::string::npos,
              q_say_again = std::string::npos, q_elaborate = std::string::npos,
              q_what_makes = std::string::npos, q_why_do = std::string::npos,
              q_what_mean = std::string::npos, q_pet_name = std::string::npos,
              q_how_long_pet = std::string::npos, q_how_many_fit = std::string::npos;
};

Status CompileList(const std::vector<std::string>& src, std::vector<Template>* out) {
  for (std::string_view s : src) {
    Template t;
    std::string err;
    if (!synth::CompileTemplate(s, &synth::LookupFact, &t, &err))
      return Status::Internal("synthetic cohort: " + err);
    out->push_back(std::move(t));
  }
  return Status::Ok();
}

Result<Model> BuildModel(const QuestionCatalogue& cat) {
  Model model;
  model.cat = &cat;
  SCREENER_ASSIGN_OR_RETURN(model.lex, synth::EmbeddedLexicon());
  const synth::Lexicon& lex = *model.lex;
  const auto& sources = lex.intents;
  model.intents.resize(sources.size());
  std::unordered_map<std::string_view, std::size_t> by_key;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    Intent& in = model.intents[i];
    in.src = &sources[i];
    SCREENER_RETURN_IF_ERROR(CompileList(sources[i].main, &in.main));
    SCREENER_RETURN_IF_ERROR(CompileList(sources[i].more, &in.own_more));
    by_key[sources[i].key] = i;
  }
  for (auto& in : model.intents) {
    for (const auto& t : in.own_more) in.more.push_back(&t);
    if (!in.src->like.empty()) {
      auto it = by_key.find(in.src->like);
      if (it == by_key.end())
        return Status::Internal("synthetic cohort: unknown intent '" + std::string(in.src->like) +
                                "'");
      for (const auto& t : model.intents[it->second].own_more) in.more.push_back(&t);
    }
    std::string_view k = in.src->key;
    if (k.starts_with("category:")) k.remove_prefix(9);
    const std::string_view head = k.substr(0, k.find('.'));
    const auto category = ParseCategory(head);
    in.topic = category ? static_cast<int>(*category) : static_cast<int>(Category::kUnspecified);
    in.follows_previous =
        head == "confirmation" || head == "clarification" || head == "unspecified";
    in.sets_topic = !in.follows_previous && head != "greetings" && head != "goodbye";
  }
  SCREENER_RETURN_IF_ERROR(CompileList(lex.clauses.drift, &model.drift));
  SCREENER_RETURN_IF_ERROR(CompileList(lex.clauses.forget, &model.forget));
  SCREENER_RETURN_IF_ERROR(CompileList(lex.clauses.empty_picture, &model.empty_units));
  SCREENER_RETURN_IF_ERROR(CompileList(lex.clauses.short_tags, &model.tags));
  SCREENER_RETURN_IF_ERROR(CompileList(lex.clauses.forget_tags, &model.forget_tags));

  // Question -> intent: exact id, else the same id tail in another category
  // ("activity_check.start_working" ~ "occupation.start_working"), else the
  // category fallback.
  std::unordered_map<std::string_view, std::size_t> by_tail;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const std::string_view k = sources[i].key;
    if (k.starts_with("category:") || k.find('.') == std::string_view::npos) continue;
    by_tail.emplace(k.substr(k.find('.') + 1), i);
  }
  model.intent_of_question.resize(cat.size());
  for (std::size_t q = 0; q < cat.size(); ++q) {
    const Question& question = cat.question(q);
    auto it = by_key.find(question.id);
    const std::size_t dot = question.id.find('.');
    if (it == by_key.end() && dot != std::string::npos) {
      auto t = by_tail.find(std::string_view(question.id).substr(dot + 1));
      if (t != by_tail.end()) it = by_key.find(sources[t->second].key);
    }
    if (it == by_key.end()) {
      std::string key = "category:" + std::string(CategoryName(question.category));
      it = by_key.find(key);
      if (it == by_key.end()) it = by_key.find("category:unspecified");
    }
    model.intent_of_question[q] = it->second;
  }
  for (const auto& st : cat.slot_types()) model.slot_values[st.name] = &st.values;

  // Interview plan: known questions with their probabilities; unknown
  // catalogue questions of a block's category join it with p = 0.3.
  // Catalogue index of `id`, or of the entry with the same tail in another
  // category; npos when absent.
  auto idx = [&](std::string_view id) {
    if (auto i = cat.IndexOf(id)) return *i;
    const std::size_t dot = id.find('.');
    if (dot == std::string_view::npos) return std::string::npos;
    const std::string_view tail = id.substr(dot);
    for (std::size_t q = 0; q < cat.size(); ++q)
      if (std::string_view(cat.question(q).id).ends_with(tail)) return q;
    return std::string::npos;
  };
  struct Spec {
    std::string_view id;
    double p;
    std::string_view after;
  };
  const std::vector<Spec> specs[kBlockCount] = {
      // tech
      {{"tech.hear_me", 0.75, ""},
       {"tech.problem_start", 0.25, ""},
       {"tech.restart", 0.6, "tech.problem_start"},
       {"tech.with_computer", 0.35, ""},
       {"tech.used_computer", 0.3, ""},
       {"tech.internet_use", 0.25, ""},
       {"tech.opinion_new_tech", 0.3, ""},
       {"tech.setup_help", 0.15, ""}},
      // activity
      {{"activity_check.yesterday", 0.85, ""},
       {"activity_check.anything_else", 0.55, ""},
       {"activity_check.go_outside", 0.5, ""},
       {"activity_check.how_long_out", 0.55, ""},
       {"activity_check.like_activity", 0.35, ""},
       {"activity_check.like_it", 0.25, ""},
       {"activity_check.how_often", 0.3, ""},
       {"activity_check.who_with", 0.3, ""},
       {"activity_check.morning_routine", 0.25, ""},
       {"activity_check.plans_tomorrow", 0.25, ""}},
      // picture (what_see first, the rest shuffled)
      {{"picture.what_see", 1.0, ""},
       {"picture.when_taken", 0.7, ""},
       {"picture.where_taken", 0.6, ""},
       {"picture.who_people", 0.45, ""},
       {"picture.how_many_fit", 0.5, ""},
       {"picture.object_used", 0.45, ""},
       {"picture.happened_before", 0.3, ""},
       {"picture.time_period", 0.55, ""},
       {"picture.feeling", 0.3, ""},
       {"picture.remind", 0.4, ""}},
      // occupation
      {{"occupation.what_work", 0.8, ""},
       {"occupation.start_working", 0.75, ""},
       {"occupation.occupation_like", 0.5, ""},
       {"occupation.how_long_job", 0.5, ""},
       {"occupation.enjoy_most_job", 0.4, ""},
       {"occupation.get_into", 0.35, ""},
       {"occupation.retire", 0.5, ""},
       {"occupation.enjoy_school", 0.3, ""}},
      // hobbies
      {{"hobbies.any_hobbies", 0.7, ""},
       {"hobbies.type_hobby", 0.6, ""},
       {"hobbies.how_long_hobby", 0.45, ""},
       {"hobbies.learn_hobby", 0.35, ""},
       {"hobbies.free_time", 0.35, ""},
       {"hobbies.something_new", 0.2, ""}},
      // family
      {{"family.children", 0.7, ""},
       {"family.when_meet_so", 0.6, ""},
       {"family.where_meet_so", 0.5, ""},
       {"family.family_nearby", 0.35, ""},
       {"family.talk_family_member", 0.45, ""},
       {"family.family_member_news", 0.4, ""},
       {"family.siblings", 0.35, ""}},
      // travel
      {{"travel.favorite_trip", 0.6, ""},
       {"travel.been_to_place", 0.55, ""},
       {"travel.how_get_there", 0.35, ""},
       {"travel.who_went_with", 0.4, ""},
       {"travel.abroad", 0.3, ""},
       {"travel.travel_plans", 0.35, ""}},
      // entertainment
      {{"entertainment.seen_shows", 0.75, ""},
       {"entertainment.show_about", 0.55, ""},
       {"entertainment.watch_show", 0.35, ""},
       {"entertainment.think_of_show", 0.35, ""},
       {"entertainment.favorite_movie", 0.3, ""},
       {"entertainment.read_books", 0.35, ""},
       {"entertainment.music", 0.3, ""}},
      // social
      {{"social.anyone_visit", 0.55, ""},
       {"social.familiar_faces", 0.45, ""},
       {"social.dinner_where", 0.45, ""},
       {"social.opinion_social_topic", 0.55, ""},
       {"social.see_friends", 0.35, ""},
       {"social.phone_calls", 0.35, ""},
       {"social.clubs", 0.3, ""},
       {"social.gatherings", 0.3, ""}},
      // living
      {{"living_situation.who_lives_with", 0.6, ""},
       {"living_situation.how_long_lived", 0.45, ""},
       {"living_situation.grew_up", 0.55, ""},
       {"living_situation.neighborhood", 0.4, ""},
       {"living_situation.like_home", 0.3, ""}},
      // pets
      {{"pets.have_pets", 1.0, ""}, {"pets.pet_name", 0.6, ""}, {"pets.how_long_pet", 0.5, ""}},
  };
  static constexpr Category kBlockCategory[kBlockCount] = {
      Category::kTech,    Category::kActivityCheck,   Category::kPicture, Category::kOccupation,
      Category::kHobbies, Category::kFamily,          Category::kTravel,  Category::kEntertainment,
      Category::kSocial,  Category::kLivingSituation, Category::kPets};
  static constexpr std::string_view kBlockTopic[kBlockCount] = {
      "tech",   "activity",      "picture", "occupational", "hobby", "family",
      "travel", "entertainment", "social",  "living",       "pet"};
  std::vector<bool> planned(cat.size(), false);
  for (int b = 0; b < kBlockCount; ++b) {
    for (const Spec& s : specs[b]) {
      const std::size_t q = idx(s.id);
      if (q == std::string::npos) continue;
      PlanItem item{q, s.p, -1};
      if (!s.after.empty()) {
        const std::size_t rq = idx(s.after);
        for (std::size_t k = 0; k < model.blocks[b].size(); ++k)
          if (model.blocks[b][k].question == rq) item.needs_item = static_cast<int>(k);
        if (item.needs_item < 0) continue;
      }
      model.blocks[b].push_back(item);
      planned[q] = true;
    }
  }
  for (int b = 0; b < kBlockCount; ++b)
    for (std::size_t q : cat.IndicesOf(kBlockCategory[b]))
      if (!planned[q]) {
        model.blocks[b].push_back({q, 0.3, -1});
        planned[q] = true;
      }
  model.general = idx("unspecified.general");
  if (model.general == std::string::npos) {
    auto g = cat.UnspecifiedFor("general");
    if (g) model.general = *g;
  }
  for (int b = 0; b < kBlockCount; ++b) {
    auto u = cat.UnspecifiedFor(kBlockTopic[b]);
    model.follow_up[b] = u ? *u : model.general;
  }
  if (auto u = cat.UnspecifiedFor("scheduling")) model.scheduling = *u;
  if (auto u = cat.UnspecifiedFor("health")) model.health = *u;

  // Greetings: the first turn is always a greetings entry.
  const std::pair<std::string_view, double> kFirst[] = {{"greetings.how_are_you", 0.5},
                                                        {"greetings.nice_to_see_you", 0.2},
                                                        {"greetings.how_was_weekend", 0.1},
                                                        {"greetings.anything_new", 0.1},
                                                        {"greetings.weather", 0.1}};
  for (const auto& [id, w] : kFirst)
    if (idx(id) != std::string::npos) model.greetings.push_back({idx(id), w});
  const auto all_greetings = cat.IndicesOf(Category::kGreetings);
  if (model.greetings.empty())
    for (std::size_t q : all_greetings) model.greetings.push_back({q, 1.0});
  if (model.greetings.empty())
    return Status::InvalidArgument("synthetic cohort: the catalogue has no greetings entry");
  model.second_greetings = all_greetings;
  model.goodbye = cat.goodbye_index();
  model.confirmations = cat.IndicesOf(Category::kConfirmation);
  model.clarifications = cat.IndicesOf(Category::kClarification);
  model.q_went_to_place = idx("confirmation.went_to_place");
  model.q_still_do = idx("confirmation.still_do");
  model.q_had_good_time = idx("confirmation.had_good_time");
  model.q_is_that_right = idx("confirmation.is_that_right");
  model.q_say_again = idx("clarification.say_again");
  model.q_elaborate = idx("clarification.elaborate");
  model.q_what_makes = idx("clarification.what_makes_you_say");
  model.q_why_do = idx("clarification.why_do_that");
  model.q_what_mean = idx("clarification.what_mean");
  model.q_pet_name = idx("pets.pet_name");
  model.q_how_long_pet = idx("pets.how_long_pet");
  model.q_how_many_fit = idx("picture.how_many_fit");
  return model;
}

// ---------------------------------------------------------------------------
// Conversations
// ---------------------------------------------------------------------------
struct Conversation {
  double day_factor = 1.0;
  const synth::Picture* picture = nullptr;
  std::vector<std::uint8_t> unit_used;
  std::string pic_year, pic_year2, pic_decade, pic_count;
  std::string_view pic_place, pic_people;
  const synth::PictureObject* asked_object = nullptr;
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

std::string DecadeWords(int year) {
  static constexpr std::string_view kDecades[] = {"",         "teens",   "twenties", "thirties",
                                                  "forties",  "fifties", "sixties",  "seventies",
                                                  "eighties", "nineties"};
  const int d = (year % 100) / 10;
  std::string out = "the ";
  if (year < 1900) out += synth::NumberWords(year / 100) + " ";
  if (d == 0) return out + "turn of the century";
  out += kDecades[d];
  return out;
}

void ShowPicture(Rng* rng, const synth::Lexicon& lex, Participant* p, Conversation* c) {
  const auto& pics = lex.pictures;
  std::vector<const synth::Picture*> fresh;
  for (const auto& pic : pics)
    if (std::find(p->pictures_seen.begin(), p->pictures_seen.end(), pic.name) ==
        p->pictures_seen.end())
      fresh.push_back(&pic);
  c->picture = fresh.empty() ? &rng->Pick(pics) : rng->Pick(fresh);
  p->pictures_seen.push_back(c->picture->name);
  c->pictures.push_back(c->picture->name);
  c->unit_used.assign(c->picture->units.size(), 0);
  const int year = rng->Int(c->picture->year_lo, c->picture->year_hi);
  const int rounded = year - year % 5;
  c->pic_year = synth::YearWords(rounded);
  c->pic_year2 = synth::YearWords(rounded + 10 * rng->Int(1, 3));
  c->pic_decade = DecadeWords(year);
  c->pic_prebirth = year < p->birth_year;
  if (c->picture->capacity_hi > 0) {
    int n = rng->Int(c->picture->capacity_lo, c->picture->capacity_hi);
    if (n > 20) n -= n % 10;
    c->pic_count = synth::NumberWords(n);
  } else {
    c->pic_count.clear();
  }
  c->pic_place = rng->Pick(c->picture->places);
  c->pic_people = rng->Pick(c->picture->people);
  c->asked_object = nullptr;
}

// FactSource for one answer: binds values per clause so that {child} and
// {child_rel} in one clause are the same person.
class AnswerFacts : public FactSource {
 public:
  AnswerFacts(Rng* rng, const synth::Lexicon& lex, Participant* p, Conversation* c)
      : rng_(rng), lex(lex), p_(*p), c_(*c) {}

  void ResetClause() {
    child_ = grandchild_ = sibling_ = friend_ = store_ = place_ = hobby_ = show_ = task_ = -1;
    member_ = nullptr;
  }

  FactValue Get(int fact) override {
    using VC = ValueClass;
    switch (fact) {
      case sf::kJob:
        return {p_.occupation->job, VC::kPlain};
      case sf::kWorkplace:
        return {p_.workplace, VC::kPlace};
      case sf::kTask:
        if (task_ < 0) task_ = static_cast<int>(rng_->Index(p_.occupation->tasks.size()));
        return {p_.occupation->tasks[task_], VC::kDoing};
      case sf::kFirstJob:
        return {p_.first_job, VC::kPlace};
      case sf::kWage:
        return {p_.wage, VC::kMoney};
      case sf::kStartAge:
        return {p_.w_start_age, VC::kAge};
      case sf::kStartYear:
        return {p_.w_start_year, VC::kYear};
      case sf::kYearsWorked:
        return {p_.w_years_worked, VC::kCount};
      case sf::kRetireYear:
        return {p_.w_retire_year, VC::kYear};
      case sf::kYearsRetired:
        return {p_.w_years_retired, VC::kCount};
      case sf::kGradYear:
        return {p_.w_grad_year, VC::kYear};
      case sf::kSpouse:
        return {p_.spouse, VC::kPerson, p_.spouse_female};
      case sf::kSpouseRel:
        return {p_.spouse_female ? "my wife" : "my husband", VC::kPlain};
      case sf::kMetYear:
        return {p_.w_met_year, VC::kYear};
      case sf::kMetAge:
        return {p_.w_met_age, VC::kAge};
      case sf::kMetWhere:
        return {p_.met_where, VC::kPlace};
      case sf::kMarriedYear:
        return {p_.w_married_year, VC::kYear};
      case sf::kYearsMarried:
        return {p_.w_years_married, VC::kCount};
      case sf::kSpouseDeathYear:
        return {p_.w_death_year, VC::kYear};
      case sf::kChild:
        return {Child().name, VC::kPerson, Child().female};
      case sf::kChildRel:
        return {Child().rel, VC::kPlain};
      case sf::kChildTown:
        return {Child().town, VC::kPlace};
      case sf::kChildren:
        return {p_.w_children, VC::kPerson, false, true};
      case sf::kNumChildren:
        return {p_.w_num_children, VC::kCount};
      case sf::kGrandchild:
        return {Grandchild().name, VC::kPerson, Grandchild().female};
      case sf::kGrandchildRel:
        return {Grandchild().rel, VC::kPlain};
      case sf::kNumGrandchildren:
        return {p_.w_num_grandchildren, VC::kCount};
      case sf::kSibling:
        return {Sibling().name, VC::kPerson, Sibling().female};
      case sf::kSiblingRel:
        return {Sibling().rel, VC::kPlain};
      case sf::kNumSiblings:
        return {p_.w_num_siblings, VC::kCount};
      case sf::kMember:
        return {TheMember().name, VC::kPerson, TheMember().female};
      case sf::kMemberRel:
        return {TheMember().rel, VC::kPlain};
      case sf::kMemberTown:
        return {TheMember().town, VC::kPlace};
      case sf::kHometown:
        return {p_.hometown, VC::kPlace};
      case sf::kTown:
        return {p_.town, VC::kPlace};
      case sf::kYearsHere:
        return {p_.w_years_here, VC::kCount};
      case sf::kMovedYear:
        return {p_.w_moved_year, VC::kYear};
      case sf::kPlace: {
        if (c_.asked_place_been && !c_.asked_place.empty()) {
          c_.last_place = c_.asked_place;
          return {c_.asked_place, VC::kPlace};
        }
        if (place_ < 0) place_ = static_cast<int>(rng_->Index(p_.places.size()));
        c_.last_place = std::string(p_.places[place_]);
        c_.last_travel = c_.last_place;
        return {p_.places[place_], VC::kPlace};
      }
      case sf::kAskedPlace:
        if (c_.asked_place.empty()) return Get(sf::kPlace);
        return {c_.asked_place, VC::kPlace};
      case sf::kTripYear: {
        // The year of the trip talked about (the bound place), else of any trip.
        int k = place_;
        if (k < 0) {
          k = static_cast<int>(rng_->Index(p_.places.size()));
          if (c_.asked_place_been) {
            auto it = std::find(p_.places.begin(), p_.places.end(), c_.asked_place);
            if (it != p_.places.end()) k = static_cast<int>(it - p_.places.begin());
          }
        }
        return {Scratch(synth::YearWords(p_.trip_years[k])), VC::kYear};
      }
      case sf::kTripDays:
        return {Scratch(synth::NumberWords(rng_->Int(3, 21))), VC::kCount};
      case sf::kStore:
        if (store_ < 0) store_ = static_cast<int>(rng_->Index(p_.stores.size()));
        c_.last_place = std::string(p_.stores[store_]);
        return {p_.stores[store_], VC::kPlace};
      case sf::kMealPlace:
        return {rng_->Pick(lex.words.meal_places), VC::kPlace};
      case sf::kFriend:
        if (friend_ < 0) friend_ = static_cast<int>(rng_->Index(p_.friends.size()));
        return {p_.friends[friend_], VC::kPerson, p_.friend_female[friend_]};
      case sf::kWeekday:
        return {rng_->Pick(lex.words.weekdays), VC::kWhen};
      case sf::kDuration: {
        return {rng_->Pick(lex.words.durations), VC::kDuration};
      }
      case sf::kClock:
        return {rng_->Pick(lex.words.clocks), VC::kClock};
      case sf::kActivity:
        if (!c_.asked_activity.empty()) return {c_.asked_activity, VC::kActivity};
        c_.last_activity = std::string(rng_->Pick(p_.activities));
        return {c_.last_activity, VC::kActivity};
      case sf::kFood:
        return {rng_->Pick(p_.foods), VC::kThing};
      case sf::kHobby:
        if (!c_.asked_hobby.empty()) return {c_.asked_hobby, VC::kThing};
        if (hobby_ < 0) hobby_ = static_cast<int>(rng_->Index(p_.hobbies.size()));
        c_.last_hobby = std::string(p_.hobbies[hobby_]->name);
        return {p_.hobbies[hobby_]->name, VC::kThing};
      case sf::kHobby2: {
        const int first = hobby_ < 0 ? 0 : hobby_;
        const auto* h = p_.hobbies[(first + 1) % p_.hobbies.size()];
        return {h->name, VC::kThing};
      }
      case sf::kHobbyDetail: {
        const synth::Hobby* h = nullptr;
        if (!c_.asked_hobby.empty()) {
          for (const auto& x : lex.hobbies)
            if (x.name == c_.asked_hobby) h = &x;
          if (!h) return {"a little bit of everything", VC::kThing};
        } else {
          if (hobby_ < 0) hobby_ = static_cast<int>(rng_->Index(p_.hobbies.size()));
          h = p_.hobbies[hobby_];
        }
        return {rng_->Pick(h->details), VC::kThing};
      }
      case sf::kHobbyYears:
        return {p_.w_hobby_years, VC::kCount};
      case sf::kShow: {
        if (!c_.asked_show.empty()) return {c_.asked_show, VC::kThing};
        if (show_ < 0) show_ = static_cast<int>(rng_->Index(p_.shows.size()));
        c_.last_show = std::string(p_.shows[show_]->name);
        return {p_.shows[show_]->name, VC::kThing};
      }
      case sf::kShowPlot: {
        std::string_view name = !c_.asked_show.empty()
                                    ? std::string_view(c_.asked_show)
                                    : (!c_.last_show.empty() ? std::string_view(c_.last_show) : "");
        for (const auto& s : lex.shows)
          if (s.name == name) return {s.plot, VC::kPlain};
        if (name.empty()) {
          if (show_ < 0) show_ = static_cast<int>(rng_->Index(p_.shows.size()));
          return {p_.shows[show_]->plot, VC::kPlain};
        }
        return {"all kinds of things, you know, the usual", VC::kPlain};
      }
      case sf::kMovie:
        return {p_.movie, VC::kThing};
      case sf::kBook:
        return {p_.book, VC::kThing};
      case sf::kMusic:
        return {p_.music, VC::kThing};
      case sf::kPet:
        return {p_.pet, VC::kPlain};
      case sf::kPetName:
        return {p_.pet_name, VC::kPerson, p_.pet_female};
      case sf::kPetYears:
        return {p_.w_pet_years, VC::kCount};
      case sf::kPetHe:
        return {p_.pet_female ? "she" : "he", VC::kPlain};
      case sf::kPetHim:
        return {p_.pet_female ? "her" : "him", VC::kPlain};
      case sf::kPetHis:
        return {p_.pet_female ? "her" : "his", VC::kPlain};
      case sf::kAge:
        return {p_.w_age, VC::kPlain};
      case sf::kSocialTopic:
        return {c_.social_topic.empty() ? std::string_view("all that") : c_.social_topic,
                VC::kThing};
      case sf::kNewTech:
        return {c_.new_tech.empty() ? std::string_view("the computer") : c_.new_tech, VC::kThing};
      case sf::kTechProblem:
        return {c_.tech_problem.empty() ? std::string_view("the picture") : c_.tech_problem,
                VC::kThing};
      case sf::kPicUnit:
        return {NextUnit(), VC::kThing};
      case sf::kPicObject:
        return {Object().name, VC::kThing};
      case sf::kPicUse:
        return {Object().use, VC::kPlain};
      case sf::kPicYear:
        return {c_.pic_year, VC::kYear};
      case sf::kPicYear2:
        return {c_.pic_year2, VC::kYear};
      case sf::kPicDecade:
        return {c_.pic_decade, VC::kYear};
      case sf::kPicPlace:
        return {c_.pic_place, VC::kPlace};
      case sf::kPicCount:
        return {c_.pic_count, VC::kCount};
      case sf::kPicPeople:
        return {c_.pic_people, VC::kPlain};
      default:
        return {};
    }
  }

  std::string_view Distractor(int fact) override {
    switch (fact) {
      case sf::kStartYear:
      case sf::kRetireYear:
      case sf::kMetYear:
      case sf::kMarriedYear:
      case sf::kMovedYear:
      case sf::kGradYear: {
        int year = fact == sf::kStartYear    ? p_.start_year
                   : fact == sf::kRetireYear ? p_.retire_year
                   : fact == sf::kMetYear    ? p_.met_year
                   : fact == sf::kGradYear   ? p_.grad_year
                   : fact == sf::kMovedYear  ? p_.moved_year
                                             : p_.married_year;
        year += rng_->Bernoulli(0.5) ? rng_->Int(1, 4) : -rng_->Int(1, 4);
        return Scratch(synth::YearWords(year));
      }
      case sf::kYearsWorked:
      case sf::kYearsHere:
      case sf::kStartAge:
      case sf::kMetAge:
        return Scratch(synth::NumberWords((fact == sf::kYearsWorked ? p_.years_worked
                                           : fact == sf::kStartAge  ? p_.start_age
                                           : fact == sf::kMetAge
                                               ? p_.met_age
                                               : std::max(2, kReferenceYear - p_.moved_year)) +
                                          rng_->Int(1, 3)));
      case sf::kWeekday:
        return rng_->Pick(lex.words.weekdays);
      case sf::kStore:
        return rng_->Pick(lex.words.stores);
      case sf::kPlace:
        return rng_->Pick(lex.words.travel_places);
      case sf::kChild:
        return p_.children.empty() ? std::string_view() : rng_->Pick(p_.children).name;
      case sf::kGrandchild:
        return p_.grandchildren.empty() ? std::string_view() : rng_->Pick(p_.grandchildren).name;
      case sf::kShow:
        return rng_->Pick(p_.shows)->name;
      case sf::kPicYear:
        return c_.pic_year2;
      default:
        return {};
    }
  }

 private:
  const Member& Child() {
    if (child_ < 0) child_ = static_cast<int>(rng_->Index(p_.children.size()));
    return p_.children[child_];
  }
  const Member& Grandchild() {
    if (grandchild_ < 0) grandchild_ = static_cast<int>(rng_->Index(p_.grandchildren.size()));
    return p_.grandchildren[grandchild_];
  }
  const Member& Sibling() {
    if (sibling_ < 0) sibling_ = static_cast<int>(rng_->Index(p_.siblings.size()));
    return p_.siblings[sibling_];
  }
  const Member& TheMember() {
    if (c_.asked_member) return *c_.asked_member;
    if (!member_) {
      if (!p_.children.empty()) {
        member_ = &rng_->Pick(p_.children);
      } else if (!p_.siblings.empty()) {
        member_ = &rng_->Pick(p_.siblings);
      } else {
        member_ = &c_.generic_member;
      }
    }
    return *member_;
  }
  const synth::PictureObject& Object() {
    if (!c_.asked_object) c_.asked_object = &rng_->Pick(c_.picture->objects);
    return *c_.asked_object;
  }
  std::string_view NextUnit() {
    const auto& units = c_.picture->units;
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < units.size(); ++i)
      if (!c_.unit_used[i]) fresh.push_back(i);
    const std::size_t k = fresh.empty() ? rng_->Index(units.size()) : rng_->Pick(fresh);
    c_.unit_used[k] = 1;
    return units[k];
  }
  std::string_view Scratch(std::string s) {
    std::string& slot = scratch_[scratch_next_++ % kScratch];
    slot = std::move(s);
    return slot;
  }

  static constexpr int kScratch = 8;
  Rng* rng_;
  const synth::Lexicon& lex;
  const Participant& p_;
  Conversation& c_;
  int child_ = -1, grandchild_ = -1, sibling_ = -1, friend_ = -1, store_ = -1, place_ = -1,
      hobby_ = -1, show_ = -1, task_ = -1;
  const Member* member_ = nullptr;
  std::string scratch_[kScratch];
  int scratch_next_ = 0;
};

// ---------------------------------------------------------------------------
// The generator
// ---------------------------------------------------------------------------
class Generator {
 public:
  Generator(const Model& model, const SynthOptions& options,
            const std::function<void(const TranscriptLine&)>& on_line)
      : model_(model),
        lex(*model.lex),
        cat_(*model.cat),
        options_(options),
        on_line_(on_line),
        rng_(options.seed) {}

  SynthSummary Run(std::map<std::string, Label>* labels, std::string* truth_people);

 private:
  void RunParticipant(Participant* p, std::string* truth);
  int RunConversation(Participant* p, int index, nlohmann::ordered_json* truth);
  void RunBlock(int block, Participant* p, Conversation* c, int target);
  void Ask(std::size_t q, Participant* p, Conversation* c, bool after_topical);
  void FollowUps(int block, Participant* p, Conversation* c, int target);
  std::string InterviewerText(std::size_t q, Participant* p, Conversation* c, bool after_topical);
  std::string FillSlot(const std::string& slot, Participant* p, Conversation* c);
  std::string Answer(const Intent& intent, Participant* p, Conversation* c);
  const Template* PickTemplate(const std::vector<Template>& pool, const FactMask& mask);
  bool RepeatStory(int topic, const Conversation* c, Writer* w);
  const Template* PickTemplate(const std::vector<const Template*>& pool, const FactMask& mask,
                               const std::vector<const Template*>& used);
  void Emit(Speaker speaker, std::string text, std::string_view question_id);

  const Model& model_;
  const synth::Lexicon& lex;
  const QuestionCatalogue& cat_;
  const SynthOptions& options_;
  const std::function<void(const TranscriptLine&)>& on_line_;
  Rng rng_;
  TranscriptLine line_;
  int turns_ = 0;  // question turns in the current conversation
  std::size_t current_question_ = 0;
  SynthSummary summary_;
  std::vector<std::size_t> scratch_;
};

void Generator::Emit(Speaker speaker, std::string text, std::string_view question_id) {
  line_.turn += 1;
  line_.speaker = speaker;
  line_.text = std::move(text);
  if (options_.with_question_ids && speaker == Speaker::kInterviewer) {
    line_.question_id.assign(question_id);
  } else {
    line_.question_id.clear();
  }
  if (on_line_) on_line_(line_);
  ++summary_.lines;
  if (speaker == Speaker::kParticipant) {
    int words = line_.text.empty() ? 0 : 1;
    for (char ch : line_.text) words += ch == ' ';
    summary_.participant_words += words;
  }
}

std::string Generator::FillSlot(const std::string& slot, Participant* p, Conversation* c) {
  auto lexicon = [&]() -> std::string {
    auto it = model_.slot_values.find(slot);
    if (it == model_.slot_values.end() || it->second->empty()) return "that";
    return rng_.Pick(*it->second);
  };
  if (slot == "activity") {
    std::string v;
    if (!c->last_activity.empty() && rng_.Bernoulli(0.6)) {
      v = c->last_activity;
    } else if (rng_.Bernoulli(0.6)) {
      v = std::string(rng_.Pick(p->activities));
    } else {
      v = lexicon();
    }
    c->asked_activity = v;
    return v;
  }
  if (slot == "social_topic") return c->social_topic = lexicon();
  if (slot == "new_tech") return c->new_tech = lexicon();
  if (slot == "tech_problem") return c->tech_problem = lexicon();
  if (slot == "occupation")
    return rng_.Bernoulli(0.9) ? std::string(p->occupation->lexicon) : lexicon();
  if (slot == "hobby") {
    std::string v;
    if (!c->last_hobby.empty() && rng_.Bernoulli(0.5)) {
      v = c->last_hobby;
    } else if (rng_.Bernoulli(0.85)) {
      v = std::string(rng_.Pick(p->hobbies)->name);
    } else {
      v = lexicon();
    }
    c->asked_hobby = v;
    return v;
  }
  if (slot == "so") {
    std::string v = p->widowed && rng_.Bernoulli(0.5) ? "your late " : "your ";
    v += p->spouse_female ? "wife" : "husband";
    if (rng_.Bernoulli(0.25)) v += " " + p->spouse;
    return v;
  }
  if (slot == "show") {
    std::string v;
    if (!c->last_show.empty() && rng_.Bernoulli(0.5)) {
      v = c->last_show;
    } else if (rng_.Bernoulli(0.6)) {
      v = std::string(rng_.Pick(p->shows)->name);
    } else {
      v = lexicon();
    }
    c->asked_show = v;
    return v;
  }
  if (slot == "place") {
    std::string v;
    const bool confirming = current_question_ == model_.q_went_to_place;
    if (confirming && !c->last_place.empty()) {
      v = c->last_place;  // "oh, so you went to <the place just mentioned>?"
    } else if (!confirming && !c->last_travel.empty() && rng_.Bernoulli(0.4)) {
      v = c->last_travel;
    } else if (confirming || rng_.Bernoulli(0.5)) {
      v = std::string(rng_.Pick(p->places));
    } else {
      // A catalogue place that is not a local errand (a trip destination).
      const auto& locals = lex.words.stores;
      for (int attempt = 0; attempt < 8; ++attempt) {
        v = lexicon();
        if (std::find(locals.begin(), locals.end(), v) == locals.end() && v != "the casino") break;
      }
    }
    c->asked_place = v;
    c->asked_place_been = std::find(p->places.begin(), p->places.end(), v) != p->places.end() ||
                          std::find(p->stores.begin(), p->stores.end(), v) != p->stores.end() ||
                          v == c->last_place;
    return v;
  }
  if (slot == "family_member") {
    std::vector<const Member*> family;
    for (const auto& m : p->children) family.push_back(&m);
    for (const auto& m : p->grandchildren) family.push_back(&m);
    for (const auto& m : p->siblings) family.push_back(&m);
    if (family.empty()) {
      c->generic_member = Member();
      c->generic_member.female = rng_.Bernoulli(0.5);
      c->generic_member.name = std::string(
          rng_.Pick(c->generic_member.female ? lex.words.female_names : lex.words.male_names));
      c->generic_member.rel = c->generic_member.female ? "my cousin" : "my nephew";
      c->generic_member.asked = c->generic_member.female ? "your cousin" : "your nephew";
      c->generic_member.town = std::string(rng_.Pick(lex.words.child_towns));
      c->asked_member = &c->generic_member;
      return c->generic_member.asked;
    }
    c->asked_member = rng_.Pick(family);
    std::string v = c->asked_member->asked;
    if (rng_.Bernoulli(0.3)) v += " " + c->asked_member->name;
    return v;
  }
  if (slot == "pet") return std::string(p->pet);
  if (slot == "picture_object") {
    if (c->picture) {
      c->asked_object = &rng_.Pick(c->picture->objects);
      return std::string(c->asked_object->name);
    }
    return lexicon();
  }
  return lexicon();
}

std::string Generator::InterviewerText(std::size_t q, Participant* p, Conversation* c,
                                       bool after_topical) {
  const Question& question = cat_.question(q);
  std::string_view base;
  if (question.category == Category::kUnspecified || question.paraphrases.empty()) {
    base = question.paraphrases.empty() ? std::string_view(question.text)
                                        : std::string_view(rng_.Pick(question.paraphrases));
  } else {
    base = rng_.Bernoulli(0.4) ? std::string_view(question.text)
                               : std::string_view(rng_.Pick(question.paraphrases));
  }
  // Fill <slot> placeholders.
  std::string text;
  text.reserve(base.size() + 32);
  for (std::size_t i = 0; i < base.size();) {
    if (base[i] == '<') {
      const std::size_t close = base.find('>', i);
      if (close != std::string_view::npos) {
        text += FillSlot(std::string(base.substr(i + 1, close - i - 1)), p, c);
        i = close + 1;
        continue;
      }
    }
    text.push_back(base[i++]);
  }
  text = Lower(std::move(text));

  // Spoken variation.
  const bool greeting = question.category == Category::kGreetings;
  const bool goodbye = question.category == Category::kGoodbye;
  if (!greeting && !goodbye && text.size() > 2) {
    if (text.back() == '?' && rng_.Bernoulli(0.07) && !text.ends_with("then?")) {
      text.insert(text.size() - 1, " then");
    }
    const bool starts_soft = text.starts_with("so ") || text.starts_with("oh") ||
                             text.starts_with("and ") || text.starts_with("well") ||
                             text.starts_with("okay") || text.starts_with("interesting");
    if (!starts_soft && rng_.Bernoulli(0.28)) {
      static constexpr std::string_view kOpeners[] = {
          "so", "okay", "and", "alright", "um", "okay so", "well", "and so", "now", "so um", "uh"};
      static constexpr bool kComma[] = {false, true,  false, true,  false, false,
                                        true,  false, false, false, false};
      const std::size_t k = rng_.Index(std::size(kOpeners));
      std::string prefix(kOpeners[k]);
      prefix += kComma[k] ? ", " : " ";
      text.insert(0, prefix);
    }
    if (after_topical && question.category != Category::kUnspecified && rng_.Bernoulli(0.12)) {
      static constexpr std::string_view kAcks[] = {
          "oh nice.", "i see.", "mm-hm.", "okay.", "wow.", "that's great.", "oh, okay.", "right."};
      text.insert(0, std::string(rng_.Pick(kAcks)) + " ");
    }
  } else if (goodbye && rng_.Bernoulli(0.3)) {
    text.insert(0, rng_.Bernoulli(0.5) ? "okay, " : "alright, ");
  }
  return text;
}

const Template* Generator::PickTemplate(const std::vector<Template>& pool, const FactMask& mask) {
  scratch_.clear();
  for (std::size_t i = 0; i < pool.size(); ++i)
    if (mask.Covers(pool[i].needs)) scratch_.push_back(i);
  if (scratch_.empty()) return nullptr;
  return &pool[rng_.Pick(scratch_)];
}

const Template* Generator::PickTemplate(const std::vector<const Template*>& pool,
                                        const FactMask& mask,
                                        const std::vector<const Template*>& used) {
  scratch_.clear();
  for (std::size_t i = 0; i < pool.size(); ++i)
    if (mask.Covers(pool[i]->needs) && std::find(used.begin(), used.end(), pool[i]) == used.end())
      scratch_.push_back(i);
  if (scratch_.empty()) return nullptr;
  return pool[rng_.Pick(scratch_)];
}

bool Generator::RepeatStory(int topic, const Conversation* c, Writer* w) {
  // Only what was said in earlier answers on the same topic is retold.
  scratch_.clear();
  for (std::size_t i = 0; i < c->memory.size(); ++i)
    if (c->memory[i].topic == topic && c->memory[i].answer + 1 < c->answers) scratch_.push_back(i);
  if (scratch_.empty()) return false;
  const std::string& said = c->memory[rng_.Pick(scratch_)].text;
  if (rng_.Bernoulli(0.5)) w->Literal("like i said,");
  w->Literal(said);
  return true;
}

std::string Generator::Answer(const Intent& intent, Participant* p, Conversation* c) {
  const IntentSource& src = *intent.src;
  // Expressed impairment for this answer.
  double e = 0.0;
  if (p->label == Label::kMCI) {
    e = p->severity * src.weight * c->day_factor * rng_.LogNormal(0.0, kAnswerImpairmentNoise);
    e = Clamp(e, 0.0, 1.5);
  }
  MarkerRates r;
  r.filler = p->filler * (1.0 + kFillerGain * e) * rng_.LogNormal(0.0, kAnswerRateNoise);
  r.um_share = p->um_share;
  r.pause = p->pause * (1.0 + kPauseGain * e) * rng_.LogNormal(0.0, kAnswerRateNoise);
  r.indefinite =
      std::min(0.85, p->indefinite * rng_.LogNormal(0.0, kAnswerProbNoise) + kIndefiniteGain * e);
  r.pronoun = std::min(0.85, p->pronoun * rng_.LogNormal(0.0, kAnswerProbNoise) + kPronounGain * e);
  r.vague = std::min(0.85, p->vague * rng_.LogNormal(0.0, kAnswerProbNoise) + kVagueGain * e);
  r.repetition = std::min(
      0.5, p->repetition * (1.0 + kRepetitionGain * e) * rng_.LogNormal(0.0, kAnswerRateNoise));
  r.self_correction = std::min(0.3, p->self_correction * (1.0 + kSelfCorrectionGain * e));
  r.syn_alpha = p->syn_alpha * (1.0 + kSynAlphaGain * e);
  r.alt_alpha = 1.0 + kAltSkew * (r.syn_alpha - 1.0);

  double len = src.length * kLengthScale * p->verbosity;
  const double ec = std::min(e, 1.0);
  if (src.recall) {
    len *= 1.0 - kRecallLengthGain * ec;
  } else if (src.weight >= 0.3) {
    len *= 1.0 + kOpenLengthGain * ec;
  }
  int clauses = static_cast<int>(std::lround(rng_.LogNormal(std::log(len), kAnswerLengthNoise)));
  clauses = std::clamp(clauses, 1, 10);

  // Dynamic availability.
  FactMask mask = p->available;
  if (!c->asked_place.empty()) {
    mask.Set(sf::kCondBeen, c->asked_place_been);
    mask.Set(sf::kCondNotBeen, !c->asked_place_been);
  }
  if (c->picture) {
    for (int f : {sf::kPicUnit, sf::kPicObject, sf::kPicUse, sf::kPicYear, sf::kPicYear2,
                  sf::kPicDecade, sf::kPicPlace, sf::kPicPeople})
      mask.Set(f);
    mask.Set(sf::kPicCount, !c->pic_count.empty());
    mask.Set(sf::kCondPreBirth, c->pic_prebirth);
    mask.Set(sf::kCondPostBirth, !c->pic_prebirth);
  }

  std::string text;
  text.reserve(256);
  Writer w(&rng_, &text);
  w.set_rates(r);
  AnswerFacts facts(&rng_, lex, p, c);
  std::string first_clause;
  const int topic =
      intent.follows_previous && c->prev_topical ? c->prev_topical->topic : intent.topic;
  const std::int64_t answer_index = c->answers++;
  auto remember = [&](std::string_view clause) {
    if (clause.empty()) return;
    if (first_clause.empty()) first_clause = std::string(clause);
    if (c->memory.size() < 24) {
      c->memory.push_back({topic, answer_index, std::string(clause)});
    } else {
      auto& slot = c->memory[c->memory_next++ % 24];
      slot.topic = topic;
      slot.answer = answer_index;
      slot.text.assign(clause);
    }
  };
  const double p_tag = kEmptyTagBase + kEmptyTagGain * e;
  const double p_echo = kEchoBase + kEchoGain * e;
  auto clause = [&](const Template* t) {
    facts.ResetClause();
    w.Clause(*t, &facts);
    remember(w.ClauseText());
    if (rng_.Bernoulli(p_echo)) w.Echo();
    if (rng_.Bernoulli(p_tag)) {
      w.EndSentence(',');
      w.Literal(rng_.Pick(lex.clauses.empty_tags));
    }
  };
  auto join = [&]() {
    const double u = rng_.Uniform();
    if (u < 0.5) {
      w.EndSentence('.');
    } else if (u < 0.8) {
      w.EndSentence(',');
      w.Literal(rng_.Pick(lex.clauses.connectives));
    } else {
      w.EndSentence(',');
    }
  };

  if (rng_.Bernoulli(0.15)) w.Literal(rng_.Pick(lex.clauses.openers));

  // Which elaboration pool: follow-ups continue the previous topic.
  const std::vector<const Template*>* more = &intent.more;
  if (intent.follows_previous && intent.more.empty() && c->prev_topical &&
      !c->prev_topical->more.empty())
    more = &c->prev_topical->more;

  bool forgot = false;
  if (src.recall && rng_.Bernoulli(kForgetBase + kForgetGain * e)) {
    forgot = true;
    clause(&rng_.Pick(model_.forget));
    clauses = std::min(clauses, 1 + static_cast<int>(rng_.Index(2)));
  } else {
    const Template* t = PickTemplate(intent.main, mask);
    if (t) clause(t);
  }
  if (intent.src->key == "clarification.say_again" && !c->prev_first_clause.empty()) {
    w.EndSentence(',');
    w.Literal(c->prev_first_clause);
  }

  std::vector<const Template*> used;
  for (int i = 1; i < clauses; ++i) {
    const std::size_t before_size = w.size();
    const int before_words = w.words();
    join();
    if (intent.sets_topic && rng_.Bernoulli(kDriftBase + kDriftGain * e)) {
      const Template* t = PickTemplate(model_.drift, mask);
      if (t) clause(t);
    } else if (rng_.Bernoulli(kStoryRepeatBase + kStoryRepeatGain * e) &&
               RepeatStory(topic, c, &w)) {
      // Retold a clause said earlier in this conversation on the same topic.
    } else if (src.description && rng_.Bernoulli(kEmptyUnitBase + kEmptyUnitGain * e)) {
      clause(&rng_.Pick(model_.empty_units));
    } else {
      const Template* t = PickTemplate(*more, mask, used);
      if (!t && forgot) t = PickTemplate(model_.drift, mask);
      if (!t) {
        w.Truncate(before_size, before_words);
        break;
      }
      used.push_back(t);
      clause(t);
    }
    if (w.words() > kMaxAnswerWords) {
      if (before_words >= kMinAnswerWords) w.Truncate(before_size, before_words);
      break;
    }
  }
  if (w.words() < kMaxAnswerWords - 6 && rng_.Bernoulli(0.12)) {
    w.EndSentence(',');
    w.Literal(rng_.Pick(lex.clauses.closers));
  }
  while (w.words() < kMinAnswerWords) {
    if (!w.empty()) w.EndSentence(',');
    const std::size_t before = w.words();
    facts.ResetClause();
    w.Clause(rng_.Pick(forgot ? model_.forget_tags : model_.tags), &facts);
    if (static_cast<std::size_t>(w.words()) == before) break;
  }
  w.EndSentence('.');

  c->prev_first_clause = first_clause;
  if (intent.sets_topic) c->prev_topical = &intent;
  return text;
}

void Generator::Ask(std::size_t q, Participant* p, Conversation* c, bool after_topical) {
  current_question_ = q;
  std::string question = InterviewerText(q, p, c, after_topical);
  Emit(Speaker::kInterviewer, std::move(question), cat_.question(q).id);
  const Intent& intent = model_.intents[model_.intent_of_question[q]];
  std::string answer = Answer(intent, p, c);
  Emit(Speaker::kParticipant, std::move(answer), {});
  ++turns_;
}

void Generator::FollowUps(int block, Participant* p, Conversation* c, int target) {
  if (turns_ >= target - 1) return;
  const double u = rng_.Uniform();
  if (u < 0.22) {
    if (model_.follow_up[block] != std::string::npos) Ask(model_.follow_up[block], p, c, true);
    return;
  }
  if (u < 0.29 && !model_.confirmations.empty()) {
    std::vector<std::size_t> options;
    if (model_.q_is_that_right != std::string::npos && rng_.Bernoulli(0.4))
      options.push_back(model_.q_is_that_right);
    if (model_.q_went_to_place != std::string::npos && !c->last_place.empty() &&
        (block == kActivityBlock || block == kTravelBlock || block == kSocialBlock))
      options.push_back(model_.q_went_to_place);
    if (model_.q_still_do != std::string::npos &&
        (block == kActivityBlock || block == kHobbiesBlock))
      options.push_back(model_.q_still_do);
    if (model_.q_had_good_time != std::string::npos &&
        (block == kActivityBlock || block == kTravelBlock || block == kSocialBlock ||
         block == kEntertainmentBlock))
      options.push_back(model_.q_had_good_time);
    if (options.empty()) options = model_.confirmations;
    Ask(rng_.Pick(options), p, c, true);
    return;
  }
  if (u < 0.35 && !model_.clarifications.empty()) {
    std::vector<std::size_t> options;
    for (std::size_t q : {model_.q_say_again, model_.q_elaborate, model_.q_what_mean})
      if (q != std::string::npos) options.push_back(q);
    if (model_.q_what_makes != std::string::npos &&
        (block == kPictureBlock || block == kSocialBlock))
      options.push_back(model_.q_what_makes);
    if (model_.q_why_do != std::string::npos && block == kActivityBlock)
      options.push_back(model_.q_why_do);
    if (options.empty()) options = model_.clarifications;
    Ask(rng_.Pick(options), p, c, true);
    return;
  }
  if (u < 0.37 && model_.health != std::string::npos) {
    Ask(model_.health, p, c, true);
    return;
  }
  if (u < 0.39 && model_.general != std::string::npos) Ask(model_.general, p, c, true);
}

void Generator::RunBlock(int block, Participant* p, Conversation* c, int target) {
  const auto& items = model_.blocks[block];
  if (items.empty()) return;
  std::vector<int> chosen;
  std::vector<bool> picked(items.size(), false);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const PlanItem& it = items[i];
    if (it.needs_item >= 0 && !picked[it.needs_item]) continue;
    if (block == kPetsBlock && !p->has_pet &&
        (it.question == model_.q_pet_name || it.question == model_.q_how_long_pet))
      continue;
    if (block == kPictureBlock && it.question == model_.q_how_many_fit && c->picture &&
        c->picture->capacity_hi == 0)
      continue;
    if (rng_.Bernoulli(it.p)) {
      picked[i] = true;
      chosen.push_back(static_cast<int>(i));
    }
  }
  if (chosen.empty()) chosen.push_back(0);
  // Light shuffling: the picture questions after the first are asked in any
  // order; elsewhere neighbours swap with probability 0.25.
  if (block == kPictureBlock && chosen.size() > 2) {
    std::vector<int> rest(chosen.begin() + 1, chosen.end());
    rng_.Shuffle(&rest);
    std::copy(rest.begin(), rest.end(), chosen.begin() + 1);
  } else {
    for (std::size_t i = 1; i + 1 < chosen.size(); ++i)
      if (items[chosen[i + 1]].needs_item < 0 && rng_.Bernoulli(0.25))
        std::swap(chosen[i], chosen[i + 1]);
  }
  // Slot context of earlier blocks does not carry over.
  c->asked_activity.clear();
  c->asked_hobby.clear();
  c->asked_show.clear();
  c->asked_place.clear();
  c->asked_place_been = false;
  c->asked_member = nullptr;
  for (int k : chosen) {
    if (turns_ >= target - 1) return;
    Ask(items[k].question, p, c, true);
    FollowUps(block, p, c, target);
  }
}

int Generator::RunConversation(Participant* p, int index, nlohmann::ordered_json* truth) {
  Conversation c;
  c.day_factor = Clamp(rng_.Normal(1.0, kDayFactorSd), 0.5, 1.5);
  line_.conversation = p->id + "-C" + std::to_string(index + 1);
  line_.turn = 0;
  turns_ = 0;

  // Target number of question turns (greeting and goodbye included).
  const double median = rng_.Bernoulli(kLongConversationShare) ? 75.0 : 37.0;
  const double sigma = median > 50 ? 0.30 : 0.20;
  const int target =
      std::clamp(static_cast<int>(std::lround(rng_.LogNormal(std::log(median), sigma))), 12, 160);

  // Turn 0: greeting; sometimes a second greetings question.
  std::vector<double> gw;
  for (const auto& g : model_.greetings) gw.push_back(g.second);
  const std::size_t first = model_.greetings[rng_.Categorical(gw.data(), gw.size())].first;
  Ask(first, p, &c, false);
  if (rng_.Bernoulli(0.5) && model_.second_greetings.size() > 1) {
    std::size_t second = first;
    while (second == first) second = rng_.Pick(model_.second_greetings);
    Ask(second, p, &c, true);
  }

  // Topic blocks in a varied order.
  std::vector<int> order;
  std::vector<int> rest = {kPictureBlock, kOccupationBlock, kHobbiesBlock,
                           kFamilyBlock,  kTravelBlock,     kEntertainmentBlock,
                           kSocialBlock,  kLivingBlock,     kPetsBlock};
  rng_.Shuffle(&rest);
  const bool tech_first = rng_.Bernoulli(0.75);
  if (tech_first) order.push_back(kTechBlock);
  if (rng_.Bernoulli(0.65)) {
    order.push_back(kActivityBlock);
  } else {
    rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(rng_.Index(3)), kActivityBlock);
  }
  if (!tech_first)
    rest.insert(rest.begin() + static_cast<std::ptrdiff_t>(rng_.Index(rest.size() + 1)),
                kTechBlock);
  order.insert(order.end(), rest.begin(), rest.end());

  for (int round = 0; round < 20 && turns_ < target - 1; ++round) {
    if (round > 0) {
      order = {kPictureBlock,  kOccupationBlock,    kHobbiesBlock, kFamilyBlock, kTravelBlock,
               kActivityBlock, kEntertainmentBlock, kSocialBlock,  kLivingBlock};
      rng_.Shuffle(&order);
    }
    for (int b : order) {
      if (turns_ >= target - 1) break;
      if (b == kPictureBlock) ShowPicture(&rng_, lex, p, &c);
      RunBlock(b, p, &c, target);
    }
  }
  if (model_.scheduling != std::string::npos && rng_.Bernoulli(0.3))
    Ask(model_.scheduling, p, &c, true);
  Ask(model_.goodbye, p, &c, true);

  summary_.conversations += 1;
  summary_.question_turns += turns_;
  if (summary_.min_turns_per_conversation == 0 || turns_ < summary_.min_turns_per_conversation)
    summary_.min_turns_per_conversation = turns_;
  summary_.max_turns_per_conversation = std::max(summary_.max_turns_per_conversation, turns_);
  if (truth) {
    nlohmann::ordered_json j;
    j["id"] = line_.conversation;
    j["question_turns"] = turns_;
    j["day_factor"] = Round4(c.day_factor);
    j["pictures"] = c.pictures;
    truth->push_back(std::move(j));
  }
  return turns_;
}

void Generator::RunParticipant(Participant* p, std::string* truth) {
  MakeParticipant(&rng_, lex, p);
  static constexpr double kConvWeights[] = {0.35, 0.50, 0.15};  // 2, 3, 4 conversations
  const int conversations = 2 + static_cast<int>(rng_.Categorical(kConvWeights));
  line_.participant = p->id;
  nlohmann::ordered_json convs = nlohmann::ordered_json::array();
  for (int k = 0; k < conversations; ++k) RunConversation(p, k, truth ? &convs : nullptr);
  if (!truth) return;

  nlohmann::ordered_json j;
  j["id"] = p->id;
  j["label"] = std::string(LabelName(p->label));
  j["severity"] = Round4(p->severity);
  j["age"] = p->age;
  j["sex"] = p->female ? "female" : "male";
  nlohmann::ordered_json traits;
  traits["verbosity"] = Round4(p->verbosity);
  traits["filler_rate"] = Round4(p->filler);
  traits["um_share"] = Round4(p->um_share);
  traits["pause_rate"] = Round4(p->pause);
  traits["indefinite_prob"] = Round4(p->indefinite);
  traits["pronoun_prob"] = Round4(p->pronoun);
  traits["vague_prob"] = Round4(p->vague);
  traits["repetition_rate"] = Round4(p->repetition);
  traits["self_correction_rate"] = Round4(p->self_correction);
  traits["synonym_alpha"] = Round4(p->syn_alpha);
  j["traits"] = std::move(traits);
  nlohmann::ordered_json facts;
  facts["occupation"] = std::string(p->occupation->lexicon);
  facts["occupation_in_catalogue"] = p->occupation->in_catalogue;
  facts["workplace"] = std::string(p->workplace);
  facts["start_working_year"] = p->start_year;
  facts["start_working_age"] = p->start_age;
  facts["years_worked"] = p->years_worked;
  facts["retire_year"] = p->retire_year;
  facts["spouse"] = p->spouse;
  facts["widowed"] = p->widowed;
  facts["met_year"] = p->met_year;
  facts["met_where"] = std::string(p->met_where);
  facts["married_year"] = p->married_year;
  nlohmann::ordered_json children = nlohmann::ordered_json::array();
  for (const auto& m : p->children) children.push_back(m.name);
  facts["children"] = std::move(children);
  nlohmann::ordered_json grandchildren = nlohmann::ordered_json::array();
  for (const auto& m : p->grandchildren) grandchildren.push_back(m.name);
  facts["grandchildren_named"] = std::move(grandchildren);
  facts["grandchildren_count"] = p->num_grandchildren;
  facts["siblings_count"] = p->num_siblings;
  facts["hometown"] = std::string(p->hometown);
  facts["town"] = std::string(p->town);
  facts["travel_places"] = p->places;
  facts["local_places"] = p->stores;
  facts["activities"] = p->activities;
  nlohmann::ordered_json hobbies = nlohmann::ordered_json::array();
  for (const auto* h : p->hobbies) hobbies.push_back(std::string(h->name));
  facts["hobbies"] = std::move(hobbies);
  nlohmann::ordered_json shows = nlohmann::ordered_json::array();
  for (const auto* s : p->shows) shows.push_back(std::string(s->name));
  facts["shows"] = std::move(shows);
  facts["friends"] = p->friends;
  facts["pet"] = p->has_pet ? std::string(p->pet) + " " + std::string(p->pet_name) : "";
  j["facts"] = std::move(facts);
  j["conversations"] = std::move(convs);
  // Serialised now (indented as an element of "participants") so that no
  // document of the whole cohort is held in memory.
  const std::string text = j.dump(2);
  if (!truth->empty()) truth->append(",\n");
  truth->append("    ");
  for (char ch : text) {
    truth->push_back(ch);
    if (ch == '\n') truth->append("    ");
  }
}

SynthSummary Generator::Run(std::map<std::string, Label>* labels, std::string* truth_people) {
  const int n = options_.participants;
  const int mci = static_cast<int>(std::lround(n * options_.mci_fraction));
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) order[i] = i;
  rng_.Shuffle(&order);
  std::vector<bool> is_mci(static_cast<std::size_t>(n), false);
  for (int i = 0; i < mci; ++i) is_mci[order[i]] = true;

  const int width = std::max(3, static_cast<int>(std::to_string(n).size()));
  summary_.participants = n;
  summary_.mci = mci;
  summary_.nl = n - mci;
  for (int i = 0; i < n; ++i) {
    Participant p;
    const std::string num = std::to_string(i + 1);
    p.id.reserve(static_cast<std::size_t>(width) + 1);
    p.id.push_back('S');
    for (std::size_t k = num.size(); k < static_cast<std::size_t>(width); ++k) p.id.push_back('0');
    p.id.append(num);
    p.label = is_mci[i] ? Label::kMCI : Label::kNL;
    RunParticipant(&p, truth_people);
    if (labels) (*labels)[p.id] = p.label;
  }
  return summary_;
}

Status ValidateOptions(const SynthOptions& o) {
  if (o.participants < 1)
    return Status::InvalidArgument("synthetic cohort: participants must be >= 1, got " +
                                   std::to_string(o.participants));
  if (!(o.mci_fraction >= 0.0 && o.mci_fraction <= 1.0))
    return Status::InvalidArgument("synthetic cohort: mci_fraction must be in [0, 1], got " +
                                   std::to_string(o.mci_fraction));
  return Status::Ok();
}

nlohmann::ordered_json SummaryJson(const SynthSummary& s) {
  nlohmann::ordered_json j;
  j["participants"] = s.participants;
  j["mci"] = s.mci;
  j["nl"] = s.nl;
  j["conversations"] = s.conversations;
  j["question_turns"] = s.question_turns;
  j["lines"] = s.lines;
  j["participant_words"] = s.participant_words;
  j["min_turns_per_conversation"] = s.min_turns_per_conversation;
  j["max_turns_per_conversation"] = s.max_turns_per_conversation;
  return j;
}

// Buffered, fsync'ed writer to a temporary file renamed over the target.
class AtomicStreamFile {
 public:
  explicit AtomicStreamFile(std::string path) : path_(std::move(path)) {
    tmp_ = path_ + ".tmp-" + std::to_string(::getpid());
    fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) error_ = tmp_ + ": cannot create: " + std::strerror(errno);
    buffer_.reserve(kBuffer + 4096);
  }
  ~AtomicStreamFile() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) ::unlink(tmp_.c_str());
  }
  void Append(std::string_view s) {
    if (!error_.empty()) return;
    buffer_.append(s);
    if (buffer_.size() >= kBuffer) Flush();
  }
  Status Commit() {
    Flush();
    if (error_.empty() && ::fsync(fd_) != 0)
      error_ = tmp_ + ": fsync failed: " + std::strerror(errno);
    if (fd_ >= 0 && ::close(fd_) != 0 && error_.empty())
      error_ = tmp_ + ": close failed: " + std::strerror(errno);
    fd_ = -1;
    if (!error_.empty()) return Status::IOError(error_);
    if (::rename(tmp_.c_str(), path_.c_str()) != 0)
      return Status::IOError(path_ + ": rename failed: " + std::strerror(errno));
    committed_ = true;
    return Status::Ok();
  }

 private:
  void Flush() {
    std::size_t off = 0;
    while (error_.empty() && off < buffer_.size()) {
      const ssize_t n = ::write(fd_, buffer_.data() + off, buffer_.size() - off);
      if (n < 0) {
        if (errno == EINTR) continue;
        error_ = tmp_ + ": write failed: " + std::strerror(errno);
        break;
      }
      off += static_cast<std::size_t>(n);
    }
    buffer_.clear();
  }

  static constexpr std::size_t kBuffer = 1 << 20;
  std::string path_, tmp_, error_;
  int fd_ = -1;
  bool committed_ = false;
  std::string buffer_;
};

}  // namespace

Result<SynthSummary> GenerateCohort(const QuestionCatalogue& catalogue, const SynthOptions& options,
                                    const std::function<void(const TranscriptLine&)>& on_line,
                                    std::map<std::string, Label>* labels, std::string* truth_json) {
  SCREENER_RETURN_IF_ERROR(ValidateOptions(options));
  if (catalogue.size() == 0)
    return Status::InvalidArgument("synthetic cohort: the catalogue is empty");
  SCREENER_ASSIGN_OR_RETURN(Model model, BuildModel(catalogue));
  if (labels) labels->clear();
  std::string people;
  Generator gen(model, options, on_line);
  SynthSummary summary = gen.Run(labels, truth_json ? &people : nullptr);
  if (truth_json) {
    nlohmann::ordered_json truth;
    truth["format"] = "screener-synthetic-truth";
    truth["generator_version"] = kSyntheticCohortVersion;
    truth["note"] =
        "Generation parameters and latent traits of the synthetic cohort, for auditing the "
        "generator only. Learning code must never read this file.";
    nlohmann::ordered_json opts;
    opts["seed"] = options.seed;
    opts["participants"] = options.participants;
    opts["mci_fraction"] = options.mci_fraction;
    opts["with_question_ids"] = options.with_question_ids;
    truth["options"] = std::move(opts);
    truth["catalogue_sha256"] = catalogue.content_hash();
    truth["reference_year"] = kReferenceYear;
    truth["summary"] = SummaryJson(summary);
    // Same layout as dump(2) of the whole document with "participants" last.
    *truth_json = truth.dump(2);
    truth_json->resize(truth_json->size() - 2);  // "\n}"
    truth_json->append(",\n  \"participants\": [\n");
    truth_json->append(people);
    truth_json->append("\n  ]\n}\n");
  }
  return summary;
}

Result<SynthSummary> WriteSyntheticCohort(const QuestionCatalogue& catalogue,
                                          const SynthOptions& options, const std::string& dir) {
  SCREENER_RETURN_IF_ERROR(ValidateOptions(options));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create directory: " + ec.message());
  AtomicStreamFile transcripts(dir + "/transcripts.jsonl");
  std::string line;
  std::map<std::string, Label> labels;
  std::string truth;
  auto summary = GenerateCohort(
      catalogue, options,
      [&](const TranscriptLine& l) {
        line = FormatTranscriptLine(l);
        line.push_back('\n');
        transcripts.Append(line);
      },
      &labels, &truth);
  if (!summary.ok()) return summary.status();
  SCREENER_RETURN_IF_ERROR(transcripts.Commit());
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(dir + "/labels.csv", FormatLabels(labels)));
  SCREENER_RETURN_IF_ERROR(WriteFileAtomically(dir + "/truth.json", truth));
  return summary;
}

}  // namespace screener
