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

// Parses category object `j`; `index` maps names of earlier categories to
// their positions. Returns an error message (without location) or "".
std::string ParseCategory(const nlohmann::json& j, const std::map<std::string, std::size_t>& index,
                          CategorySpec* spec) {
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

  // Words, prefixes and phrases.
  if (!j.contains("words")) return "needs a \"words\" array";
  std::vector<std::string> entries;
  if (std::string e = StringArray(j, "words", &entries); !e.empty()) return e;
  std::set<std::string> seen;
  for (const std::string& entry : entries) {
    if (entry.empty()) return "empty entry in \"words\"";
    if (!seen.insert(entry).second) return "duplicate entry " + Quoted(entry);
    const std::size_t star = entry.find('*');
    const bool phrase = entry.find(' ') != std::string::npos;
    if (star != std::string::npos) {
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

  // Includes.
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
  if (entries.empty() && spec->includes.empty())
    return "empty word list (give \"words\" or \"includes\")";

  // Suffix rules.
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

  // Exceptions.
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
  const std::string src(source);
  auto fail = [&](const std::string& msg) { return Status::InvalidArgument(src + ": " + msg); };

  std::vector<CategorySpec> specs;
  try {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(json_text);
    } catch (const nlohmann::json::parse_error& e) {
      return fail(std::string("not valid JSON: ") + e.what());
    }
    if (!doc.is_object()) return fail("top level must be an object");
    if (std::string k = UnknownKey(doc, {"format", "version", "description", "categories"});
        !k.empty())
      return fail("unknown field \"" + k + "\"");
    if (doc.contains("description") && !doc["description"].is_string())
      return fail("\"description\" must be a string");
    if (!doc.contains("format") || !doc["format"].is_string() ||
        doc["format"].get<std::string>() != kFormat)
      return fail("\"format\" must be \"" + std::string(kFormat) + "\"");
    if (!doc.contains("version") || !doc["version"].is_number_integer())
      return fail("\"version\" must be an integer");
    if (doc["version"].get<std::int64_t>() != kLexicalCategoriesVersion)
      return fail("unsupported version " + doc["version"].dump() + " (this build reads " +
                  std::to_string(kLexicalCategoriesVersion) + ")");
    if (!doc.contains("categories") || !doc["categories"].is_array() || doc["categories"].empty())
      return fail("\"categories\" must be a non-empty array");
    if (doc["categories"].size() > kMaxCategories)
      return fail("more than " + std::to_string(kMaxCategories) + " categories");

    std::map<std::string, std::size_t> index;
    for (std::size_t i = 0; i < doc["categories"].size(); ++i) {
      const auto& j = doc["categories"][i];
      CategorySpec spec;
      std::string err = ParseCategory(j, index, &spec);
      if (!err.empty()) {
        std::string where = "category " + std::to_string(i);
        if (!spec.name.empty()) where += " " + Quoted(spec.name);
        return fail(where + ": " + err);
      }
      index.emplace(spec.name, i);
      specs.push_back(std::move(spec));
    }
    for (const char* required : {kUmCategory, kUhCategory})
      if (!index.count(required))
        return fail(std::string("missing category '") + required +
                    "' (the um_share measure needs filler_um and filler_uh)");
  } catch (const nlohmann::json::exception& e) {
    return fail(std::string("unexpected JSON structure: ") + e.what());
  }

  auto t = std::make_unique<Tables>();
  const std::size_t n = specs.size();
  t->id = kIdPrefix + Sha256Hex(json_text).substr(0, kIdHashDigits);
  t->categories = n;
  t->names = MeasureNameList();
  for (std::size_t c = 0; c < n; ++c) {
    t->names.push_back(specs[c].name);
    if (specs[c].name == kUmCategory) t->um = c;
    if (specs[c].name == kUhCategory) t->uh = c;
  }

  // ancestors[c]: every category that includes c, directly or through others.
  // Includes point to earlier categories, so walking backwards finds each
  // category's parents' ancestors already complete.
  std::vector<std::set<std::size_t>> ancestors(n);
  for (std::size_t c = n; c-- > 0;)
    for (std::size_t inc : specs[c].includes) {
      ancestors[inc].insert(c);
      ancestors[inc].insert(ancestors[c].begin(), ancestors[c].end());
    }
  auto closed = [&](const std::set<std::size_t>& direct) {
    std::set<std::size_t> all = direct;
    for (std::size_t c : direct) all.insert(ancestors[c].begin(), ancestors[c].end());
    return std::vector<std::size_t>(all.begin(), all.end());
  };

  // Phrases: one record per distinct phrase, grouped by first word, longest first.
  std::map<std::vector<std::string>, std::set<std::size_t>> phrase_cats;
  for (std::size_t c = 0; c < n; ++c)
    for (const auto& p : specs[c].phrases) phrase_cats[p].insert(c);
  std::map<std::string, std::vector<const std::vector<std::string>*>> by_first;
  for (const auto& [p, cats] : phrase_cats) by_first[p.front()].push_back(&p);

  // Every word that needs its own entry.
  std::set<std::string> keys;
  for (const auto& spec : specs) {
    keys.insert(spec.words.begin(), spec.words.end());
    keys.insert(spec.except.begin(), spec.except.end());
  }
  for (const auto& [first, list] : by_first) keys.insert(first);

  std::vector<bool> member(n);
  for (const std::string& w : keys) {
    std::set<std::size_t> cats;
    for (std::size_t c = 0; c < n; ++c) {
      bool m = MatchesOwnRules(specs[c], w);
      for (std::size_t inc : specs[c].includes) m = m || member[inc];
      member[c] = m && !specs[c].except.count(w);
      if (member[c]) cats.insert(c);
    }
    Tables::Word entry;
    entry.cats = t->Store(std::vector<std::size_t>(cats.begin(), cats.end()));
    auto group = by_first.find(w);
    if (group != by_first.end()) {
      auto list = group->second;
      std::stable_sort(list.begin(), list.end(),
                       [](const auto* a, const auto* b) { return a->size() > b->size(); });
      entry.phrases.begin = static_cast<std::uint32_t>(t->phrases.size());
      for (const auto* p : list) {
        Tables::Phrase rec;
        rec.rest.assign(p->begin() + 1, p->end());
        rec.cats = t->Store(closed(phrase_cats[*p]));
        t->phrases.push_back(std::move(rec));
      }
      entry.phrases.size = static_cast<std::uint32_t>(list.size());
    }
    t->words.emplace(w, entry);
  }

  // Prefixes (sorted by std::map), each with its parent chain folded in.
  std::map<std::string, std::set<std::size_t>> prefix_direct;
  for (std::size_t c = 0; c < n; ++c)
    for (const auto& p : specs[c].prefixes) prefix_direct[p].insert(c);
  std::vector<std::set<std::size_t>> prefix_all;
  for (const auto& [p, direct] : prefix_direct) {
    std::int32_t parent = -1;
    for (std::size_t len = p.size() - 1; len >= kMinPrefixLength && parent < 0; --len) {
      auto it = std::lower_bound(t->prefixes.begin(), t->prefixes.end(), p.substr(0, len));
      if (it != t->prefixes.end() && *it == p.substr(0, len))
        parent = static_cast<std::int32_t>(it - t->prefixes.begin());
    }
    std::set<std::size_t> all = direct;
    if (parent >= 0) all.insert(prefix_all[parent].begin(), prefix_all[parent].end());
    t->prefixes.push_back(p);
    t->prefix_parent.push_back(parent);
    t->prefix_cats.push_back(t->Store(closed(all)));
    prefix_all.push_back(std::move(all));
  }

  std::set<std::size_t> digit_direct;
  for (std::size_t c = 0; c < n; ++c) {
    for (const auto& s : specs[c].suffixes)
      t->suffixes.push_back({s, specs[c].min_stem, t->Store(closed({c}))});
    if (specs[c].digits) digit_direct.insert(c);
  }
  t->digit_cats = t->Store(closed(digit_direct));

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
  const std::vector<std::string>& toks = s.tokens;
  const std::size_t n = toks.size();
  if (n == 0) return Status::Ok();

  // Categories.
  s.counts.assign(t.categories, 0);
  if (s.stamp.size() < t.categories) s.stamp.resize(t.categories, 0);
  std::size_t covered = 0;
  for (std::size_t i = 0; i < n;) {
    auto it = t.words.find(toks[i]);
    if (it == t.words.end()) {
      const std::uint64_t tick = ++s.tick;
      const bool any = t.VisitRules(toks[i], [&](Span span) {
        for (CategoryIndex c : t.Cats(span))
          if (s.stamp[c] != tick) {
            s.stamp[c] = tick;
            ++s.counts[c];
          }
      });
      covered += any ? 1 : 0;
      ++i;
      continue;
    }
    const Tables::Word& w = it->second;
    std::size_t matched = 0;
    for (std::uint32_t k = 0; k < w.phrases.size && matched == 0; ++k) {
      const Tables::Phrase& p = t.phrases[w.phrases.begin + k];
      if (i + 1 + p.rest.size() > n) continue;
      if (std::equal(p.rest.begin(), p.rest.end(),
                     toks.begin() + static_cast<std::ptrdiff_t>(i + 1))) {
        for (CategoryIndex c : t.Cats(p.cats)) ++s.counts[c];
        matched = 1 + p.rest.size();
      }
    }
    if (matched > 0) {
      covered += matched;
      i += matched;
      continue;
    }
    for (CategoryIndex c : t.Cats(w.cats)) ++s.counts[c];
    covered += w.cats.size > 0 ? 1 : 0;
    ++i;
  }

  // Types: ids by open addressing (capacity >= 2n, so probes stay short).
  std::size_t cap = 16;
  while (cap < 2 * n) cap <<= 1;
  s.slots.assign(cap, kEmptySlot);
  s.ids.resize(n);
  s.first.clear();
  std::size_t chars = 0, long_words = 0, immediate = 0;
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
    chars += cp;
    long_words += cp > kLexicalLongWordLength ? 1 : 0;
    immediate += (i > 0 && s.ids[i] == s.ids[i - 1]) ? 1 : 0;
  }
  const std::size_t v = s.first.size();
  s.freq.assign(v, 0);
  for (std::uint32_t id : s.ids) ++s.freq[id];
  std::size_t v1 = 0;
  for (std::uint32_t f : s.freq) v1 += f == 1 ? 1 : 0;

  std::size_t bigram_repeats = 0;
  if (n >= 2) {
    s.bigrams.resize(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i)
      s.bigrams[i] = (static_cast<std::uint64_t>(s.ids[i]) << 32) | s.ids[i + 1];
    std::sort(s.bigrams.begin(), s.bigrams.end());
    const auto distinct = static_cast<std::size_t>(std::unique(s.bigrams.begin(), s.bigrams.end()) -
                                                   s.bigrams.begin());
    bigram_repeats = (n - 1) - distinct;
  }

  const double dn = static_cast<double>(n);
  const double dv = static_cast<double>(v);
  const double ttr = dv / dn;
  double mattr = ttr;
  if (n > kLexicalMattrWindow) {
    constexpr std::size_t w = kLexicalMattrWindow;
    s.window.assign(v, 0);
    std::size_t distinct = 0, sum = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (s.window[s.ids[i]]++ == 0) ++distinct;
      if (i >= w && --s.window[s.ids[i - w]] == 0) --distinct;
      if (i + 1 >= w) sum += distinct;
    }
    mattr = static_cast<double>(sum) / (static_cast<double>(n - w + 1) * static_cast<double>(w));
  }
  // Honoré's R is undefined when every word occurs once (V1 == V); use V - 1.
  const double v1_eff = static_cast<double>(v1 == v ? v - 1 : v1);
  const double um = s.counts[t.um], uh = s.counts[t.uh];

  double m[kLexicalMeasureCount];
  m[kLogTokens] = std::log1p(dn);
  m[kMeanWordLength] = static_cast<double>(chars) / dn;
  m[kLongWordRate] = static_cast<double>(long_words) / dn;
  m[kDictCoverage] = static_cast<double>(covered) / dn;
  m[kTtr] = ttr;
  m[kMattr] = mattr;
  m[kBrunetW] = std::pow(dn, std::pow(dv, kBrunetExponent));
  m[kHonoreR] = 100.0 * std::log(dn) / (1.0 - v1_eff / dv);
  m[kRepeatImmediate] = static_cast<double>(immediate) / dn;
  m[kRepeatBigram] = n >= 2 ? static_cast<double>(bigram_repeats) / (dn - 1.0) : 0.0;
  m[kUmShare] = um + uh > 0 ? um / (um + uh) : 0.0;

  auto put = [](double x) { return std::isfinite(x) ? static_cast<float>(x) : 0.0f; };
  for (std::size_t k = 0; k < kLexicalMeasureCount; ++k) out[k] = put(m[k]);
  for (std::size_t c = 0; c < t.categories; ++c)
    out[kLexicalMeasureCount + c] = put(static_cast<double>(s.counts[c]) / dn);
  return Status::Ok();
}

}  // namespace screener
