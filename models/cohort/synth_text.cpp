#include "models/cohort/synth_text.h"

#include <cmath>

namespace screener::synth {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n'; }
bool IsPunct(char c) { return c == ',' || c == '.' || c == '?' || c == '!' || c == ';'; }
bool IsPunctOnly(std::string_view w) {
  if (w.empty()) return false;
  for (char c : w)
    if (!IsPunct(c)) return false;
  return true;
}

class Parser {
 public:
  Parser(std::string_view src, FactLookup lookup) : src_(src), lookup_(lookup) {}

  bool Parse(Template* out, std::string* error) {
    out->needs = FactMask();
    needs_ = &out->needs;
    out->nodes = Seq(false);
    if (error_.empty() && pos_ < src_.size())
      error_ = "unexpected '" + std::string(1, src_[pos_]) + "'";
    if (!error_.empty()) {
      *error = "template \"" + std::string(src_) + "\": " + error_ + " at offset " +
               std::to_string(pos_);
      return false;
    }
    return true;
  }

 private:
  std::vector<Node> Seq(bool in_group) {
    std::vector<Node> seq;
    while (error_.empty()) {
      while (pos_ < src_.size() && IsSpace(src_[pos_])) ++pos_;
      if (pos_ >= src_.size()) {
        if (in_group) error_ = "unterminated '['";
        break;
      }
      const char c = src_[pos_];
      if (c == '|' || c == ']') {
        if (!in_group) error_ = "'|' or ']' outside a group";
        break;
      }
      if (c == '[') {
        seq.push_back(Group(Node::kAlt));
      } else if ((c == '~' || c == '^') && pos_ + 1 < src_.size() && src_[pos_ + 1] == '[') {
        ++pos_;
        seq.push_back(Group(c == '~' ? Node::kSyn : Node::kIndef));
      } else if (c == '{') {
        seq.push_back(Slot());
      } else if (c == '}') {
        error_ = "'}' without '{'";
      } else {
        std::size_t start = pos_;
        while (pos_ < src_.size() && !IsSpace(src_[pos_]) && src_[pos_] != '[' &&
               src_[pos_] != ']' && src_[pos_] != '|' && src_[pos_] != '{' && src_[pos_] != '}')
          ++pos_;
        Node n;
        n.kind = Node::kWord;
        n.word = std::string(src_.substr(start, pos_ - start));
        seq.push_back(std::move(n));
      }
    }
    return seq;
  }

  Node Group(Node::Kind kind) {
    Node n;
    n.kind = kind;
    ++pos_;  // '['
    while (error_.empty()) {
      n.alts.push_back(Seq(true));
      if (!error_.empty()) break;
      if (src_[pos_] == '|') {
        ++pos_;
        continue;
      }
      ++pos_;  // ']'
      break;
    }
    return n;
  }

  Node Slot() {
    Node n;
    n.kind = Node::kSlot;
    ++pos_;  // '{'
    std::size_t close = src_.find('}', pos_);
    if (close == std::string_view::npos) {
      error_ = "unterminated '{'";
      return n;
    }
    std::string_view body = src_.substr(pos_, close - pos_);
    pos_ = close + 1;
    while (!body.empty() && IsSpace(body.back())) body.remove_suffix(1);
    while (!body.empty() && IsSpace(body.front())) body.remove_prefix(1);
    if (!body.empty() && body[0] == '?') {
      n.kind = Node::kCond;
      body.remove_prefix(1);
    } else if (!body.empty() && body[0] == '!') {
      n.keep = true;
      body.remove_prefix(1);
    }
    std::size_t last_space = body.rfind(' ');
    std::string_view name = body;
    if (last_space != std::string_view::npos) {
      n.word = std::string(body.substr(0, last_space));
      name = body.substr(last_space + 1);
    }
    if (name.size() > 2 && name.substr(name.size() - 2) == ":o") {
      n.object_case = true;
      name.remove_suffix(2);
    }
    n.fact = lookup_(name);
    if (n.fact < 0 || n.fact > 127) {
      error_ = "unknown fact '" + std::string(name) + "'";
      return n;
    }
    needs_->Set(n.fact);
    return n;
  }

  std::string_view src_;
  FactLookup lookup_;
  std::size_t pos_ = 0;
  std::string error_;
  FactMask* needs_ = nullptr;
};

// Replacement forms (MCI markers are shifts in how often these are used).
constexpr std::string_view kThingForms[] = {
    "it", "that", "the thing", "that thing", "something", "stuff", "that stuff", "those things",
};
constexpr std::string_view kPlaceDropForms[] = {"there", "over there", "somewhere", "out there"};
constexpr std::string_view kPlaceNounForms[] = {"that place", "the place"};
constexpr std::string_view kYearForms[] = {
    "a long time ago",       "back then", "way back", "years ago", "i don't know what year",
    "a long, long time ago",
};
constexpr std::string_view kWhenForms[] = {"the other day", "sometime", "a while back", "recently",
                                           "one day"};
constexpr std::string_view kDurationForms[] = {"a while", "a little while", "for a bit",
                                               "quite a while", "some time"};
constexpr std::string_view kCountForms[] = {"a few",   "some",     "a couple of",
                                            "several", "a lot of", "so many"};
constexpr std::string_view kAgeForms[] = {"young", "pretty young", "real young", "just a kid"};
constexpr std::string_view kThingAfterSome[] = {"stuff", "things", "of that stuff",
                                                "of those things"};
constexpr std::string_view kThingAfterDet[] = {"thing", "stuff", "whatchamacallit"};
constexpr std::string_view kActivityForms[] = {"out", "out and about", "and did some stuff",
                                               "and did my thing", "to do that thing"};
constexpr std::string_view kMoneyForms[] = {"next to nothing", "hardly anything", "not much",
                                            "whatever it was"};
constexpr std::string_view kClockForms[] = {"early", "whenever i wake up", "at the usual time",
                                            "sometime in the morning"};
constexpr std::string_view kDoingForms[] = {"doing stuff", "doing this and that",
                                            "doing all kinds of things", "doing that stuff"};
constexpr std::string_view kCorrections[] = {", no,", ", i mean,", ", or no,", ", no wait,"};

template <std::size_t N>
std::string_view PickOf(Rng* rng, const std::string_view (&v)[N]) {
  return v[rng->Index(N)];
}

}  // namespace

bool CompileTemplate(std::string_view source, FactLookup lookup, Template* out,
                     std::string* error) {
  Parser p(source, lookup);
  return p.Parse(out, error);
}

void Writer::Emit(std::string_view word, double filler_weight) {
  if (IsPunctOnly(word)) {
    if (!out_->empty() && !IsPunct(out_->back())) out_->append(word);
    return;
  }
  if (word[0] == '\'' && !out_->empty()) {  // "he" + "'s"
    out_->append(word);
    return;
  }
  if (filler_weight > 0.0 && rng_->Bernoulli(rates_.filler * filler_weight)) Filler();
  if (!out_->empty()) out_->push_back(' ');
  if (clause_words_ == 0) clause_start_ = out_->size();
  last_word_ = out_->size();
  out_->append(word);
  ++words_;
  ++clause_words_;
}

void Writer::EmitWords(std::string_view words, double filler_weight) {
  std::size_t i = 0;
  bool first = true;
  while (i < words.size()) {
    while (i < words.size() && IsSpace(words[i])) ++i;
    std::size_t start = i;
    while (i < words.size() && !IsSpace(words[i])) ++i;
    if (i > start) {
      Emit(words.substr(start, i - start), first ? filler_weight : 0.3);
      first = false;
    }
  }
}

void Writer::Filler() {
  std::string_view f;
  if (rng_->Bernoulli(0.06)) {
    f = rng_->Bernoulli(0.5) ? "er" : "ah";
  } else {
    f = rng_->Bernoulli(rates_.um_share) ? "um" : "uh";
  }
  if (!out_->empty()) out_->push_back(' ');
  out_->append(f);
  ++words_;
}

void Writer::Echo() {
  if (clause_words_ < 3) return;
  std::string_view clause = std::string_view(*out_).substr(clause_start_);
  while (!clause.empty() && IsPunct(clause.back())) clause.remove_suffix(1);
  // The last 2-3 words, skipping fillers at the start of the echoed part.
  const int n = 2 + static_cast<int>(rng_->Index(2));
  std::size_t pos = clause.size();
  for (int k = 0; k < n && pos != std::string_view::npos && pos > 0; ++k)
    pos = clause.rfind(' ', pos - 1);
  std::string_view tail = pos == std::string_view::npos ? clause : clause.substr(pos + 1);
  if (tail.starts_with("uh ") || tail.starts_with("um ")) tail.remove_prefix(3);
  if (tail.empty() || tail.size() == clause.size()) return;
  const std::string copy(tail);
  EndSentence(',');
  Literal(copy);
}

void Writer::Literal(std::string_view words) {
  std::size_t i = 0;
  while (i < words.size()) {
    while (i < words.size() && IsSpace(words[i])) ++i;
    std::size_t start = i;
    while (i < words.size() && !IsSpace(words[i])) ++i;
    if (i > start) {
      std::string_view w = words.substr(start, i - start);
      if (IsPunctOnly(w)) {
        if (!out_->empty() && !IsPunct(out_->back())) out_->append(w);
        continue;
      }
      if (!out_->empty()) out_->push_back(' ');
      last_word_ = out_->size();
      out_->append(w);
      ++words_;
    }
  }
}

void Writer::EndSentence(char punct) {
  if (out_->empty()) return;
  if (IsPunct(out_->back())) {
    // "," followed by a sentence end: upgrade it.
    if (out_->back() == ',' && punct != ',') out_->back() = punct;
    return;
  }
  out_->push_back(punct);
}

void Writer::BeforeContent() {
  if (out_->empty()) return;
  if (rng_->Bernoulli(rates_.pause)) {
    char last = out_->back();
    if (!IsPunct(last)) out_->append("...");
  }
  if (clause_words_ > 0 && rng_->Bernoulli(rates_.repetition)) {
    if (clause_words_ >= 2 && clause_words_ <= 5 && rng_->Bernoulli(0.35)) {
      // Restart the phrase: "we went to, we went to the store".
      std::string again = out_->substr(clause_start_);
      while (!again.empty() && IsPunct(again.back())) again.pop_back();
      if (!again.empty()) {
        if (!IsPunct(out_->back())) out_->push_back(',');
        out_->push_back(' ');
        const std::size_t space = again.rfind(' ');
        last_word_ = out_->size() + (space == std::string::npos ? 0 : space + 1);
        int n = 1;
        for (char ch : again) n += ch == ' ';
        out_->append(again);
        words_ += n;
      }
    } else {
      // Repeat the last word: "to the, the store".
      std::string word(LastWord());
      if (!word.empty() && word != "uh" && word != "um") {
        if (!IsPunct(out_->back())) out_->push_back(',');
        out_->push_back(' ');
        last_word_ = out_->size();
        out_->append(word);
        ++words_;
      }
    }
  }
}

std::string_view Writer::LastWord() const {
  if (out_->empty()) return {};
  std::string_view w = std::string_view(*out_).substr(last_word_);
  w = w.substr(0, w.find(' '));
  while (!w.empty() && IsPunct(w.back())) w.remove_suffix(1);
  return w;
}

// A name becomes a pronoun, or "uh, what's her name" (12%).
void Writer::IndefinitePerson(bool object_case, const FactValue* v) {
  const bool plural = v && v->plural;
  const bool female = v && v->female;
  const double u = rng_->Uniform();
  if (u < 0.12) {
    EmitWords(plural ? "uh, what's their names"
                     : (female ? "uh, what's her name" : "uh, what's his name"),
              0.0);
  } else if (object_case) {
    EmitWords(plural ? "them" : (female ? "her" : "him"), 1.0);
  } else {
    EmitWords(plural ? "they" : (female ? "she" : "he"), 1.0);
  }
}

// A thing becomes "stuff", "thing", "something" ..., fitting the word before.
void Writer::IndefiniteThing() {
  const std::string_view last = LastWord();
  if (last == "some") {
    EmitWords(PickOf(rng_, kThingAfterSome), 1.0);
  } else if (last == "the" || last == "a" || last == "my" || last == "that" || last == "this" ||
             last == "his" || last == "her" || last == "our") {
    EmitWords(PickOf(rng_, kThingAfterDet), 1.0);
  } else {
    EmitWords(PickOf(rng_, kThingForms), 1.0);
  }
}

void Writer::Indefinite(ValueClass cls, std::string_view prefix, bool object_case,
                        const FactValue* v) {
  const bool has_prefix = !prefix.empty();
  switch (cls) {
    case ValueClass::kPerson:
      IndefinitePerson(object_case, v);
      return;
    case ValueClass::kThing:
      IndefiniteThing();
      return;
    case ValueClass::kActivity:
      EmitWords(PickOf(rng_, kActivityForms), 1.0);
      return;
    case ValueClass::kMoney:
      EmitWords(PickOf(rng_, kMoneyForms), 1.0);
      return;
    case ValueClass::kClock:
      EmitWords(PickOf(rng_, kClockForms), 1.0);
      return;
    case ValueClass::kDoing:
      EmitWords(PickOf(rng_, kDoingForms), 1.0);
      return;
    case ValueClass::kPlace:
      // With a preposition: "there" (dropping it) or "to that place" (keeping it).
      if (has_prefix && rng_->Bernoulli(0.7)) {
        EmitWords(PickOf(rng_, kPlaceDropForms), 1.0);
      } else {
        if (!prefix.empty()) EmitWords(prefix, 0.6);
        EmitWords(PickOf(rng_, kPlaceNounForms), 1.0);
      }
      return;
    case ValueClass::kYear:
      EmitWords(PickOf(rng_, kYearForms), 1.0);
      return;
    case ValueClass::kWhen:
      EmitWords(PickOf(rng_, kWhenForms), 1.0);
      return;
    case ValueClass::kDuration:
      EmitWords(PickOf(rng_, kDurationForms), 1.0);
      return;
    case ValueClass::kCount:
      EmitWords(PickOf(rng_, kCountForms), 1.0);
      return;
    case ValueClass::kAge:
      EmitWords(PickOf(rng_, kAgeForms), 1.0);
      return;
    case ValueClass::kPlain:
      return;
  }
}

// [a|b]: a speaker's habitual phrasings, skewed towards the front by alt_alpha.
void Writer::Alt(const Node& n, FactSource* facts) {
  std::size_t k = n.alts.size() == 1 ? 0 : rng_->Index(n.alts.size());
  if (rates_.alt_alpha != 1.0 && n.alts.size() > 1) {
    // Re-map the uniform index through u^alpha (keeps one draw per node).
    const double u =
        (static_cast<double>(k) + rng_->Uniform()) / static_cast<double>(n.alts.size());
    k = static_cast<std::size_t>(static_cast<double>(n.alts.size()) *
                                 std::pow(u, rates_.alt_alpha));
    if (k >= n.alts.size()) k = n.alts.size() - 1;
  }
  Seq(n.alts[k], facts);
}

// ~[a|b]: skewed towards the frequent (front) synonyms: index = n * u^alpha.
void Writer::Syn(const Node& n, FactSource* facts) {
  const double u = rng_->Uniform();
  auto k =
      static_cast<std::size_t>(static_cast<double>(n.alts.size()) * std::pow(u, rates_.syn_alpha));
  if (k >= n.alts.size()) k = n.alts.size() - 1;
  Seq(n.alts[k], facts);
}

// ^[a|b]: a specific noun phrase, or an indefinite in its place.
void Writer::Indef(const Node& n, FactSource* facts) {
  const auto& alt = n.alts[rng_->Index(n.alts.size())];
  BeforeContent();
  if (rng_->Bernoulli(rates_.indefinite)) {
    Indefinite(ValueClass::kThing, {}, false, nullptr);
  } else {
    Seq(alt, facts);
  }
}

// Self-correction: a wrong value first, then the right one ("on tuesday, no,
// on wednesday"); false when the fact has no distractor.
bool Writer::SelfCorrect(const Node& n, const FactValue& v, FactSource* facts) {
  std::string_view wrong = facts->Distractor(n.fact);
  if (wrong.empty() || wrong == v.text) return false;
  const bool has_prefix = !n.word.empty();
  if (has_prefix) EmitWords(n.word, 0.6);
  EmitWords(wrong, 1.0);
  Literal(PickOf(rng_, kCorrections));
  if (has_prefix) EmitWords(n.word, 0.3);
  EmitWords(v.text, 0.3);
  return true;
}

// {fact}: the value, a self-correction, or its vague/generic form.
void Writer::Slot(const Node& n, FactSource* facts) {
  FactValue v = facts->Get(n.fact);
  if (v.text.empty()) return;
  const bool has_prefix = !n.word.empty();
  if (v.cls != ValueClass::kPlain && !n.keep) {
    BeforeContent();
    if (rng_->Bernoulli(rates_.self_correction) && SelfCorrect(n, v, facts)) return;
    double p = rates_.vague;
    if (v.cls == ValueClass::kPerson) p = rates_.pronoun;
    if (v.cls == ValueClass::kThing || v.cls == ValueClass::kPlace ||
        v.cls == ValueClass::kActivity || v.cls == ValueClass::kDoing)
      p = rates_.indefinite;
    if (rng_->Bernoulli(p)) {
      const bool drop_prefix = v.cls == ValueClass::kYear || v.cls == ValueClass::kWhen ||
                               v.cls == ValueClass::kPlace || v.cls == ValueClass::kDuration ||
                               v.cls == ValueClass::kClock;
      if (has_prefix && !drop_prefix) EmitWords(n.word, clause_words_ == 0 ? 2.5 : 0.6);
      Indefinite(v.cls, n.word, n.object_case, &v);
      return;
    }
  }
  if (has_prefix) EmitWords(n.word, clause_words_ == 0 ? 2.5 : 0.6);
  EmitWords(v.text, 1.5);
}

void Writer::Seq(const std::vector<Node>& seq, FactSource* facts) {
  for (const Node& n : seq) {
    switch (n.kind) {
      case Node::kWord:
        Emit(n.word, clause_words_ == 0 ? 2.5 : 0.35);
        break;
      case Node::kAlt:
        Alt(n, facts);
        break;
      case Node::kSyn:
        Syn(n, facts);
        break;
      case Node::kIndef:
        Indef(n, facts);
        break;
      case Node::kCond:
        break;
      case Node::kSlot:
        Slot(n, facts);
        break;
    }
  }
}

void Writer::Clause(const Template& t, FactSource* facts) {
  clause_words_ = 0;
  clause_start_ = out_->size();
  Seq(t.nodes, facts);
}

namespace {

void AppendNumberWords(int n, std::string* out) {
  static constexpr std::string_view kOnes[] = {
      "zero",     "one",     "two",     "three",     "four",     "five",    "six",
      "seven",    "eight",   "nine",    "ten",       "eleven",   "twelve",  "thirteen",
      "fourteen", "fifteen", "sixteen", "seventeen", "eighteen", "nineteen"};
  static constexpr std::string_view kTens[] = {"",      "",      "twenty",  "thirty", "forty",
                                               "fifty", "sixty", "seventy", "eighty", "ninety"};
  auto sep = [out] {
    if (!out->empty() && out->back() != ' ') out->push_back(' ');
  };
  if (n < 0) {
    sep();
    out->append("minus");
    n = -n;
  }
  if (n >= 1000) {
    AppendNumberWords(n / 1000, out);
    out->append(" thousand");
    n %= 1000;
    if (n == 0) return;
  }
  if (n >= 100) {
    sep();
    out->append(kOnes[n / 100]);
    out->append(" hundred");
    n %= 100;
    if (n == 0) return;
  }
  sep();
  if (n < 20) {
    out->append(kOnes[n]);
    return;
  }
  out->append(kTens[n / 10]);
  if (n % 10) {
    out->push_back(' ');
    out->append(kOnes[n % 10]);
  }
}

}  // namespace

std::string NumberWords(int n) {
  std::string out;
  AppendNumberWords(n, &out);
  return out;
}

std::string YearWords(int year) {
  std::string out;
  if (year >= 2000 && year < 2010) {
    out = "two thousand";
    if (year > 2000) AppendNumberWords(year % 10, &out);
    return out;
  }
  if (year >= 1100 && year < 2100) {
    const int hi = year / 100;
    const int lo = year % 100;
    AppendNumberWords(hi, &out);
    if (lo == 0) {
      out.append(" hundred");
    } else if (lo < 10) {
      out.append(" oh");
      AppendNumberWords(lo, &out);
    } else {
      AppendNumberWords(lo, &out);
    }
    return out;
  }
  AppendNumberWords(year, &out);
  return out;
}

}  // namespace screener::synth
