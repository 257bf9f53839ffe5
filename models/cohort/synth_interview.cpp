#include "models/cohort/synth_interview.h"

#include <algorithm>
#include <cmath>

namespace screener::synth {
namespace {

namespace sf = synth;  // fact ids
using VC = ValueClass;

// Shifts per unit of expressed impairment e = severity x question weight x
// day factor x answer noise (0 for NL). Multiplicative gains apply as
// rate x (1 + gain x e); additive ones as rate + gain x e. Every number here
// is documented in docs/synthetic-cohort.md; change both together and bump
// kSyntheticCohortVersion.
constexpr double kFillerGain = 0.8;          // multiplicative
constexpr double kPauseGain = 1.5;           // multiplicative
constexpr double kRepetitionGain = 1.5;      // multiplicative
constexpr double kSelfCorrectionGain = 2.0;  // multiplicative (direction UNVERIFIED)
constexpr double kSynAlphaGain = 0.50;       // multiplicative (weak, as in MCI studies)
constexpr double kAltSkew = 0.8;             // phrasing choices follow the vocabulary skew
constexpr double kIndefiniteGain = 0.08;     // additive probability
constexpr double kPronounGain = 0.15;        // additive probability
constexpr double kVagueGain = 0.15;          // additive probability (direction UNVERIFIED)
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
constexpr std::size_t kMemory = 24;  // clauses a conversation remembers for retelling

std::string Lower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

std::string DecadeWords(int year) {
  static constexpr std::string_view kDecades[] = {"",         "teens",   "twenties", "thirties",
                                                  "forties",  "fifties", "sixties",  "seventies",
                                                  "eighties", "nineties"};
  const int d = (year % 100) / 10;
  std::string out = "the ";
  if (year < 1900) out += NumberWords(year / 100) + " ";
  if (d == 0) return out + "turn of the century";
  out += kDecades[d];
  return out;
}

// FactSource for one answer: binds values per clause so that {child} and
// {child_rel} in one clause are the same person.
class AnswerFacts : public FactSource {
 public:
  AnswerFacts(Rng* rng, const Lexicon& lex, Participant* p, Conversation* c)
      : rng_(rng), lex_(lex), p_(*p), c_(*c) {}

  void ResetClause() {
    child_ = grandchild_ = sibling_ = friend_ = store_ = place_ = hobby_ = show_ = task_ = -1;
    member_ = nullptr;
  }

  FactValue Get(int fact) override {
    if (fact <= sf::kGradYear) return WorkFact(fact);
    if (fact <= sf::kSpouseDeathYear) return SpouseFact(fact);
    if (fact <= sf::kMemberTown) return FamilyFact(fact);
    if (fact <= sf::kMealPlace) return PlaceFact(fact);
    if (fact <= sf::kFood) return DailyFact(fact);
    if (fact <= sf::kShowPlot) return HobbyOrShowFact(fact);
    if (fact <= sf::kAge) return InterestFact(fact);
    if (fact <= sf::kTechProblem) return ContextFact(fact);
    if (fact <= sf::kPicPeople) return PictureFact(fact);
    return {};  // conditions emit nothing
  }

  std::string_view Distractor(int fact) override;

 private:
  FactValue WorkFact(int fact);
  FactValue SpouseFact(int fact);
  FactValue FamilyFact(int fact);
  FactValue PlaceFact(int fact);
  FactValue DailyFact(int fact);
  FactValue HobbyOrShowFact(int fact);
  FactValue InterestFact(int fact);
  FactValue ContextFact(int fact);
  FactValue PictureFact(int fact);
  FactValue TravelPlace();
  FactValue TripYear();
  FactValue HobbyDetail();
  FactValue ShowPlot();
  std::string_view WrongYear(int fact);
  std::string_view WrongCount(int fact);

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
  const PictureObject& Object() {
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
  int Bind(int* slot, std::size_t n) {
    if (*slot < 0) *slot = static_cast<int>(rng_->Index(n));
    return *slot;
  }
  std::string_view Scratch(std::string s) {
    std::string& slot = scratch_[scratch_next_++ % kScratch];
    slot = std::move(s);
    return slot;
  }

  static constexpr int kScratch = 8;
  Rng* rng_;
  const Lexicon& lex_;
  const Participant& p_;
  Conversation& c_;
  int child_ = -1, grandchild_ = -1, sibling_ = -1, friend_ = -1, store_ = -1, place_ = -1,
      hobby_ = -1, show_ = -1, task_ = -1;
  const Member* member_ = nullptr;
  std::string scratch_[kScratch];
  int scratch_next_ = 0;
};

FactValue AnswerFacts::WorkFact(int fact) {
  switch (fact) {
    case sf::kJob:
      return {p_.occupation->job, VC::kPlain};
    case sf::kWorkplace:
      return {p_.workplace, VC::kPlace};
    case sf::kTask:
      return {p_.occupation->tasks[Bind(&task_, p_.occupation->tasks.size())], VC::kDoing};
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
    default:  // kGradYear
      return {p_.w_grad_year, VC::kYear};
  }
}

FactValue AnswerFacts::SpouseFact(int fact) {
  switch (fact) {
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
    default:  // kSpouseDeathYear
      return {p_.w_death_year, VC::kYear};
  }
}

FactValue AnswerFacts::FamilyFact(int fact) {
  switch (fact) {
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
    default:  // kMemberTown
      return {TheMember().town, VC::kPlace};
  }
}

FactValue AnswerFacts::TravelPlace() {
  if (c_.asked_place_been && !c_.asked_place.empty()) {
    c_.last_place = c_.asked_place;
    return {c_.asked_place, VC::kPlace};
  }
  const int k = Bind(&place_, p_.places.size());
  c_.last_place = p_.places[k];
  c_.last_travel = c_.last_place;
  return {p_.places[k], VC::kPlace};
}

// The year of the trip talked about (the bound place), else of any trip.
FactValue AnswerFacts::TripYear() {
  int k = place_;
  if (k < 0) {
    k = static_cast<int>(rng_->Index(p_.places.size()));
    if (c_.asked_place_been) {
      auto it = std::find(p_.places.begin(), p_.places.end(), c_.asked_place);
      if (it != p_.places.end()) k = static_cast<int>(it - p_.places.begin());
    }
  }
  return {Scratch(YearWords(p_.trip_years[k])), VC::kYear};
}

FactValue AnswerFacts::PlaceFact(int fact) {
  switch (fact) {
    case sf::kHometown:
      return {p_.hometown, VC::kPlace};
    case sf::kTown:
      return {p_.town, VC::kPlace};
    case sf::kYearsHere:
      return {p_.w_years_here, VC::kCount};
    case sf::kMovedYear:
      return {p_.w_moved_year, VC::kYear};
    case sf::kPlace:
      return TravelPlace();
    case sf::kAskedPlace:
      if (c_.asked_place.empty()) return TravelPlace();
      return {c_.asked_place, VC::kPlace};
    case sf::kTripYear:
      return TripYear();
    case sf::kTripDays:
      return {Scratch(NumberWords(rng_->Int(3, 21))), VC::kCount};
    case sf::kStore: {
      const int k = Bind(&store_, p_.stores.size());
      c_.last_place = p_.stores[k];
      return {p_.stores[k], VC::kPlace};
    }
    default:  // kMealPlace
      return {rng_->Pick(lex_.words.meal_places), VC::kPlace};
  }
}

FactValue AnswerFacts::DailyFact(int fact) {
  switch (fact) {
    case sf::kFriend: {
      const int k = Bind(&friend_, p_.friends.size());
      return {p_.friends[k], VC::kPerson, p_.friend_female[k]};
    }
    case sf::kWeekday:
      return {rng_->Pick(lex_.words.weekdays), VC::kWhen};
    case sf::kDuration:
      return {rng_->Pick(lex_.words.durations), VC::kDuration};
    case sf::kClock:
      return {rng_->Pick(lex_.words.clocks), VC::kClock};
    case sf::kActivity:
      if (!c_.asked_activity.empty()) return {c_.asked_activity, VC::kActivity};
      c_.last_activity = rng_->Pick(p_.activities);
      return {c_.last_activity, VC::kActivity};
    default:  // kFood
      return {rng_->Pick(p_.foods), VC::kThing};
  }
}

FactValue AnswerFacts::HobbyDetail() {
  const Hobby* h = nullptr;
  if (!c_.asked_hobby.empty()) {
    for (const auto& x : lex_.hobbies)
      if (x.name == c_.asked_hobby) h = &x;
    if (!h) return {"a little bit of everything", VC::kThing};
  } else {
    h = p_.hobbies[Bind(&hobby_, p_.hobbies.size())];
  }
  return {rng_->Pick(h->details), VC::kThing};
}

FactValue AnswerFacts::ShowPlot() {
  std::string_view name = !c_.asked_show.empty()
                              ? std::string_view(c_.asked_show)
                              : (!c_.last_show.empty() ? std::string_view(c_.last_show) : "");
  for (const auto& s : lex_.shows)
    if (s.name == name) return {s.plot, VC::kPlain};
  if (name.empty()) return {p_.shows[Bind(&show_, p_.shows.size())]->plot, VC::kPlain};
  return {"all kinds of things, you know, the usual", VC::kPlain};
}

FactValue AnswerFacts::HobbyOrShowFact(int fact) {
  switch (fact) {
    case sf::kHobby: {
      if (!c_.asked_hobby.empty()) return {c_.asked_hobby, VC::kThing};
      const Hobby* h = p_.hobbies[Bind(&hobby_, p_.hobbies.size())];
      c_.last_hobby = h->name;
      return {h->name, VC::kThing};
    }
    case sf::kHobby2: {
      const int first = hobby_ < 0 ? 0 : hobby_;
      return {p_.hobbies[(first + 1) % p_.hobbies.size()]->name, VC::kThing};
    }
    case sf::kHobbyDetail:
      return HobbyDetail();
    case sf::kHobbyYears:
      return {p_.w_hobby_years, VC::kCount};
    case sf::kShow: {
      if (!c_.asked_show.empty()) return {c_.asked_show, VC::kThing};
      const Show* s = p_.shows[Bind(&show_, p_.shows.size())];
      c_.last_show = s->name;
      return {s->name, VC::kThing};
    }
    default:  // kShowPlot
      return ShowPlot();
  }
}

FactValue AnswerFacts::InterestFact(int fact) {
  switch (fact) {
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
    default:  // kAge
      return {p_.w_age, VC::kPlain};
  }
}

FactValue AnswerFacts::ContextFact(int fact) {
  auto or_default = [](const std::string& v, std::string_view d) {
    return v.empty() ? d : std::string_view(v);
  };
  switch (fact) {
    case sf::kSocialTopic:
      return {or_default(c_.social_topic, "all that"), VC::kThing};
    case sf::kNewTech:
      return {or_default(c_.new_tech, "the computer"), VC::kThing};
    default:  // kTechProblem
      return {or_default(c_.tech_problem, "the picture"), VC::kThing};
  }
}

FactValue AnswerFacts::PictureFact(int fact) {
  switch (fact) {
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
    default:  // kPicPeople
      return {c_.pic_people, VC::kPlain};
  }
}

// A year off by one to four.
std::string_view AnswerFacts::WrongYear(int fact) {
  int year = fact == sf::kStartYear    ? p_.start_year
             : fact == sf::kRetireYear ? p_.retire_year
             : fact == sf::kMetYear    ? p_.met_year
             : fact == sf::kGradYear   ? p_.grad_year
             : fact == sf::kMovedYear  ? p_.moved_year
                                       : p_.married_year;
  year += rng_->Bernoulli(0.5) ? rng_->Int(1, 4) : -rng_->Int(1, 4);
  return Scratch(YearWords(year));
}

// A count or age one to three too high.
std::string_view AnswerFacts::WrongCount(int fact) {
  const int n = fact == sf::kYearsWorked ? p_.years_worked
                : fact == sf::kStartAge  ? p_.start_age
                : fact == sf::kMetAge    ? p_.met_age
                                         : std::max(2, kReferenceYear - p_.moved_year);
  return Scratch(NumberWords(n + rng_->Int(1, 3)));
}

std::string_view AnswerFacts::Distractor(int fact) {
  switch (fact) {
    case sf::kStartYear:
    case sf::kRetireYear:
    case sf::kMetYear:
    case sf::kMarriedYear:
    case sf::kMovedYear:
    case sf::kGradYear:
      return WrongYear(fact);
    case sf::kYearsWorked:
    case sf::kYearsHere:
    case sf::kStartAge:
    case sf::kMetAge:
      return WrongCount(fact);
    case sf::kWeekday:
      return rng_->Pick(lex_.words.weekdays);
    case sf::kStore:
      return rng_->Pick(lex_.words.stores);
    case sf::kPlace:
      return rng_->Pick(lex_.words.travel_places);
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

}  // namespace

double DrawDayFactor(Rng* rng) { return Clamp(rng->Normal(1.0, kDayFactorSd), 0.5, 1.5); }

void ShowPicture(Rng* rng, const Lexicon& lex, Participant* p, Conversation* c) {
  const auto& pics = lex.pictures;
  std::vector<const Picture*> fresh;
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
  c->pic_year = YearWords(rounded);
  c->pic_year2 = YearWords(rounded + 10 * rng->Int(1, 3));
  c->pic_decade = DecadeWords(year);
  c->pic_prebirth = year < p->birth_year;
  if (c->picture->capacity_hi > 0) {
    int n = rng->Int(c->picture->capacity_lo, c->picture->capacity_hi);
    if (n > 20) n -= n % 10;
    c->pic_count = NumberWords(n);
  } else {
    c->pic_count.clear();
  }
  c->pic_place = rng->Pick(c->picture->places);
  c->pic_people = rng->Pick(c->picture->people);
  c->asked_object = nullptr;
}

// ---------------------------------------------------------------------------
// Interviewer lines
// ---------------------------------------------------------------------------
std::string Interview::SlotLexicon(const std::string& slot) {
  auto it = model_.slot_values.find(slot);
  if (it == model_.slot_values.end() || it->second->empty()) return "that";
  return rng_.Pick(*it->second);
}

std::string Interview::FillActivity(Participant* p, Conversation* c) {
  std::string v;
  if (!c->last_activity.empty() && rng_.Bernoulli(0.6)) {
    v = c->last_activity;
  } else if (rng_.Bernoulli(0.6)) {
    v = rng_.Pick(p->activities);
  } else {
    v = SlotLexicon("activity");
  }
  return c->asked_activity = v;
}

std::string Interview::FillHobby(Participant* p, Conversation* c) {
  std::string v;
  if (!c->last_hobby.empty() && rng_.Bernoulli(0.5)) {
    v = c->last_hobby;
  } else if (rng_.Bernoulli(0.85)) {
    v = rng_.Pick(p->hobbies)->name;
  } else {
    v = SlotLexicon("hobby");
  }
  return c->asked_hobby = v;
}

std::string Interview::FillShow(Participant* p, Conversation* c) {
  std::string v;
  if (!c->last_show.empty() && rng_.Bernoulli(0.5)) {
    v = c->last_show;
  } else if (rng_.Bernoulli(0.6)) {
    v = rng_.Pick(p->shows)->name;
  } else {
    v = SlotLexicon("show");
  }
  return c->asked_show = v;
}

std::string Interview::FillPlace(Participant* p, Conversation* c) {
  std::string v;
  const bool confirming = current_question_ == model_.q.went_to_place;
  if (confirming && !c->last_place.empty()) {
    v = c->last_place;  // "oh, so you went to <the place just mentioned>?"
  } else if (!confirming && !c->last_travel.empty() && rng_.Bernoulli(0.4)) {
    v = c->last_travel;
  } else if (confirming || rng_.Bernoulli(0.5)) {
    v = rng_.Pick(p->places);
  } else {
    // A catalogue place that is not a local errand (a trip destination).
    const auto& locals = lex_.words.stores;
    for (int attempt = 0; attempt < 8; ++attempt) {
      v = SlotLexicon("place");
      if (std::find(locals.begin(), locals.end(), v) == locals.end() && v != "the casino") break;
    }
  }
  c->asked_place = v;
  c->asked_place_been = std::find(p->places.begin(), p->places.end(), v) != p->places.end() ||
                        std::find(p->stores.begin(), p->stores.end(), v) != p->stores.end() ||
                        v == c->last_place;
  return v;
}

std::string Interview::FillFamilyMember(Participant* p, Conversation* c) {
  std::vector<const Member*> family;
  for (const auto& m : p->children) family.push_back(&m);
  for (const auto& m : p->grandchildren) family.push_back(&m);
  for (const auto& m : p->siblings) family.push_back(&m);
  if (family.empty()) {
    Member& g = c->generic_member;
    g = Member();
    g.female = rng_.Bernoulli(0.5);
    g.name = rng_.Pick(g.female ? lex_.words.female_names : lex_.words.male_names);
    g.rel = g.female ? "my cousin" : "my nephew";
    g.asked = g.female ? "your cousin" : "your nephew";
    g.town = rng_.Pick(lex_.words.child_towns);
    c->asked_member = &g;
    return g.asked;
  }
  c->asked_member = rng_.Pick(family);
  std::string v = c->asked_member->asked;
  if (rng_.Bernoulli(0.3)) v += " " + c->asked_member->name;
  return v;
}

std::string Interview::FillSlot(const std::string& slot, Participant* p, Conversation* c) {
  if (slot == "activity") return FillActivity(p, c);
  if (slot == "social_topic") return c->social_topic = SlotLexicon(slot);
  if (slot == "new_tech") return c->new_tech = SlotLexicon(slot);
  if (slot == "tech_problem") return c->tech_problem = SlotLexicon(slot);
  if (slot == "occupation") return rng_.Bernoulli(0.9) ? p->occupation->lexicon : SlotLexicon(slot);
  if (slot == "hobby") return FillHobby(p, c);
  if (slot == "so") {
    std::string v = p->widowed && rng_.Bernoulli(0.5) ? "your late " : "your ";
    v += p->spouse_female ? "wife" : "husband";
    if (rng_.Bernoulli(0.25)) v += " " + p->spouse;
    return v;
  }
  if (slot == "show") return FillShow(p, c);
  if (slot == "place") return FillPlace(p, c);
  if (slot == "family_member") return FillFamilyMember(p, c);
  if (slot == "pet") return std::string(p->pet);
  if (slot == "picture_object" && c->picture) {
    c->asked_object = &rng_.Pick(c->picture->objects);
    return c->asked_object->name;
  }
  return SlotLexicon(slot);
}

// Canonical text (0.4) or a paraphrase; unspecified entries always use an
// example comment.
std::string_view Interview::BaseText(const screener::Question& question) {
  if (question.category == Category::kUnspecified || question.paraphrases.empty())
    return question.paraphrases.empty() ? std::string_view(question.text)
                                        : std::string_view(rng_.Pick(question.paraphrases));
  return rng_.Bernoulli(0.4) ? std::string_view(question.text)
                             : std::string_view(rng_.Pick(question.paraphrases));
}

void Interview::SpokenVariation(const screener::Question& question, bool after_topical,
                                std::string* text) {
  const bool greeting = question.category == Category::kGreetings;
  const bool goodbye = question.category == Category::kGoodbye;
  if (goodbye || greeting || text->size() <= 2) {
    if (goodbye && rng_.Bernoulli(0.3))
      text->insert(0, rng_.Bernoulli(0.5) ? "okay, " : "alright, ");
    return;
  }
  if (text->back() == '?' && rng_.Bernoulli(0.07) && !text->ends_with("then?"))
    text->insert(text->size() - 1, " then");
  const bool starts_soft = text->starts_with("so ") || text->starts_with("oh") ||
                           text->starts_with("and ") || text->starts_with("well") ||
                           text->starts_with("okay") || text->starts_with("interesting");
  if (!starts_soft && rng_.Bernoulli(0.28)) {
    static constexpr std::string_view kOpeners[] = {
        "so", "okay", "and", "alright", "um", "okay so", "well", "and so", "now", "so um", "uh"};
    static constexpr bool kComma[] = {false, true,  false, true,  false, false,
                                      true,  false, false, false, false};
    const std::size_t k = rng_.Index(std::size(kOpeners));
    text->insert(0, std::string(kOpeners[k]) + (kComma[k] ? ", " : " "));
  }
  if (after_topical && question.category != Category::kUnspecified && rng_.Bernoulli(0.12)) {
    static constexpr std::string_view kAcks[] = {
        "oh nice.", "i see.", "mm-hm.", "okay.", "wow.", "that's great.", "oh, okay.", "right."};
    text->insert(0, std::string(rng_.Pick(kAcks)) + " ");
  }
}

std::string Interview::Question(std::size_t q, Participant* p, Conversation* c,
                                bool after_topical) {
  current_question_ = q;
  const screener::Question& question = model_.cat->question(q);
  const std::string_view base = BaseText(question);
  std::string text;
  text.reserve(base.size() + 32);
  for (std::size_t i = 0; i < base.size();) {
    const std::size_t close = base[i] == '<' ? base.find('>', i) : std::string_view::npos;
    if (close != std::string_view::npos) {
      text += FillSlot(std::string(base.substr(i + 1, close - i - 1)), p, c);
      i = close + 1;
    } else {
      text.push_back(base[i++]);
    }
  }
  text = Lower(std::move(text));
  SpokenVariation(question, after_topical, &text);
  return text;
}

// ---------------------------------------------------------------------------
// Answers
// ---------------------------------------------------------------------------
const Template* Interview::PickTemplate(const std::vector<Template>& pool, const FactMask& mask) {
  scratch_.clear();
  for (std::size_t i = 0; i < pool.size(); ++i)
    if (mask.Covers(pool[i].needs)) scratch_.push_back(i);
  if (scratch_.empty()) return nullptr;
  return &pool[rng_.Pick(scratch_)];
}

const Template* Interview::PickTemplate(const std::vector<const Template*>& pool,
                                        const FactMask& mask,
                                        const std::vector<const Template*>& used) {
  scratch_.clear();
  for (std::size_t i = 0; i < pool.size(); ++i)
    if (mask.Covers(pool[i]->needs) && std::find(used.begin(), used.end(), pool[i]) == used.end())
      scratch_.push_back(i);
  if (scratch_.empty()) return nullptr;
  return pool[rng_.Pick(scratch_)];
}

bool Interview::RepeatStory(int topic, const Conversation* c, Writer* w) {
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

// Builds one answer: marker rates and length from the expressed impairment,
// then an opening clause, elaborations, a closer and padding.
class AnswerBuilder {
 public:
  AnswerBuilder(Interview* iv, const Intent& intent, Participant* p, Conversation* c)
      : iv_(*iv),
        rng_(iv->rng_),
        intent_(intent),
        weight_(iv->model_.Weight(intent, iv->profile_)),
        p_(*p),
        c_(*c),
        w_(&rng_, &text_),
        facts_(&rng_, iv->lex_, p, c) {}

  std::string Build();

 private:
  void DrawRates();
  int DrawClauseCount();
  void SetMask();
  void Remember(std::string_view clause);
  void Clause(const Template* t);
  void Join();
  int Open(int clauses);
  bool Elaborate(const std::vector<const Template*>& more, std::vector<const Template*>* used);
  void Close();

  Interview& iv_;
  Rng& rng_;
  const Intent& intent_;
  const double weight_;  // diagnostic weight under the interview's yield profile
  Participant& p_;
  Conversation& c_;
  std::string text_;
  Writer w_;
  AnswerFacts facts_;
  double e_ = 0.0;  // expressed impairment
  FactMask mask_;
  std::string first_clause_;
  int topic_ = 0;
  std::int64_t answer_index_ = 0;
  bool forgot_ = false;
};

void AnswerBuilder::DrawRates() {
  if (p_.label == Label::kMCI) {
    e_ = p_.severity * weight_ * c_.day_factor * rng_.LogNormal(0.0, kAnswerImpairmentNoise);
    e_ = Clamp(e_, 0.0, 1.5);
  }
  MarkerRates r;
  r.filler = p_.filler * (1.0 + kFillerGain * e_) * rng_.LogNormal(0.0, kAnswerRateNoise);
  r.um_share = p_.um_share;
  r.pause = p_.pause * (1.0 + kPauseGain * e_) * rng_.LogNormal(0.0, kAnswerRateNoise);
  r.indefinite =
      std::min(0.85, p_.indefinite * rng_.LogNormal(0.0, kAnswerProbNoise) + kIndefiniteGain * e_);
  r.pronoun =
      std::min(0.85, p_.pronoun * rng_.LogNormal(0.0, kAnswerProbNoise) + kPronounGain * e_);
  r.vague = std::min(0.85, p_.vague * rng_.LogNormal(0.0, kAnswerProbNoise) + kVagueGain * e_);
  r.repetition = std::min(
      0.5, p_.repetition * (1.0 + kRepetitionGain * e_) * rng_.LogNormal(0.0, kAnswerRateNoise));
  r.self_correction = std::min(0.3, p_.self_correction * (1.0 + kSelfCorrectionGain * e_));
  r.syn_alpha = p_.syn_alpha * (1.0 + kSynAlphaGain * e_);
  r.alt_alpha = 1.0 + kAltSkew * (r.syn_alpha - 1.0);
  w_.set_rates(r);
}

int AnswerBuilder::DrawClauseCount() {
  double len = intent_.src->length * kLengthScale * p_.verbosity;
  const double ec = std::min(e_, 1.0);
  if (intent_.src->recall) {
    len *= 1.0 - kRecallLengthGain * ec;
  } else if (weight_ >= 0.3) {
    len *= 1.0 + kOpenLengthGain * ec;
  }
  const int clauses =
      static_cast<int>(std::lround(rng_.LogNormal(std::log(len), kAnswerLengthNoise)));
  return std::clamp(clauses, 1, 10);
}

// The facts available in this answer: the participant's, plus the asked
// place's and the picture's.
void AnswerBuilder::SetMask() {
  mask_ = p_.available;
  if (!c_.asked_place.empty()) {
    mask_.Set(sf::kCondBeen, c_.asked_place_been);
    mask_.Set(sf::kCondNotBeen, !c_.asked_place_been);
  }
  if (!c_.picture) return;
  for (int f : {sf::kPicUnit, sf::kPicObject, sf::kPicUse, sf::kPicYear, sf::kPicYear2,
                sf::kPicDecade, sf::kPicPlace, sf::kPicPeople})
    mask_.Set(f);
  mask_.Set(sf::kPicCount, !c_.pic_count.empty());
  mask_.Set(sf::kCondPreBirth, c_.pic_prebirth);
  mask_.Set(sf::kCondPostBirth, !c_.pic_prebirth);
}

void AnswerBuilder::Remember(std::string_view clause) {
  if (clause.empty()) return;
  if (first_clause_.empty()) first_clause_ = std::string(clause);
  if (c_.memory.size() < kMemory) {
    c_.memory.push_back({topic_, answer_index_, std::string(clause)});
    return;
  }
  auto& slot = c_.memory[c_.memory_next++ % kMemory];
  slot.topic = topic_;
  slot.answer = answer_index_;
  slot.text.assign(clause);
}

void AnswerBuilder::Clause(const Template* t) {
  facts_.ResetClause();
  w_.Clause(*t, &facts_);
  Remember(w_.ClauseText());
  if (rng_.Bernoulli(kEchoBase + kEchoGain * e_)) w_.Echo();
  if (rng_.Bernoulli(kEmptyTagBase + kEmptyTagGain * e_)) {
    w_.EndSentence(',');
    w_.Literal(rng_.Pick(iv_.lex_.clauses.empty_tags));
  }
}

void AnswerBuilder::Join() {
  const double u = rng_.Uniform();
  if (u < 0.5) {
    w_.EndSentence('.');
  } else if (u < 0.8) {
    w_.EndSentence(',');
    w_.Literal(rng_.Pick(iv_.lex_.clauses.connectives));
  } else {
    w_.EndSentence(',');
  }
}

// The opening clause (or forgetting, which shortens the answer); returns the
// clause count left.
int AnswerBuilder::Open(int clauses) {
  if (intent_.src->recall && rng_.Bernoulli(kForgetBase + kForgetGain * e_)) {
    forgot_ = true;
    Clause(&rng_.Pick(iv_.model_.forget));
    clauses = std::min(clauses, 1 + static_cast<int>(rng_.Index(2)));
  } else if (const Template* t = iv_.PickTemplate(intent_.main, mask_)) {
    Clause(t);
  }
  if (intent_.src->key == "clarification.say_again" && !c_.prev_first_clause.empty()) {
    w_.EndSentence(',');
    w_.Literal(c_.prev_first_clause);
  }
  return clauses;
}

// One more clause: a digression, a retold story, an empty picture unit or an
// elaboration; false when the answer is complete.
bool AnswerBuilder::Elaborate(const std::vector<const Template*>& more,
                              std::vector<const Template*>* used) {
  const std::size_t before_size = w_.size();
  const int before_words = w_.words();
  Join();
  if (intent_.sets_topic && rng_.Bernoulli(kDriftBase + kDriftGain * e_)) {
    if (const Template* t = iv_.PickTemplate(iv_.model_.drift, mask_)) Clause(t);
  } else if (rng_.Bernoulli(kStoryRepeatBase + kStoryRepeatGain * e_) &&
             iv_.RepeatStory(topic_, &c_, &w_)) {
    // Retold a clause said earlier in this conversation on the same topic.
  } else if (intent_.src->description && rng_.Bernoulli(kEmptyUnitBase + kEmptyUnitGain * e_)) {
    Clause(&rng_.Pick(iv_.model_.empty_units));
  } else {
    const Template* t = iv_.PickTemplate(more, mask_, *used);
    if (!t && forgot_) t = iv_.PickTemplate(iv_.model_.drift, mask_);
    if (!t) {
      w_.Truncate(before_size, before_words);
      return false;
    }
    used->push_back(t);
    Clause(t);
  }
  if (w_.words() <= kMaxAnswerWords) return true;
  if (before_words >= kMinAnswerWords) w_.Truncate(before_size, before_words);
  return false;
}

// A closer, then padding of very short answers.
void AnswerBuilder::Close() {
  if (w_.words() < kMaxAnswerWords - 6 && rng_.Bernoulli(0.12)) {
    w_.EndSentence(',');
    w_.Literal(rng_.Pick(iv_.lex_.clauses.closers));
  }
  while (w_.words() < kMinAnswerWords) {
    if (!w_.empty()) w_.EndSentence(',');
    const std::size_t before = w_.words();
    facts_.ResetClause();
    w_.Clause(rng_.Pick(forgot_ ? iv_.model_.forget_tags : iv_.model_.tags), &facts_);
    if (static_cast<std::size_t>(w_.words()) == before) break;
  }
  w_.EndSentence('.');
}

std::string AnswerBuilder::Build() {
  DrawRates();
  int clauses = DrawClauseCount();
  SetMask();
  text_.reserve(256);
  topic_ = intent_.follows_previous && c_.prev_topical ? c_.prev_topical->topic : intent_.topic;
  answer_index_ = c_.answers++;
  if (rng_.Bernoulli(0.15)) w_.Literal(rng_.Pick(iv_.lex_.clauses.openers));
  // Which elaboration pool: follow-ups continue the previous topic.
  const std::vector<const Template*>* more = &intent_.more;
  if (intent_.follows_previous && intent_.more.empty() && c_.prev_topical &&
      !c_.prev_topical->more.empty())
    more = &c_.prev_topical->more;
  clauses = Open(clauses);
  std::vector<const Template*> used;
  for (int i = 1; i < clauses; ++i)
    if (!Elaborate(*more, &used)) break;
  Close();
  c_.prev_first_clause = first_clause_;
  if (intent_.sets_topic) c_.prev_topical = &intent_;
  return std::move(text_);
}

std::string Interview::Answer(std::size_t q, Participant* p, Conversation* c) {
  AnswerBuilder builder(this, model_.IntentOf(q), p, c);
  return builder.Build();
}

}  // namespace screener::synth
