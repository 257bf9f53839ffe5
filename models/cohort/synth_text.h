// Private to the synthetic cohort generator: answer templates and the writer
// that expands them into transcribed speech while applying the lexical MCI
// markers (fillers, pauses, indefinite words, pronouns, vague quantities,
// repetitions, self-corrections, vocabulary concentration).
//
// Template syntax (compiled once, see CompileTemplate):
//   word            literal word; punctuation stays attached ("well,")
//   [a b|c|]        alternatives, chosen uniformly; an empty branch is allowed
//   ~[a|b|c]        synonyms ordered from most to least frequent; the choice is
//                   skewed towards the front by the speaker's vocabulary
//   ^[the garden]   a specific noun phrase that may be replaced by an
//                   indefinite ("the thing", "that stuff", "something", "it")
//   {fact}          a personal fact or other value (see FactId); forms:
//                   {in start_year} words before the last are a prefix that is
//                   dropped when the value is replaced by a vague form
//                   ("in nineteen fifty two" -> "a long time ago");
//                   {spouse:o} object case for person pronouns ("him").
//   {!fact}         the value is never replaced (e.g. a pet's name after "named")
//   {?cond}         emits nothing; the template needs condition `cond`.
// A word starting with an apostrophe attaches to the previous one ({pet_he}'s).
//
// Thread-safety: compiled templates are immutable; the Writer is per answer.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "models/cohort/synth_rng.h"

namespace screener::synth {

// What a value is, for the replacement by vague or generic forms.
enum class ValueClass : std::uint8_t {
  kPlain,     // never replaced (occupation names, hobbies as activities)
  kPerson,    // names -> pronoun or kin term ("she", "my daughter")
  kYear,      // "nineteen sixty two" -> "a long time ago"
  kCount,     // "three" -> "a few"
  kAge,       // "eighteen" -> "young"
  kDuration,  // "about two hours" -> "a while"
  kWhen,      // "on tuesday" -> "the other day"
  kPlace,     // "albertsons" -> "there", "that place"
  kThing,     // "jeopardy" -> "the thing", "that stuff", "it"
  kActivity,  // "walking" (after "went") -> "out", "out and about"
  kMoney,     // "fifty cents an hour" -> "next to nothing"
  kClock,     // "seven" (written {at clock}) -> "early"
  kDoing,     // "grading papers" -> "doing stuff", "doing this and that"
};

struct FactValue {
  std::string_view text;
  ValueClass cls = ValueClass::kPlain;
  bool female = false;  // persons: pronoun choice
  bool plural = false;  // persons/things: "they"/"them"
};

// Supplies values for {fact} slots. Implemented by the generator per clause
// (so that {child} and {child_rel} in one clause refer to the same child).
class FactSource {
 public:
  virtual ~FactSource() = default;
  virtual FactValue Get(int fact) = 0;
  // Another plausible value of the same fact, for self-corrections
  // ("on tuesday, no, wednesday"); empty when there is none.
  virtual std::string_view Distractor(int fact) = 0;
};

struct Node {
  enum Kind : std::uint8_t { kWord, kAlt, kSyn, kIndef, kSlot, kCond };
  Kind kind = kWord;
  bool object_case = false;             // kSlot: {x:o}
  bool keep = false;                    // kSlot: {!x}
  int fact = -1;                        // kSlot / kCond
  std::string word;                     // kWord: the word; kSlot: prefix ("in")
  std::vector<std::vector<Node>> alts;  // kAlt / kSyn / kIndef
};

// Set of fact/condition ids (0..127).
struct FactMask {
  std::uint64_t bits[2] = {0, 0};
  void Set(int i, bool on = true) {
    const std::uint64_t b = std::uint64_t{1} << (i & 63);
    if (on) {
      bits[i >> 6] |= b;
    } else {
      bits[i >> 6] &= ~b;
    }
  }
  bool Has(int i) const { return (bits[i >> 6] >> (i & 63)) & 1; }
  // True when every id of `needs` is in this mask.
  bool Covers(const FactMask& needs) const {
    return (needs.bits[0] & ~bits[0]) == 0 && (needs.bits[1] & ~bits[1]) == 0;
  }
};

struct Template {
  std::vector<Node> nodes;
  FactMask needs;  // facts/conditions that must be available
};

// Resolves a fact or condition name to its id (0..127) or -1.
using FactLookup = int (*)(std::string_view name);

// Compiles `source`; on error returns false and sets *error.
bool CompileTemplate(std::string_view source, FactLookup lookup, Template* out, std::string* error);

// Marker rates for one answer (probabilities per opportunity).
struct MarkerRates {
  double filler = 0.03;      // per word position (weighted by position)
  double um_share = 0.5;     // P(um | um-or-uh filler)
  double pause = 0.01;       // "..." before a content item
  double indefinite = 0.08;  // specific noun phrase -> indefinite
  double pronoun = 0.12;     // person name -> pronoun / kin term
  double vague = 0.10;       // number, date, place -> vague form
  double repetition = 0.03;  // repeat a word / restart a phrase before content
  double self_correction = 0.01;
  double syn_alpha = 1.5;  // >1: prefers frequent synonyms (lower diversity)
  double alt_alpha = 1.0;  // same for [a|b] phrasing alternatives (1: uniform)
};

// Builds one answer string.
class Writer {
 public:
  Writer(Rng* rng, std::string* out) : rng_(rng), out_(out) {}

  void set_rates(const MarkerRates& rates) { rates_ = rates; }
  const MarkerRates& rates() const { return rates_; }

  // Expands a template as one clause.
  void Clause(const Template& t, FactSource* facts);
  // Appends literal words (discourse markers, tags) without markers.
  void Literal(std::string_view words);
  // Ends the current sentence with `punct` ('.', ',', '?') unless the text
  // already ends with punctuation.
  void EndSentence(char punct);
  // Restates the end of the current clause: "we went to the store, the store".
  void Echo();
  // Inserts a filler ("uh", "um", rarely "er"/"ah") now.
  void Filler();

  int words() const { return words_; }
  bool empty() const { return out_->empty(); }
  std::size_t size() const { return out_->size(); }
  // Cuts the text back to a state saved with size() and words().
  void Truncate(std::size_t size, int words) {
    out_->resize(size);
    words_ = words;
  }
  // Text of the current clause so far (for the speaker's memory).
  std::string_view ClauseText() const {
    return std::string_view(*out_).substr(clause_start_ < out_->size() ? clause_start_
                                                                       : out_->size());
  }

 private:
  void Seq(const std::vector<Node>& seq, FactSource* facts);
  void Alt(const Node& n, FactSource* facts);
  void Syn(const Node& n, FactSource* facts);
  void Indef(const Node& n, FactSource* facts);
  void Slot(const Node& n, FactSource* facts);
  bool SelfCorrect(const Node& n, const FactValue& v, FactSource* facts);
  void IndefinitePerson(bool object_case, const FactValue* v);
  void IndefiniteThing();
  void Emit(std::string_view word, double filler_weight);
  void EmitWords(std::string_view words, double filler_weight);
  void BeforeContent();
  // Emits the vague/generic form of a value; `prefix` is the slot's
  // preposition ("in"), re-emitted where the form needs it.
  void Indefinite(ValueClass cls, std::string_view prefix, bool object_case, const FactValue* v);
  std::string_view LastWord() const;

  Rng* rng_;
  std::string* out_;
  MarkerRates rates_;
  int words_ = 0;
  std::size_t last_word_ = 0;     // offset of the last word
  std::size_t clause_start_ = 0;  // offset of the clause's first word
  int clause_words_ = 0;
};

// Number words: 0..999 ("forty two"), years 1900-2099 ("nineteen oh five",
// "two thousand ten").
std::string NumberWords(int n);
std::string YearWords(int year);

}  // namespace screener::synth
