// Private to the synthetic cohort generator: the fact ids used by answer
// templates, and the lexicon: answer templates per question (intents), shared
// clause pools and the word lists personal facts are drawn from.
//
// The lexicon is data, models/cohort/lexicon.json, compiled into the library
// at build time (models/cohort/CMakeLists.txt writes it into a generated .inc
// as a raw string), so the generator needs no file at run time. The model is
// documented in docs/synthetic-cohort.md; changing anything in the lexicon
// changes the output, so bump kSyntheticCohortVersion.
//
// Thread-safety: ParseLexicon is a pure function; EmbeddedLexicon parses once
// (thread-safe static initialisation) and returns an immutable object.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"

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
  std::string key;
  double weight = 0;              // how strongly cognitive status shows in the answer (0..1)
  bool recall = false;            // episodic / autobiographical recall
  bool description = false;       // picture description (content units)
  double length = 1;              // median number of clauses for an average speaker (> 0)
  std::string like;               // borrow `more` clauses from this key too ("" = none)
  std::vector<std::string> main;  // at least one
  std::vector<std::string> more;
};

// Clause pools shared by all answers (all non-empty).
struct ClausePools {
  std::vector<std::string> drift;          // off-topic digressions
  std::vector<std::string> forget;         // "i don't remember"
  std::vector<std::string> empty_picture;  // low-information description
  std::vector<std::string> short_tags;     // pads very short answers
  std::vector<std::string> forget_tags;    // pads "i don't remember"
  std::vector<std::string> openers;        // "well,", "oh," ...
  std::vector<std::string> closers;        // "so yeah." ...
  std::vector<std::string> empty_tags;     // ", and stuff", ", or something" ...
  std::vector<std::string> connectives;    // "and", "and then", "so", "but" joining clauses
};

struct Occupation {
  std::string lexicon;        // how the interviewer says it ("teaching")
  bool in_catalogue = false;  // lexicon form is a catalogue <occupation> value
  std::string job;            // "a teacher"
  std::vector<std::string> workplaces;
  std::vector<std::string> tasks;
};

struct Hobby {
  std::string name;  // "gardening"
  bool in_catalogue = false;
  std::vector<std::string> details;
};

struct Show {
  std::string name;
  bool in_catalogue = false;
  std::string plot;
};

struct PictureObject {
  std::string name;  // catalogue <picture_object> value
  std::string use;
};
struct Picture {
  std::string name;                // for truth.json
  std::vector<std::string> units;  // content units ("a family standing by an old car")
  std::vector<PictureObject> objects;
  int year_lo = 0, year_hi = 0;  // year_lo <= year_hi
  std::vector<std::string> places;
  std::vector<std::string> people;
  int capacity_lo = 0, capacity_hi = 0;  // 0: nothing to fit people in
};

// Word lists for personal facts (all non-empty).
struct WordLists {
  std::vector<std::string> female_names, male_names, child_female_names, child_male_names,
      grandchild_female_names, grandchild_male_names, pet_names,
      pet_kinds,  // catalogue <pet> values used
      hometowns, towns,
      child_towns,    // where children and grandchildren live
      travel_places,  // mostly catalogue <place> values
      stores,         // local places
      meal_places, first_jobs, met_wheres,
      activities,  // mostly catalogue <activity> values
      foods, movies, books, music_kinds, weekdays, clocks, wages,
      durations;  // "about an hour"
};

struct Lexicon {
  std::vector<IntentSource> intents;  // unique keys; every `like` names one of them
  ClausePools clauses;
  std::vector<Occupation> occupations;
  std::vector<Hobby> hobbies;
  std::vector<Show> shows;
  std::vector<Picture> pictures;
  WordLists words;
};

// Parses and validates a lexicon document (the format of
// models/cohort/lexicon.json: {"format": "screener-synth-lexicon", "version":
// 1, "intents", "clauses", "occupations", "hobbies", "shows", "pictures",
// "words"}). Every template must compile (synth_text.h) with LookupFact.
// Errors: kInvalidArgument "<source_name>:<field path>: <problem>", e.g.
// "lexicon.json:intents[3].weight: expected a number in [0.0, 1.0], got \"high\"";
// unknown fields are errors too (they are usually typos).
Result<Lexicon> ParseLexicon(std::string_view json_text, std::string_view source_name);

// The lexicon compiled into the library, parsed on first use and kept for the
// life of the process. Errors: kInternal when the embedded file does not
// parse (a bug: the unit tests parse it).
Result<const Lexicon*> EmbeddedLexicon();

}  // namespace screener::synth
