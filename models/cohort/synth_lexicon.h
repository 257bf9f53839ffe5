// Private to the synthetic cohort generator: the fact ids used by answer
// templates, the word lists personal facts are drawn from, and the answer
// templates per question (intents). The model is documented in
// docs/synthetic-cohort.md; changing anything here changes the output, so
// bump kSyntheticCohortVersion.
#pragma once

#include <string_view>
#include <vector>

namespace screener::synth {

// Facts and conditions a template can use ({name} / {?name}).
enum Fact : int {
  // Occupation.
  kJob,          // "a teacher"
  kWorkplace,    // "lincoln elementary" (place; written {at workplace})
  kTask,         // "grading papers" (thing)
  kFirstJob,     // "the soda fountain" (place)
  kWage,         // "fifty cents an hour" (money)
  kStartAge,     // age words
  kStartYear,    // year words
  kYearsWorked,  // count
  kRetireYear,   // year
  kYearsRetired,
  kGradYear,
  // Spouse.
  kSpouse,     // name (person)
  kSpouseRel,  // "my husband"
  kMetYear,
  kMetAge,
  kMetWhere,  // "a dance" (place; written {at met_where})
  kMarriedYear,
  kYearsMarried,
  kSpouseDeathYear,
  // Children, grandchildren, siblings, asked family member.
  kChild,
  kChildRel,
  kChildTown,
  kChildren,  // "susan and mark" (persons, plural)
  kNumChildren,
  kGrandchild,
  kGrandchildRel,
  kNumGrandchildren,
  kSibling,
  kSiblingRel,
  kNumSiblings,
  kMember,
  kMemberRel,
  kMemberTown,
  // Home and places.
  kHometown,
  kTown,
  kYearsHere,
  kMovedYear,
  kPlace,       // a travel place of the participant (or the asked one when visited)
  kAskedPlace,  // the place the interviewer asked about
  kTripYear,
  kTripDays,
  kStore,  // a local place the participant goes (place)
  kMealPlace,
  // Daily life.
  kFriend,
  kWeekday,  // "tuesday" (when; written {on weekday})
  kDuration,
  kClock,
  kActivity,
  kFood,
  // Interests.
  kHobby,
  kHobby2,
  kHobbyDetail,
  kHobbyYears,
  kShow,
  kShowPlot,
  kMovie,
  kBook,
  kMusic,
  kPet,
  kPetName,
  kPetYears,
  kPetHe,
  kPetHim,
  kPetHis,
  kAge,
  // Question context.
  kSocialTopic,
  kNewTech,
  kTechProblem,
  // Picture.
  kPicUnit,
  kPicObject,
  kPicUse,
  kPicYear,
  kPicYear2,
  kPicDecade,
  kPicPlace,
  kPicCount,
  kPicPeople,
  // Conditions (emit nothing).
  kCondMarried,
  kCondWidowed,
  kCondKids,
  kCondNoKids,
  kCondGrandkids,
  kCondPets,
  kCondNoPets,
  kCondBeen,
  kCondNotBeen,
  kCondSiblings,
  kCondNoSiblings,
  kCondPreBirth,
  kCondPostBirth,
  kFactCount,
};
static_assert(kFactCount <= 128, "fact masks are 128 bits");

// Fact or condition id for a template name ("start_year", "married"), or -1.
int LookupFact(std::string_view name);

// Answer templates for one question (key = catalogue id) or, as fallback,
// for a category (key = "category:<name>").
struct IntentSource {
  std::string_view key;
  double weight;          // how strongly cognitive status shows in the answer (0..1)
  bool recall;            // episodic / autobiographical recall
  bool description;       // picture description (content units)
  double length;          // median number of clauses for an average speaker
  std::string_view like;  // borrow `more` clauses from this key too ("" = none)
  std::vector<std::string_view> main;
  std::vector<std::string_view> more;
};
const std::vector<IntentSource>& IntentSources();

// Clause pools shared by all answers.
const std::vector<std::string_view>& DriftClauses();         // off-topic digressions
const std::vector<std::string_view>& ForgetClauses();        // "i don't remember"
const std::vector<std::string_view>& EmptyPictureClauses();  // low-information description
const std::vector<std::string_view>& ShortTags();            // pads very short answers
const std::vector<std::string_view>& ForgetTags();           // pads "i don't remember"
const std::vector<std::string_view>& Openers();              // "well,", "oh," ...
const std::vector<std::string_view>& Closers();              // "so yeah." ...

// Word lists for personal facts.
struct Occupation {
  std::string_view lexicon;  // how the interviewer says it ("teaching")
  bool in_catalogue;         // lexicon form is a catalogue <occupation> value
  std::string_view job;      // "a teacher"
  std::vector<std::string_view> workplaces;
  std::vector<std::string_view> tasks;
};
const std::vector<Occupation>& Occupations();

struct Hobby {
  std::string_view name;  // "gardening"
  bool in_catalogue;
  std::vector<std::string_view> details;
};
const std::vector<Hobby>& Hobbies();

struct Show {
  std::string_view name;
  bool in_catalogue;
  std::string_view plot;
};
const std::vector<Show>& Shows();

struct PictureObject {
  std::string_view name;  // catalogue <picture_object> value
  std::string_view use;
};
struct Picture {
  std::string_view name;                // for truth.json
  std::vector<std::string_view> units;  // content units ("a family standing by an old car")
  std::vector<PictureObject> objects;
  int year_lo, year_hi;
  std::vector<std::string_view> places;
  std::vector<std::string_view> people;
  int capacity_lo, capacity_hi;  // 0: nothing to fit people in
};
const std::vector<Picture>& Pictures();

const std::vector<std::string_view>& FemaleNames();
const std::vector<std::string_view>& MaleNames();
const std::vector<std::string_view>& ChildFemaleNames();
const std::vector<std::string_view>& ChildMaleNames();
const std::vector<std::string_view>& GrandchildFemaleNames();
const std::vector<std::string_view>& GrandchildMaleNames();
const std::vector<std::string_view>& PetNames();
const std::vector<std::string_view>& PetKinds();  // catalogue <pet> values used
const std::vector<std::string_view>& Hometowns();
const std::vector<std::string_view>& Towns();
const std::vector<std::string_view>& TravelPlaces();  // mostly catalogue <place> values
const std::vector<std::string_view>& Stores();        // local places
const std::vector<std::string_view>& MealPlaces();
const std::vector<std::string_view>& FirstJobs();
const std::vector<std::string_view>& MetWheres();
const std::vector<std::string_view>& Activities();  // mostly catalogue <activity> values
const std::vector<std::string_view>& Foods();
const std::vector<std::string_view>& Movies();
const std::vector<std::string_view>& Books();
const std::vector<std::string_view>& MusicKinds();
const std::vector<std::string_view>& Weekdays();
const std::vector<std::string_view>& Clocks();
const std::vector<std::string_view>& Wages();

}  // namespace screener::synth
