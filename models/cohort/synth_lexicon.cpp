#include "models/cohort/synth_lexicon.h"

#include <array>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <set>

#include "models/cohort/synth_text.h"

namespace screener::synth {
namespace {

constexpr std::array<std::string_view, kFactCount> kFactNames = {
    "job",
    "workplace",
    "task",
    "first_job",
    "wage",
    "start_age",
    "start_year",
    "years_worked",
    "retire_year",
    "years_retired",
    "grad_year",
    "spouse",
    "spouse_rel",
    "met_year",
    "met_age",
    "met_where",
    "married_year",
    "years_married",
    "spouse_death_year",
    "child",
    "child_rel",
    "child_town",
    "children",
    "num_children",
    "grandchild",
    "grandchild_rel",
    "num_grandchildren",
    "sibling",
    "sibling_rel",
    "num_siblings",
    "member",
    "member_rel",
    "member_town",
    "hometown",
    "town",
    "years_here",
    "moved_year",
    "place",
    "asked_place",
    "trip_year",
    "trip_days",
    "store",
    "meal_place",
    "friend",
    "weekday",
    "duration",
    "clock",
    "activity",
    "food",
    "hobby",
    "hobby2",
    "hobby_detail",
    "hobby_years",
    "show",
    "show_plot",
    "movie",
    "book",
    "music",
    "pet",
    "pet_name",
    "pet_years",
    "pet_he",
    "pet_him",
    "pet_his",
    "age",
    "social_topic",
    "new_tech",
    "tech_problem",
    "pic_unit",
    "pic_object",
    "pic_use",
    "pic_year",
    "pic_year2",
    "pic_decade",
    "pic_place",
    "pic_count",
    "pic_people",
    "married",
    "widowed",
    "kids",
    "nokids",
    "grandkids",
    "pets",
    "nopets",
    "been",
    "notbeen",
    "siblings",
    "nosiblings",
    "prebirth",
    "postbirth",
};

}  // namespace

int LookupFact(std::string_view name) {
  for (std::size_t i = 0; i < kFactNames.size(); ++i)
    if (kFactNames[i] == name) return static_cast<int>(i);
  return -1;
}

// ---------------------------------------------------------------------------
// Loader. Each Read* function checks one object of the document and reports
// the first problem as "<source>:<path>: <problem>".
// ---------------------------------------------------------------------------
namespace {

using Json = nlohmann::json;

// What a field's strings are: templates are compiled to check them.
enum class Text { kPlain, kTemplate };

struct Ctx {
  std::string_view source;
  Status Error(const std::string& path, const std::string& problem) const {
    return Status::InvalidArgument(std::string(source) + ":" + path + ": " + problem);
  }
};

std::string Shown(const Json& v) {
  std::string s = v.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

std::string Join(const std::string& path, std::string_view field) {
  return path.empty() ? std::string(field) : path + "." + std::string(field);
}

// `obj` is an object with exactly the fields `names`.
Status CheckFields(const Ctx& ctx, const Json& obj, const std::string& path,
                   std::initializer_list<std::string_view> names) {
  if (!obj.is_object()) return ctx.Error(path, "expected an object, got " + Shown(obj));
  for (std::string_view n : names)
    if (!obj.contains(n)) return ctx.Error(Join(path, n), "missing field");
  for (const auto& [key, value] : obj.items())
    if (std::find(names.begin(), names.end(), key) == names.end())
      return ctx.Error(Join(path, key), "unknown field");
  return Status::Ok();
}

Status CheckTemplate(const Ctx& ctx, const std::string& path, const std::string& text) {
  Template t;
  std::string err;
  if (!CompileTemplate(text, &LookupFact, &t, &err))
    return ctx.Error(path, "template does not compile: " + err);
  return Status::Ok();
}

Status ReadString(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
                  std::string* out, bool allow_empty = false) {
  const Json& v = obj.at(name);
  if (!v.is_string() || (!allow_empty && v.get_ref<const std::string&>().empty()))
    return ctx.Error(Join(path, name), "expected a non-empty string, got " + Shown(v));
  *out = v.get<std::string>();
  return Status::Ok();
}

Status ReadBool(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
                bool* out) {
  const Json& v = obj.at(name);
  if (!v.is_boolean())
    return ctx.Error(Join(path, name), "expected true or false, got " + Shown(v));
  *out = v.get<bool>();
  return Status::Ok();
}

Status ReadNumber(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
                  double lo, double hi, double* out) {
  const Json& v = obj.at(name);
  if (!v.is_number() || !(v.get<double>() >= lo && v.get<double>() <= hi))
    return ctx.Error(Join(path, name), "expected a number in [" + Json(lo).dump() + ", " +
                                           Json(hi).dump() + "], got " + Shown(v));
  *out = v.get<double>();
  return Status::Ok();
}

Status ReadInt(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
               int lo, int hi, int* out) {
  const Json& v = obj.at(name);
  if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
    return ctx.Error(Join(path, name), "expected an integer in [" + std::to_string(lo) + ", " +
                                           std::to_string(hi) + "], got " + Shown(v));
  *out = v.get<int>();
  return Status::Ok();
}

// A list of non-empty strings; non-empty itself unless `allow_empty`.
Status ReadStrings(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
                   Text text, std::vector<std::string>* out, bool allow_empty = false) {
  const std::string field = Join(path, name);
  const Json& v = obj.at(name);
  if (!v.is_array() || (!allow_empty && v.empty()))
    return ctx.Error(field, "expected a non-empty list of strings, got " + Shown(v));
  out->clear();
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string at = field + "[" + std::to_string(i) + "]";
    if (!v[i].is_string() || v[i].get_ref<const std::string&>().empty())
      return ctx.Error(at, "expected a non-empty string, got " + Shown(v[i]));
    out->push_back(v[i].get<std::string>());
    if (text == Text::kTemplate) SCREENER_RETURN_IF_ERROR(CheckTemplate(ctx, at, out->back()));
  }
  return Status::Ok();
}

// Calls read(ctx, element, "<path>.<name>[i]", &out[i]) for each element of
// the non-empty list obj[name].
template <typename T, typename F>
Status ReadList(const Ctx& ctx, const Json& obj, const std::string& path, std::string_view name,
                std::vector<T>* out, F read) {
  const std::string field = Join(path, name);
  const Json& v = obj.at(name);
  if (!v.is_array() || v.empty())
    return ctx.Error(field, "expected a non-empty list, got " + Shown(v));
  out->assign(v.size(), T{});
  for (std::size_t i = 0; i < v.size(); ++i)
    SCREENER_RETURN_IF_ERROR(read(ctx, v[i], field + "[" + std::to_string(i) + "]", &(*out)[i]));
  return Status::Ok();
}

Status ReadIntent(const Ctx& ctx, const Json& j, const std::string& path, IntentSource* in) {
  SCREENER_RETURN_IF_ERROR(CheckFields(
      ctx, j, path, {"key", "weight", "recall", "description", "length", "like", "main", "more"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "key", &in->key));
  SCREENER_RETURN_IF_ERROR(ReadNumber(ctx, j, path, "weight", 0.0, 1.0, &in->weight));
  SCREENER_RETURN_IF_ERROR(ReadBool(ctx, j, path, "recall", &in->recall));
  SCREENER_RETURN_IF_ERROR(ReadBool(ctx, j, path, "description", &in->description));
  SCREENER_RETURN_IF_ERROR(ReadNumber(ctx, j, path, "length", 0.1, 20.0, &in->length));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "like", &in->like, /*allow_empty=*/true));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "main", Text::kTemplate, &in->main));
  return ReadStrings(ctx, j, path, "more", Text::kTemplate, &in->more, /*allow_empty=*/true);
}

// Keys are unique and every `like` names an intent.
Status CheckIntentKeys(const Ctx& ctx, const std::vector<IntentSource>& intents) {
  std::set<std::string_view> keys;
  for (std::size_t i = 0; i < intents.size(); ++i)
    if (!keys.insert(intents[i].key).second)
      return ctx.Error("intents[" + std::to_string(i) + "].key",
                       "duplicate key \"" + intents[i].key + "\"");
  for (std::size_t i = 0; i < intents.size(); ++i)
    if (!intents[i].like.empty() && !keys.contains(intents[i].like))
      return ctx.Error("intents[" + std::to_string(i) + "].like",
                       "names no intent: \"" + intents[i].like + "\"");
  return Status::Ok();
}

Status ReadClauses(const Ctx& ctx, const Json& j, ClausePools* c) {
  const std::string path = "clauses";
  SCREENER_RETURN_IF_ERROR(
      CheckFields(ctx, j, path,
                  {"drift", "forget", "empty_picture", "short_tags", "forget_tags", "openers",
                   "closers", "empty_tags", "connectives"}));
  const auto T = Text::kTemplate, P = Text::kPlain;
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "drift", T, &c->drift));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "forget", T, &c->forget));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "empty_picture", T, &c->empty_picture));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "short_tags", T, &c->short_tags));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "forget_tags", T, &c->forget_tags));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "openers", P, &c->openers));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "closers", P, &c->closers));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "empty_tags", P, &c->empty_tags));
  return ReadStrings(ctx, j, path, "connectives", P, &c->connectives);
}

Status ReadOccupation(const Ctx& ctx, const Json& j, const std::string& path, Occupation* o) {
  SCREENER_RETURN_IF_ERROR(
      CheckFields(ctx, j, path, {"lexicon", "in_catalogue", "job", "workplaces", "tasks"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "lexicon", &o->lexicon));
  SCREENER_RETURN_IF_ERROR(ReadBool(ctx, j, path, "in_catalogue", &o->in_catalogue));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "job", &o->job));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "workplaces", Text::kPlain, &o->workplaces));
  return ReadStrings(ctx, j, path, "tasks", Text::kPlain, &o->tasks);
}

Status ReadHobby(const Ctx& ctx, const Json& j, const std::string& path, Hobby* h) {
  SCREENER_RETURN_IF_ERROR(CheckFields(ctx, j, path, {"name", "in_catalogue", "details"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "name", &h->name));
  SCREENER_RETURN_IF_ERROR(ReadBool(ctx, j, path, "in_catalogue", &h->in_catalogue));
  return ReadStrings(ctx, j, path, "details", Text::kPlain, &h->details);
}

Status ReadShow(const Ctx& ctx, const Json& j, const std::string& path, Show* s) {
  SCREENER_RETURN_IF_ERROR(CheckFields(ctx, j, path, {"name", "in_catalogue", "plot"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "name", &s->name));
  SCREENER_RETURN_IF_ERROR(ReadBool(ctx, j, path, "in_catalogue", &s->in_catalogue));
  return ReadString(ctx, j, path, "plot", &s->plot);
}

Status ReadPictureObject(const Ctx& ctx, const Json& j, const std::string& path, PictureObject* o) {
  SCREENER_RETURN_IF_ERROR(CheckFields(ctx, j, path, {"name", "use"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "name", &o->name));
  return ReadString(ctx, j, path, "use", &o->use);
}

Status ReadPicture(const Ctx& ctx, const Json& j, const std::string& path, Picture* p) {
  SCREENER_RETURN_IF_ERROR(CheckFields(ctx, j, path,
                                       {"name", "units", "objects", "year_lo", "year_hi", "places",
                                        "people", "capacity_lo", "capacity_hi"}));
  SCREENER_RETURN_IF_ERROR(ReadString(ctx, j, path, "name", &p->name));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "units", Text::kPlain, &p->units));
  SCREENER_RETURN_IF_ERROR(ReadList(ctx, j, path, "objects", &p->objects, ReadPictureObject));
  SCREENER_RETURN_IF_ERROR(ReadInt(ctx, j, path, "year_lo", 1850, 2016, &p->year_lo));
  SCREENER_RETURN_IF_ERROR(ReadInt(ctx, j, path, "year_hi", p->year_lo, 2016, &p->year_hi));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "places", Text::kPlain, &p->places));
  SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, path, "people", Text::kPlain, &p->people));
  SCREENER_RETURN_IF_ERROR(ReadInt(ctx, j, path, "capacity_lo", 0, 100000, &p->capacity_lo));
  return ReadInt(ctx, j, path, "capacity_hi", p->capacity_lo, 100000, &p->capacity_hi);
}

// The word lists, in the order of WordLists.
Status ReadWords(const Ctx& ctx, const Json& j, WordLists* w) {
  const std::pair<std::string_view, std::vector<std::string>*> lists[] = {
      {"female_names", &w->female_names},
      {"male_names", &w->male_names},
      {"child_female_names", &w->child_female_names},
      {"child_male_names", &w->child_male_names},
      {"grandchild_female_names", &w->grandchild_female_names},
      {"grandchild_male_names", &w->grandchild_male_names},
      {"pet_names", &w->pet_names},
      {"pet_kinds", &w->pet_kinds},
      {"hometowns", &w->hometowns},
      {"towns", &w->towns},
      {"child_towns", &w->child_towns},
      {"travel_places", &w->travel_places},
      {"stores", &w->stores},
      {"meal_places", &w->meal_places},
      {"first_jobs", &w->first_jobs},
      {"met_wheres", &w->met_wheres},
      {"activities", &w->activities},
      {"foods", &w->foods},
      {"movies", &w->movies},
      {"books", &w->books},
      {"music_kinds", &w->music_kinds},
      {"weekdays", &w->weekdays},
      {"clocks", &w->clocks},
      {"wages", &w->wages},
      {"durations", &w->durations}};
  if (!j.is_object()) return ctx.Error("words", "expected an object, got " + Shown(j));
  for (const auto& item : j.items()) {
    const std::string& key = item.key();  // (clang 14 cannot capture a structured binding)
    if (std::none_of(std::begin(lists), std::end(lists),
                     [&](const auto& l) { return l.first == key; }))
      return ctx.Error("words." + key, "unknown field");
  }
  for (const auto& [name, out] : lists) {
    if (!j.contains(name)) return ctx.Error(Join("words", name), "missing field");
    SCREENER_RETURN_IF_ERROR(ReadStrings(ctx, j, "words", name, Text::kPlain, out));
  }
  return Status::Ok();
}

Status ReadHeader(const Ctx& ctx, const Json& doc) {
  SCREENER_RETURN_IF_ERROR(CheckFields(ctx, doc, "",
                                       {"format", "version", "intents", "clauses", "occupations",
                                        "hobbies", "shows", "pictures", "words"}));
  if (doc["format"] != "screener-synth-lexicon")
    return ctx.Error("format", "expected \"screener-synth-lexicon\", got " + Shown(doc["format"]));
  if (doc["version"] != 1) return ctx.Error("version", "expected 1, got " + Shown(doc["version"]));
  return Status::Ok();
}

Status ReadLexicon(const Ctx& ctx, const Json& doc, Lexicon* lex) {
  SCREENER_RETURN_IF_ERROR(ReadHeader(ctx, doc));
  SCREENER_RETURN_IF_ERROR(ReadList(ctx, doc, "", "intents", &lex->intents, ReadIntent));
  SCREENER_RETURN_IF_ERROR(CheckIntentKeys(ctx, lex->intents));
  SCREENER_RETURN_IF_ERROR(ReadClauses(ctx, doc["clauses"], &lex->clauses));
  SCREENER_RETURN_IF_ERROR(
      ReadList(ctx, doc, "", "occupations", &lex->occupations, ReadOccupation));
  SCREENER_RETURN_IF_ERROR(ReadList(ctx, doc, "", "hobbies", &lex->hobbies, ReadHobby));
  SCREENER_RETURN_IF_ERROR(ReadList(ctx, doc, "", "shows", &lex->shows, ReadShow));
  SCREENER_RETURN_IF_ERROR(ReadList(ctx, doc, "", "pictures", &lex->pictures, ReadPicture));
  return ReadWords(ctx, doc["words"], &lex->words);
}

// models/cohort/lexicon.json as `constexpr std::string_view kEmbeddedLexicon`.
#include "synth_lexicon_json.inc"

}  // namespace

Result<Lexicon> ParseLexicon(std::string_view json_text, std::string_view source_name) {
  const Ctx ctx{source_name};
  Json doc;
  try {
    doc = Json::parse(json_text);
  } catch (const Json::parse_error& e) {
    return Status::InvalidArgument(std::string(source_name) + ": not valid JSON: " + e.what());
  }
  Lexicon lex;
  SCREENER_RETURN_IF_ERROR(ReadLexicon(ctx, doc, &lex));
  return lex;
}

Result<const Lexicon*> EmbeddedLexicon() {
  static const Result<Lexicon> kLexicon =
      ParseLexicon(kEmbeddedLexicon, "models/cohort/lexicon.json");
  if (!kLexicon.ok())
    return Status::Internal("embedded synthetic lexicon: " + kLexicon.status().message());
  return &kLexicon.value();
}

}  // namespace screener::synth
