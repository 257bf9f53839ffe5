#include "models/text/lexical_encoder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <span>
#include <unordered_map>

#include "common/catalogue.h"
#include "common/corpus.h"
#include "common/hash.h"
#include "models/text/word_tokens.h"

namespace screener {
namespace {

constexpr std::string_view kFormat = "screener-lexical-categories";
constexpr const char* kCategoriesFileName = "lexical-categories.json";
constexpr const char* kIdPrefix = "lexical/v1/";
constexpr std::size_t kIdHashDigits = 12;
// Category indices are stored as uint16; far more than any sensible file.
constexpr std::size_t kMaxCategories = 1024;
// "a*" would match a large share of English; two letters is the shortest
// prefix LIWC-style lists use ("hm*").
constexpr std::size_t kMinPrefixLength = 2;
constexpr std::int64_t kDefaultMinStem = 2;
constexpr std::int64_t kMaxMinStem = 32;
constexpr double kBrunetExponent = -0.165;
// Categories the um_share measure is computed from.
constexpr const char* kUmCategory = "filler_um";
constexpr const char* kUhCategory = "filler_uh";

enum Measure : std::size_t {
  kLogTokens,
  kMeanWordLength,
  kLongWordRate,
  kDictCoverage,
  kTtr,
  kMattr,
  kBrunetW,
  kHonoreR,
  kRepeatImmediate,
  kRepeatBigram,
  kUmShare,
  kMeasureEnd,
};
static_assert(kMeasureEnd == kLexicalMeasureCount);

const std::vector<std::string>& MeasureNameList() {
  static const std::vector<std::string> names = {
      "log_tokens", "mean_word_length", "long_word_rate",   "dict_coverage", "ttr",     "mattr",
      "brunet_w",   "honore_r",         "repeat_immediate", "repeat_bigram", "um_share"};
  return names;
}

using CategoryIndex = std::uint16_t;

// A range of category indices in Tables::pool.
struct Span {
  std::uint32_t begin = 0;
  std::uint32_t size = 0;
};

// One category as read from the file (load time only).
struct CategorySpec {
  std::string name;
  std::set<std::string> words;                    // single words
  std::vector<std::string> prefixes;              // "remember" for "remember*"
  std::vector<std::vector<std::string>> phrases;  // multi-word entries
  std::vector<std::string> suffixes;              // "ed"
  std::size_t min_stem = kDefaultMinStem;         // bytes left before a suffix
  bool digits = false;                            // tokens starting with 0-9
  std::set<std::string> except;                   // never members
  std::vector<std::size_t> includes;              // earlier categories
};

bool IsAsciiDigit(char c) { return c >= '0' && c <= '9'; }

bool IsNameValid(std::string_view name) {
  // ^[a-z][a-z0-9_]*$
  if (name.empty() || !(name[0] >= 'a' && name[0] <= 'z')) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || IsAsciiDigit(c) || c == '_')) return false;
  return true;
}

// Tokens of `entry` when it is in the form TokenizeWords produces (lower
// case, no punctuation, single spaces between words); empty otherwise.
std::vector<std::string> TokenizerForm(const std::string& entry) {
  std::vector<std::string> toks = TokenizeWords(entry);
  std::string joined;
  for (const auto& t : toks) {
    if (!joined.empty()) joined.push_back(' ');
    joined += t;
  }
  if (joined != entry) toks.clear();
  return toks;
}

// Checks that `j` has only the keys in `allowed`; returns the first other one.
std::string UnknownKey(const nlohmann::json& j, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) return key;
  }
  return {};
}

// Reads an array of strings at `j[key]` into *out. Returns an error message.
std::string StringArray(const nlohmann::json& j, const char* key, std::vector<std::string>* out) {
  out->clear();
  if (!j.contains(key)) return {};
  const auto& a = j[key];
  if (!a.is_array()) return std::string("\"") + key + "\" must be an array of strings";
  for (const auto& v : a) {
    if (!v.is_string()) return std::string("\"") + key + "\" must be an array of strings";
    out->push_back(v.get<std::string>());
  }
  return {};
}

// Built by appending: `"'" + std::string(s)` trips a GCC 12 -Wrestrict false positive.
std::string Quoted(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q.push_back('\'');
  q.append(s);
  q.push_back('\'');
  return q;
}

// Reads the category's name and checks its fields; `index` maps names of
// earlier categories. Returns an error message or "".
std::string ParseCategoryName(const nlohmann::json& j,
                              const std::map<std::string, std::size_t>& index, CategorySpec* spec) {
  if (!j.is_object()) return "must be an object";
  if (!j.contains("name") || !j["name"].is_string()) return "needs a string \"name\"";
  spec->name = j["name"].get<std::string>();
  if (!IsNameValid(spec->name)) return "name must match [a-z][a-z0-9_]*";
  const auto& measures = MeasureNameList();
  if (std::find(measures.begin(), measures.end(), spec->name) != measures.end())
    return "name is reserved for a measure dimension";
  if (index.count(spec->name)) return "duplicate category name";
  if (std::string k = UnknownKey(j, {"name", "description", "source", "words", "includes",
                                     "suffixes", "min_stem", "digits", "except"});
      !k.empty())
    return "unknown field \"" + k + "\"";
  for (const char* key : {"description", "source"})
    if (!j.contains(key) || !j[key].is_string() || j[key].get<std::string>().empty())
      return std::string("needs a non-empty string \"") + key + "\"";
  return {};
}

// Adds a wildcard entry ("stem*") as a prefix. Returns an error message or "".
std::string AddWildcardEntry(const std::string& entry, std::size_t star, bool phrase,
                             CategorySpec* spec) {
  if (phrase) return "bad wildcard " + Quoted(entry) + ": not allowed in a multi-word entry";
  if (star != entry.size() - 1)
    return "bad wildcard " + Quoted(entry) + ": '*' is allowed only once, at the end";
  const std::string stem = entry.substr(0, star);
  if (stem.size() < kMinPrefixLength)
    return "bad wildcard " + Quoted(entry) + ": the prefix needs at least " +
           std::to_string(kMinPrefixLength) + " characters";
  if (TokenizerForm(stem).size() != 1)
    return "bad wildcard " + Quoted(entry) +
           ": the prefix is not one lower-case token, so it would never match";
  spec->prefixes.push_back(stem);
  return {};
}

// Reads "words" (words, prefixes and phrases) into `spec`, the raw entries
// into `entries`. Returns an error message or "".
std::string ParseWordEntries(const nlohmann::json& j, CategorySpec* spec,
                             std::vector<std::string>* entries) {
  if (!j.contains("words")) return "needs a \"words\" array";
  if (std::string e = StringArray(j, "words", entries); !e.empty()) return e;
  std::set<std::string> seen;
  for (const std::string& entry : *entries) {
    if (entry.empty()) return "empty entry in \"words\"";
    if (!seen.insert(entry).second) return "duplicate entry " + Quoted(entry);
    const std::size_t star = entry.find('*');
    const bool phrase = entry.find(' ') != std::string::npos;
    if (star != std::string::npos) {
      if (std::string e = AddWildcardEntry(entry, star, phrase, spec); !e.empty()) return e;
      continue;
    }
    std::vector<std::string> toks = TokenizerForm(entry);
    if (toks.empty())
      return "entry " + Quoted(entry) +
             " is not in tokenizer form (lower case, letters/digits/apostrophes, single spaces), "
             "so it would never match";
    if (phrase)
      spec->phrases.push_back(std::move(toks));
    else
      spec->words.insert(entry);
  }
  return {};
}

// Reads "includes": names of earlier categories. Returns an error message or "".
std::string ParseIncludes(const nlohmann::json& j, const std::map<std::string, std::size_t>& index,
                          CategorySpec* spec) {
  std::vector<std::string> includes;
  if (std::string e = StringArray(j, "includes", &includes); !e.empty()) return e;
  for (const std::string& inc : includes) {
    auto it = index.find(inc);
    if (it == index.end())
      return "includes " + Quoted(inc) + ", which is not a category defined earlier in the file";
    if (std::find(spec->includes.begin(), spec->includes.end(), it->second) != spec->includes.end())
      return "includes " + Quoted(inc) + " twice";
    spec->includes.push_back(it->second);
  }
  return {};
}

// Reads the suffix rules, "min_stem" and "digits". Returns an error message or "".
std::string ParseSuffixRules(const nlohmann::json& j, CategorySpec* spec) {
  if (std::string e = StringArray(j, "suffixes", &spec->suffixes); !e.empty()) return e;
  for (const std::string& suf : spec->suffixes)
    if (suf.find('*') != std::string::npos || TokenizerForm(suf).size() != 1)
      return "bad suffix " + Quoted(suf) + ": must be one lower-case token without '*'";
  if (j.contains("min_stem")) {
    const auto& m = j["min_stem"];
    if (!m.is_number_integer() || m.get<std::int64_t>() < 1 || m.get<std::int64_t>() > kMaxMinStem)
      return "\"min_stem\" must be an integer from 1 to " + std::to_string(kMaxMinStem);
    spec->min_stem = static_cast<std::size_t>(m.get<std::int64_t>());
  }
  if (j.contains("digits")) {
    if (!j["digits"].is_boolean()) return "\"digits\" must be true or false";
    spec->digits = j["digits"].get<bool>();
  }
  return {};
}

// Reads "except": words that are never members. Returns an error message or "".
std::string ParseExceptions(const nlohmann::json& j, CategorySpec* spec) {
  std::vector<std::string> except;
  if (std::string e = StringArray(j, "except", &except); !e.empty()) return e;
  for (const std::string& x : except) {
    if (x.find('*') != std::string::npos || TokenizerForm(x).size() != 1)
      return "bad \"except\" entry " + Quoted(x) + ": must be one lower-case token without '*'";
    if (spec->words.count(x)) return Quoted(x) + " is both in \"words\" and in \"except\"";
    if (!spec->except.insert(x).second) return "duplicate \"except\" entry " + Quoted(x);
  }
  return {};
}

// Parses category object `j`; `index` maps names of earlier categories to
// their positions. Returns an error message (without location) or "".
std::string ParseCategory(const nlohmann::json& j, const std::map<std::string, std::size_t>& index,
                          CategorySpec* spec) {
  if (std::string e = ParseCategoryName(j, index, spec); !e.empty()) return e;
  std::vector<std::string> entries;
  if (std::string e = ParseWordEntries(j, spec, &entries); !e.empty()) return e;
  if (std::string e = ParseIncludes(j, index, spec); !e.empty()) return e;
  if (entries.empty() && spec->includes.empty())
    return "empty word list (give \"words\" or \"includes\")";
  if (std::string e = ParseSuffixRules(j, spec); !e.empty()) return e;
  return ParseExceptions(j, spec);
}

// Checks the top-level fields of a categories document. Returns an error
// message or "".
std::string CheckCategoriesHeader(const nlohmann::json& doc) {
  if (!doc.is_object()) return "top level must be an object";
  if (std::string k = UnknownKey(doc, {"format", "version", "description", "categories"});
      !k.empty())
    return "unknown field \"" + k + "\"";
  if (doc.contains("description") && !doc["description"].is_string())
    return "\"description\" must be a string";
  if (!doc.contains("format") || !doc["format"].is_string() ||
      doc["format"].get<std::string>() != kFormat)
    return "\"format\" must be \"" + std::string(kFormat) + "\"";
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    return "\"version\" must be an integer";
  if (doc["version"].get<std::int64_t>() != kLexicalCategoriesVersion)
    return "unsupported version " + doc["version"].dump() + " (this build reads " +
           std::to_string(kLexicalCategoriesVersion) + ")";
  if (!doc.contains("categories") || !doc["categories"].is_array() || doc["categories"].empty())
    return "\"categories\" must be a non-empty array";
  if (doc["categories"].size() > kMaxCategories)
    return "more than " + std::to_string(kMaxCategories) + " categories";
  return {};
}

// Parses the "categories" array into `specs` and checks that the filler
// categories exist. Returns an error message or "".
std::string ParseCategoryList(const nlohmann::json& categories, std::vector<CategorySpec>* specs) {
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < categories.size(); ++i) {
    CategorySpec spec;
    std::string err = ParseCategory(categories[i], index, &spec);
    if (!err.empty()) {
      std::string where = "category " + std::to_string(i);
      if (!spec.name.empty()) where += " " + Quoted(spec.name);
      return where + ": " + err;
    }
    index.emplace(spec.name, i);
    specs->push_back(std::move(spec));
  }
  for (const char* required : {kUmCategory, kUhCategory})
    if (!index.count(required))
      return std::string("missing category '") + required +
             "' (the um_share measure needs filler_um and filler_uh)";
  return {};
}

// Parses and checks a categories document into one spec per category.
Status ParseCategoriesDocument(std::string_view json_text, const std::string& src,
                               std::vector<CategorySpec>* specs) {
  auto fail = [&](const std::string& msg) { return Status::InvalidArgument(src + ": " + msg); };
  try {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range (1e400)
      return fail(std::string("not valid JSON: ") + e.what());
    }
    std::string err = CheckCategoriesHeader(doc);
    if (err.empty()) err = ParseCategoryList(doc["categories"], specs);
    if (!err.empty()) return fail(err);
  } catch (const nlohmann::json::exception& e) {
    return fail(std::string("unexpected JSON structure: ") + e.what());
  }
  return Status::Ok();
}

// For each category, every category that includes it, directly or through
// others; closes a set of categories under "includes".
class IncludeClosure {
 public:
  // Includes point to earlier categories, so walking backwards finds each
  // category's parents' ancestors already complete.
  explicit IncludeClosure(const std::vector<CategorySpec>& specs) : ancestors_(specs.size()) {
    for (std::size_t c = specs.size(); c-- > 0;)
      for (std::size_t inc : specs[c].includes) {
        ancestors_[inc].insert(c);
        ancestors_[inc].insert(ancestors_[c].begin(), ancestors_[c].end());
      }
  }

  // `direct` and every category that includes one of them, sorted.
  std::vector<std::size_t> Close(const std::set<std::size_t>& direct) const {
    std::set<std::size_t> all = direct;
    for (std::size_t c : direct) all.insert(ancestors_[c].begin(), ancestors_[c].end());
    return std::vector<std::size_t>(all.begin(), all.end());
  }

 private:
  std::vector<std::set<std::size_t>> ancestors_;
};

// Whether `w` matches one of `spec`'s own rules (words, prefixes, suffixes,
// digits), ignoring includes and exceptions.
bool MatchesOwnRules(const CategorySpec& spec, const std::string& w) {
  if (spec.words.count(w)) return true;
  for (const auto& p : spec.prefixes)
    if (w.starts_with(p)) return true;
  for (const auto& s : spec.suffixes)
    if (w.size() >= s.size() + spec.min_stem && w.ends_with(s)) return true;
  return spec.digits && !w.empty() && IsAsciiDigit(w[0]);
}

// Per-thread buffers of Encode(), reused so that typical calls allocate
// nothing beyond what TokenizeWords needs.
struct Scratch {
  std::vector<std::string> tokens;
  std::vector<std::uint32_t> counts;  // per category
  std::vector<std::uint64_t> stamp;   // per category: last `tick` it was counted
  std::uint64_t tick = 0;
  std::vector<std::uint32_t> ids;     // per token: type id
  std::vector<std::uint32_t> first;   // per type: first token index
  std::vector<std::uint32_t> slots;   // open-addressing table of type ids
  std::vector<std::uint32_t> freq;    // per type
  std::vector<std::uint32_t> window;  // per type, MATTR window counts
  std::vector<std::uint64_t> bigrams;
};

Scratch& LocalScratch() {
  thread_local Scratch s;
  return s;
}

constexpr std::uint32_t kEmptySlot = 0xFFFFFFFFu;

// Counts of the token sequence that the measures are computed from.
struct TokenStats {
  std::size_t types = 0;       // V
  std::size_t hapaxes = 0;     // V1: types seen once
  std::size_t chars = 0;       // code points
  std::size_t long_words = 0;  // tokens longer than kLexicalLongWordLength
  std::size_t immediate = 0;   // tokens equal to the one before
  std::size_t bigram_repeats = 0;
};

// Gives every token a type id (s.ids; s.first holds each type's first
// token) by open addressing (capacity >= 2n, so probes stay short), and
// counts code points, long words and immediate repeats.
inline void AssignTypeIds(const std::vector<std::string>& toks, Scratch& s, TokenStats* st) {
  const std::size_t n = toks.size();
  std::size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  s.slots.assign(cap, kEmptySlot);
  s.ids.resize(n);
  s.first.clear();
  for (std::size_t i = 0; i < n; ++i) {
    const std::string& tok = toks[i];
    std::size_t slot = static_cast<std::size_t>(Fnv1a64(tok)) & (cap - 1);
    while (true) {
      const std::uint32_t id = s.slots[slot];
      if (id == kEmptySlot) {
        s.slots[slot] = static_cast<std::uint32_t>(s.first.size());
        s.first.push_back(static_cast<std::uint32_t>(i));
        break;
      }
      if (toks[s.first[id]] == tok) break;
      slot = (slot + 1) & (cap - 1);
    }
    s.ids[i] = s.slots[slot];
    std::size_t cp = 0;
    for (char c : tok) cp += (static_cast<unsigned char>(c) & 0xC0) != 0x80 ? 1 : 0;
    st->chars += cp;
    st->long_words += cp > kLexicalLongWordLength ? 1 : 0;
    st->immediate += (i > 0 && s.ids[i] == s.ids[i - 1]) ? 1 : 0;
  }
}

// Type frequencies (s.freq), the number of types and of types seen once.
inline void CountTypes(Scratch& s, TokenStats* st) {
  st->types = s.first.size();
  s.freq.assign(st->types, 0);
  for (std::uint32_t id : s.ids) ++s.freq[id];
  for (std::uint32_t f : s.freq) st->hapaxes += f == 1 ? 1 : 0;
}

// Bigrams (of type ids) that occur again.
inline std::size_t CountRepeatedBigrams(Scratch& s, std::size_t n) {
  if (n < 2) return 0;
  s.bigrams.resize(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i)
    s.bigrams[i] = (static_cast<std::uint64_t>(s.ids[i]) << 32) | s.ids[i + 1];
  std::sort(s.bigrams.begin(), s.bigrams.end());
  const auto distinct =
      static_cast<std::size_t>(std::unique(s.bigrams.begin(), s.bigrams.end()) - s.bigrams.begin());
  return (n - 1) - distinct;
}

// Moving-average type-token ratio over windows of kLexicalMattrWindow
// tokens; `ttr` for texts no longer than one window.
inline double MovingAverageTtr(Scratch& s, std::size_t n, std::size_t types, double ttr) {
  if (n <= kLexicalMattrWindow) return ttr;
  constexpr std::size_t w = kLexicalMattrWindow;
  s.window.assign(types, 0);
  std::size_t distinct = 0, sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (s.window[s.ids[i]]++ == 0) ++distinct;
    if (i >= w && --s.window[s.ids[i - w]] == 0) --distinct;
    if (i + 1 >= w) sum += distinct;
  }
  return static_cast<double>(sum) / (static_cast<double>(n - w + 1) * static_cast<double>(w));
}

// Computes the measure dimensions m[0, kLexicalMeasureCount) of n tokens.
inline void ComputeMeasures(Scratch& s, std::size_t n, std::size_t covered, double um, double uh,
                            double* m) {
  TokenStats st;
  AssignTypeIds(s.tokens, s, &st);
  CountTypes(s, &st);
  st.bigram_repeats = CountRepeatedBigrams(s, n);
  const double dn = static_cast<double>(n);
  const double dv = static_cast<double>(st.types);
  const double ttr = dv / dn;
  // Honoré's R is undefined when every word occurs once (V1 == V); use V - 1.
  const double v1_eff = static_cast<double>(st.hapaxes == st.types ? st.types - 1 : st.hapaxes);
  m[kLogTokens] = std::log1p(dn);
  m[kMeanWordLength] = static_cast<double>(st.chars) / dn;
  m[kLongWordRate] = static_cast<double>(st.long_words) / dn;
  m[kDictCoverage] = static_cast<double>(covered) / dn;
  m[kTtr] = ttr;
  m[kMattr] = MovingAverageTtr(s, n, st.types, ttr);
  m[kBrunetW] = std::pow(dn, std::pow(dv, kBrunetExponent));
  m[kHonoreR] = 100.0 * std::log(dn) / (1.0 - v1_eff / dv);
  m[kRepeatImmediate] = static_cast<double>(st.immediate) / dn;
  m[kRepeatBigram] = n >= 2 ? static_cast<double>(st.bigram_repeats) / (dn - 1.0) : 0.0;
  m[kUmShare] = um + uh > 0 ? um / (um + uh) : 0.0;
}

}  // namespace

struct LexicalEncoder::Tables {
  struct Phrase {
    std::vector<std::string> rest;  // tokens after the first
    Span cats;
  };
  struct Word {
    Span cats;     // every category the word alone belongs to
    Span phrases;  // into `phrases`, longest first
  };
  struct Suffix {
    std::string suffix;
    std::size_t min_stem = 0;
    Span cats;
  };

  std::string id;
  std::vector<std::string> names;  // dimension names
  std::size_t categories = 0;
  std::size_t um = 0;  // category index of filler_um
  std::size_t uh = 0;  // category index of filler_uh

  std::vector<CategoryIndex> pool;  // storage of all Spans
  std::vector<Phrase> phrases;
  std::unordered_map<std::string, Word> words;  // every listed, excepted or phrase-initial word
  // Wildcard prefixes, sorted; parent = index of the longest proper prefix
  // that is also in the list (-1 if none); cats = categories of the prefix and
  // all its parents.
  std::vector<std::string> prefixes;
  std::vector<std::int32_t> prefix_parent;
  std::vector<Span> prefix_cats;
  std::vector<Suffix> suffixes;
  Span digit_cats;

  std::span<const CategoryIndex> Cats(Span s) const { return {pool.data() + s.begin, s.size}; }

  Span Store(const std::vector<std::size_t>& cats) {
    Span s{static_cast<std::uint32_t>(pool.size()), static_cast<std::uint32_t>(cats.size())};
    for (std::size_t c : cats) pool.push_back(static_cast<CategoryIndex>(c));
    return s;
  }

  // Calls visit(Span) for the rule matches of a word that is not in `words`
  // (prefixes, suffixes, digits). Spans may overlap; returns whether any matched.
  template <typename Visit>
  bool VisitRules(const std::string& tok, Visit&& visit) const {
    bool any = false;
    auto it = std::upper_bound(prefixes.begin(), prefixes.end(), tok);
    if (it != prefixes.begin()) {
      auto k = static_cast<std::int32_t>(it - prefixes.begin()) - 1;
      while (k >= 0 && !tok.starts_with(prefixes[static_cast<std::size_t>(k)]))
        k = prefix_parent[static_cast<std::size_t>(k)];
      if (k >= 0) {
        visit(prefix_cats[static_cast<std::size_t>(k)]);
        any = true;
      }
    }
    for (const Suffix& s : suffixes) {
      if (tok.size() >= s.suffix.size() + s.min_stem && tok.ends_with(s.suffix)) {
        visit(s.cats);
        any = true;
      }
    }
    if (digit_cats.size > 0 && !tok.empty() && IsAsciiDigit(tok[0])) {
      visit(digit_cats);
      any = true;
    }
    return any;
  }

  // Load and encode stages. They are members because Tables is private to
  // LexicalEncoder, so helpers outside it cannot name its records.

  // Dimension names, category count and the filler categories' indices.
  void AddNames(const std::vector<CategorySpec>& specs) {
    categories = specs.size();
    names = MeasureNameList();
    for (std::size_t c = 0; c < specs.size(); ++c) {
      names.push_back(specs[c].name);
      if (specs[c].name == kUmCategory) um = c;
      if (specs[c].name == kUhCategory) uh = c;
    }
  }

  using PhraseCats = std::map<std::vector<std::string>, std::set<std::size_t>>;
  using PhrasesByFirst = std::map<std::string, std::vector<const std::vector<std::string>*>>;

  // Stores the phrases of one first word, longest first; returns their span.
  Span StorePhrases(std::vector<const std::vector<std::string>*> list,
                    const PhraseCats& phrase_cats, const IncludeClosure& closure) {
    std::stable_sort(list.begin(), list.end(),
                     [](const auto* a, const auto* b) { return a->size() > b->size(); });
    Span span;
    span.begin = static_cast<std::uint32_t>(phrases.size());
    for (const auto* p : list) {
      Phrase rec;
      rec.rest.assign(p->begin() + 1, p->end());
      rec.cats = Store(closure.Close(phrase_cats.at(*p)));
      phrases.push_back(std::move(rec));
    }
    span.size = static_cast<std::uint32_t>(list.size());
    return span;
  }

  // The entry of word `w`: its categories and the phrases starting with it.
  // `member` is scratch space, one flag per category.
  Word MakeWord(const std::string& w, const std::vector<CategorySpec>& specs,
                const PhraseCats& phrase_cats, const PhrasesByFirst& by_first,
                const IncludeClosure& closure, std::vector<bool>* member) {
    std::set<std::size_t> cats;
    for (std::size_t c = 0; c < specs.size(); ++c) {
      bool m = MatchesOwnRules(specs[c], w);
      for (std::size_t inc : specs[c].includes) m = m || (*member)[inc];
      (*member)[c] = m && !specs[c].except.count(w);
      if ((*member)[c]) cats.insert(c);
    }
    Word entry;
    entry.cats = Store(std::vector<std::size_t>(cats.begin(), cats.end()));
    auto group = by_first.find(w);
    if (group != by_first.end()) entry.phrases = StorePhrases(group->second, phrase_cats, closure);
    return entry;
  }

  // One entry per word that needs its own (listed, excepted or
  // phrase-initial); phrases are one record per distinct phrase, grouped by
  // first word.
  void AddWords(const std::vector<CategorySpec>& specs, const IncludeClosure& closure) {
    PhraseCats phrase_cats;
    for (std::size_t c = 0; c < specs.size(); ++c)
      for (const auto& p : specs[c].phrases) phrase_cats[p].insert(c);
    PhrasesByFirst by_first;
    for (const auto& [p, cats] : phrase_cats) by_first[p.front()].push_back(&p);
    std::set<std::string> keys;
    for (const auto& spec : specs) {
      keys.insert(spec.words.begin(), spec.words.end());
      keys.insert(spec.except.begin(), spec.except.end());
    }
    for (const auto& [first, list] : by_first) keys.insert(first);
    std::vector<bool> member(specs.size());
    for (const std::string& w : keys)
      words.emplace(w, MakeWord(w, specs, phrase_cats, by_first, closure, &member));
  }

  // Index of the longest proper prefix of `p` already in `prefixes`; -1 if none.
  std::int32_t LongestListedPrefixOf(const std::string& p) const {
    std::int32_t parent = -1;
    for (std::size_t len = p.size() - 1; len >= kMinPrefixLength && parent < 0; --len) {
      auto it = std::lower_bound(prefixes.begin(), prefixes.end(), p.substr(0, len));
      if (it != prefixes.end() && *it == p.substr(0, len))
        parent = static_cast<std::int32_t>(it - prefixes.begin());
    }
    return parent;
  }

  // Prefixes (sorted by std::map), each with its parent chain folded in.
  void AddPrefixes(const std::vector<CategorySpec>& specs, const IncludeClosure& closure) {
    std::map<std::string, std::set<std::size_t>> prefix_direct;
    for (std::size_t c = 0; c < specs.size(); ++c)
      for (const auto& p : specs[c].prefixes) prefix_direct[p].insert(c);
    std::vector<std::set<std::size_t>> prefix_all;
    for (const auto& [p, direct] : prefix_direct) {
      const std::int32_t parent = LongestListedPrefixOf(p);
      std::set<std::size_t> all = direct;
      if (parent >= 0) all.insert(prefix_all[parent].begin(), prefix_all[parent].end());
      prefixes.push_back(p);
      prefix_parent.push_back(parent);
      prefix_cats.push_back(Store(closure.Close(all)));
      prefix_all.push_back(std::move(all));
    }
  }

  void AddSuffixesAndDigits(const std::vector<CategorySpec>& specs, const IncludeClosure& closure) {
    std::set<std::size_t> digit_direct;
    for (std::size_t c = 0; c < specs.size(); ++c) {
      for (const auto& s : specs[c].suffixes)
        suffixes.push_back({s, specs[c].min_stem, Store(closure.Close({c}))});
      if (specs[c].digits) digit_direct.insert(c);
    }
    digit_cats = Store(closure.Close(digit_direct));
  }

  // Counts the rule matches of a word not in `words`, each category once;
  // returns whether any rule matched.
  bool CountRuleMatches(const std::string& tok, Scratch& s) const {
    const std::uint64_t tick = ++s.tick;
    return VisitRules(tok, [&](Span span) {
      for (CategoryIndex c : Cats(span))
        if (s.stamp[c] != tick) {
          s.stamp[c] = tick;
          ++s.counts[c];
        }
    });
  }

  // Counts the longest phrase of `w` that starts at token i; returns its
  // length in tokens, 0 if none matches.
  std::size_t CountPhraseAt(const Word& w, const std::vector<std::string>& toks, std::size_t i,
                            Scratch& s) const {
    for (std::uint32_t k = 0; k < w.phrases.size; ++k) {
      const Phrase& p = phrases[w.phrases.begin + k];
      if (i + 1 + p.rest.size() > toks.size()) continue;
      if (std::equal(p.rest.begin(), p.rest.end(),
                     toks.begin() + static_cast<std::ptrdiff_t>(i + 1))) {
        for (CategoryIndex c : Cats(p.cats)) ++s.counts[c];
        return 1 + p.rest.size();
      }
    }
    return 0;
  }

  // Counts the categories of `toks` into s.counts; returns how many tokens
  // some category covers.
  std::size_t CountCategories(const std::vector<std::string>& toks, Scratch& s) const {
    s.counts.assign(categories, 0);
    if (s.stamp.size() < categories) s.stamp.resize(categories, 0);
    std::size_t covered = 0;
    for (std::size_t i = 0; i < toks.size();) {
      auto it = words.find(toks[i]);
      if (it == words.end()) {
        covered += CountRuleMatches(toks[i], s) ? 1 : 0;
        ++i;
        continue;
      }
      const Word& w = it->second;
      const std::size_t matched = CountPhraseAt(w, toks, i, s);
      if (matched > 0) {
        covered += matched;
        i += matched;
        continue;
      }
      for (CategoryIndex c : Cats(w.cats)) ++s.counts[c];
      covered += w.cats.size > 0 ? 1 : 0;
      ++i;
    }
    return covered;
  }
};

LexicalEncoder::LexicalEncoder(std::unique_ptr<const Tables> tables) : t_(std::move(tables)) {}
LexicalEncoder::~LexicalEncoder() = default;

const std::vector<std::string>& LexicalEncoder::MeasureNames() { return MeasureNameList(); }

std::string LexicalEncoder::DefaultCategoriesPath() {
  const char* env = std::getenv("SCREENER_SCHEMA_DIR");
  if (env && *env) return std::string(env) + "/" + kCategoriesFileName;
#if defined(SCREENER_SCHEMA_DIR_DEFAULT)
  return std::string(SCREENER_SCHEMA_DIR_DEFAULT) + "/" + kCategoriesFileName;
#elif defined(SCREENER_SOURCE_SCHEMA_DIR)
  return std::string(SCREENER_SOURCE_SCHEMA_DIR) + "/" + kCategoriesFileName;
#else
  // screener_models is not given the schema dir; the catalogue lives there.
  return (std::filesystem::path(DefaultCataloguePath()).parent_path() / kCategoriesFileName)
      .string();
#endif
}

Result<std::unique_ptr<LexicalEncoder>> LexicalEncoder::Load(const std::string& categories_path) {
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(categories_path));
  return FromJson(text, categories_path);
}

Result<std::unique_ptr<LexicalEncoder>> LexicalEncoder::FromJson(std::string_view json_text,
                                                                 std::string_view source) {
  std::vector<CategorySpec> specs;
  SCREENER_RETURN_IF_ERROR(ParseCategoriesDocument(json_text, std::string(source), &specs));
  auto t = std::make_unique<Tables>();
  t->id = kIdPrefix + Sha256Hex(json_text).substr(0, kIdHashDigits);
  t->AddNames(specs);
  const IncludeClosure closure(specs);
  t->AddWords(specs, closure);
  t->AddPrefixes(specs, closure);
  t->AddSuffixesAndDigits(specs, closure);
  return std::unique_ptr<LexicalEncoder>(new LexicalEncoder(std::move(t)));
}

const std::string& LexicalEncoder::id() const { return t_->id; }

std::size_t LexicalEncoder::dim() const { return t_->names.size(); }

std::size_t LexicalEncoder::category_count() const { return t_->categories; }

std::vector<std::string> LexicalEncoder::dimension_names() const { return t_->names; }

std::optional<std::size_t> LexicalEncoder::DimensionIndex(std::string_view name) const {
  for (std::size_t i = 0; i < t_->names.size(); ++i)
    if (t_->names[i] == name) return i;
  return std::nullopt;
}

Status LexicalEncoder::Encode(std::string_view text, float* out) const {
  const Tables& t = *t_;
  std::fill(out, out + dim(), 0.0f);
  std::size_t bad = 0;
  if (!IsValidUtf8(text, &bad))
    return Status::InvalidArgument("lexical encoder: text is not valid UTF-8 (byte " +
                                   std::to_string(bad) + ")");
  Scratch& s = LocalScratch();
  TokenizeWords(text, &s.tokens);
  const std::size_t n = s.tokens.size();
  if (n == 0) return Status::Ok();
  const std::size_t covered = t.CountCategories(s.tokens, s);
  double m[kLexicalMeasureCount];
  ComputeMeasures(s, n, covered, s.counts[t.um], s.counts[t.uh], m);
  const double dn = static_cast<double>(n);
  auto put = [](double x) { return std::isfinite(x) ? static_cast<float>(x) : 0.0f; };
  for (std::size_t k = 0; k < kLexicalMeasureCount; ++k) out[k] = put(m[k]);
  for (std::size_t c = 0; c < t.categories; ++c)
    out[kLexicalMeasureCount + c] = put(static_cast<double>(s.counts[c]) / dn);
  return Status::Ok();
}

}  // namespace screener
