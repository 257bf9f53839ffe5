#include "common/catalogue.h"

#include <array>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "common/corpus.h"
#include "common/hash.h"

namespace screener {
namespace {

constexpr std::array<std::string_view, kCategoryCount> kCategoryNames = {
    "greetings",    "activity_check", "living_situation", "travel",     "entertainment", "social",
    "picture",      "tech",           "occupation",       "hobbies",    "family",        "pets",
    "confirmation", "clarification",  "goodbye",          "unspecified"};

bool IsSlotNameChar(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }

bool IsIdValid(std::string_view id) {
  // ^[a-z_]+(\.[a-z0-9_]+)?$
  std::size_t dot = id.find('.');
  std::string_view head = id.substr(0, dot);
  if (head.empty()) return false;
  for (char c : head)
    if (!IsSlotNameChar(c)) return false;
  if (dot == std::string_view::npos) return true;
  std::string_view tail = id.substr(dot + 1);
  if (tail.empty()) return false;
  for (char c : tail)
    if (!(IsSlotNameChar(c) || (c >= '0' && c <= '9'))) return false;
  return true;
}

// Extracts the <slot> names of `text` in order. Returns an error message for
// an unbalanced or malformed placeholder.
std::string ExtractSlots(std::string_view text, std::vector<std::string>* slots) {
  slots->clear();
  std::size_t i = 0;
  while (i < text.size()) {
    if (text[i] == '>') return "'>' without matching '<'";
    if (text[i] != '<') {
      ++i;
      continue;
    }
    std::size_t close = text.find('>', i + 1);
    if (close == std::string_view::npos) return "'<' without closing '>'";
    std::string_view name = text.substr(i + 1, close - i - 1);
    if (name.empty()) return "empty slot '<>'";
    for (char c : name)
      if (!IsSlotNameChar(c))
        return "slot '<" + std::string(name) + ">' is not of the form <[a-z_]+>";
    slots->emplace_back(name);
    i = close + 1;
  }
  return {};
}

std::multiset<std::string> AsMultiset(const std::vector<std::string>& v) {
  return {v.begin(), v.end()};
}

Status CatalogueError(const std::string& src, const std::string& msg) {
  return Status::InvalidArgument(src + ": " + msg);
}

// Parses the JSON text and checks the document's format and version fields.
Status ParseCatalogueDocument(std::string_view json_text, const std::string& src,
                              nlohmann::json* doc) {
  try {
    *doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e400
    return CatalogueError(src, std::string("not valid JSON: ") + e.what());
  }
  if (!doc->is_object()) return CatalogueError(src, "top level must be an object");
  // Not value("format", ""): it throws when the field is there but not a
  // string (found by tests/fuzz/catalogue_fuzzer.cpp).
  const auto format = doc->find("format");
  if (format == doc->end() || !format->is_string() || *format != "screener-questions")
    return CatalogueError(src, "\"format\" must be \"screener-questions\"");
  if (!doc->contains("version") || !(*doc)["version"].is_number_integer())
    return CatalogueError(src, "\"version\" must be an integer");
  return Status::Ok();
}

// Parses slots[i] (`where`); `slot_index` holds the names declared before it.
Status ParseSlotType(const nlohmann::json& s, const std::string& where, const std::string& src,
                     const std::map<std::string, std::size_t>& slot_index, SlotType* st) {
  if (!s.is_object() || !s.contains("name") || !s["name"].is_string())
    return CatalogueError(src, where + ": needs a string \"name\"");
  st->name = s["name"].get<std::string>();
  std::vector<std::string> tmp;
  if (!ExtractSlots("<" + st->name + ">", &tmp).empty() || tmp.size() != 1)
    return CatalogueError(src, where + " (" + st->name + "): name must match [a-z_]+");
  if (slot_index.count(st->name))
    return CatalogueError(src, where + ": duplicate slot name '" + st->name + "'");
  if (s.contains("description") && !s["description"].is_string())
    return CatalogueError(src, where + " (" + st->name + "): \"description\" must be a string");
  st->description = s.value("description", "");
  if (!s.contains("values") || !s["values"].is_array() || s["values"].empty())
    return CatalogueError(src, where + " (" + st->name + "): needs a non-empty \"values\" array");
  for (const auto& v : s["values"]) {
    if (!v.is_string() || v.get<std::string>().empty())
      return CatalogueError(src, where + " (" + st->name + "): values must be non-empty strings");
    st->values.push_back(v.get<std::string>());
  }
  return Status::Ok();
}

// Parses the "slots" array into `types`, indexing them by name.
Status ParseSlotTypes(const nlohmann::json& doc, const std::string& src,
                      std::vector<SlotType>* types,
                      std::map<std::string, std::size_t>* slot_index) {
  if (!doc.contains("slots") || !doc["slots"].is_array())
    return CatalogueError(src, "\"slots\" must be an array");
  for (std::size_t i = 0; i < doc["slots"].size(); ++i) {
    SlotType st;
    SCREENER_RETURN_IF_ERROR(
        ParseSlotType(doc["slots"][i], "slots[" + std::to_string(i) + "]", src, *slot_index, &st));
    (*slot_index)[st.name] = types->size();
    types->push_back(std::move(st));
  }
  return Status::Ok();
}

// Reads a question's "category" and "text".
Status ParseCategoryAndText(const nlohmann::json& q, const std::string& where,
                            const std::string& src, Question* out) {
  if (!q.contains("category") || !q["category"].is_string())
    return CatalogueError(src, where + ": needs a string \"category\"");
  auto category = ParseCategory(q["category"].get<std::string>());
  if (!category)
    return CatalogueError(
        src, where + ": unknown category \"" + q["category"].get<std::string>() + "\"");
  out->category = *category;
  if (!q.contains("text") || !q["text"].is_string() || q["text"].get<std::string>().empty())
    return CatalogueError(src, where + ": needs a non-empty string \"text\"");
  out->text = q["text"].get<std::string>();
  if (!IsValidUtf8(out->text)) return CatalogueError(src, where + ": text is not valid UTF-8");
  return Status::Ok();
}

// Reads a question's "slots" and "paraphrases" arrays.
Status ParseSlotsAndParaphrases(const nlohmann::json& q, const std::string& where,
                                const std::string& src, Question* out) {
  if (!q.contains("slots") || !q["slots"].is_array())
    return CatalogueError(src, where + ": needs a \"slots\" array");
  for (const auto& s : q["slots"]) {
    if (!s.is_string()) return CatalogueError(src, where + ": slots must be strings");
    out->slots.push_back(s.get<std::string>());
  }
  if (!q.contains("paraphrases") || !q["paraphrases"].is_array() || q["paraphrases"].size() < 2)
    return CatalogueError(src, where + ": needs at least two paraphrases");
  for (const auto& p : q["paraphrases"]) {
    if (!p.is_string() || p.get<std::string>().empty())
      return CatalogueError(src, where + ": paraphrases must be non-empty strings");
    out->paraphrases.push_back(p.get<std::string>());
  }
  return Status::Ok();
}

// Checks an unspecified entry: its topic (one entry per topic), its fixed
// text and no slots.
Status CheckUnspecifiedEntry(const nlohmann::json& q, const std::string& where,
                             const std::string& src, Question* out, std::set<std::string>* topics) {
  if (!q.contains("topic") || !q["topic"].is_string() || q["topic"].get<std::string>().empty())
    return CatalogueError(src, where + ": unspecified entries need a \"topic\"");
  out->unspecified_topic = q["topic"].get<std::string>();
  if (out->text != "<unspecified " + out->unspecified_topic + " comment>")
    return CatalogueError(
        src, where + ": text must be \"<unspecified " + out->unspecified_topic + " comment>\"");
  if (!out->slots.empty())
    return CatalogueError(src, where + ": unspecified entries have no slots");
  if (!topics->insert(out->unspecified_topic).second)
    return CatalogueError(
        src, where + ": second unspecified entry for topic '" + out->unspecified_topic + "'");
  return Status::Ok();
}

// Checks that the text's placeholders are the declared slots, in order, and
// that every paraphrase uses the same slots.
Status CheckQuestionSlots(const nlohmann::json& q, const std::string& where, const std::string& src,
                          const Question& out,
                          const std::map<std::string, std::size_t>& slot_index) {
  if (q.contains("topic"))
    return CatalogueError(src, where + ": \"topic\" is only for unspecified entries");
  std::vector<std::string> found;
  std::string err = ExtractSlots(out.text, &found);
  if (!err.empty()) return CatalogueError(src, where + ": text: " + err);
  if (found != out.slots)
    return CatalogueError(
        src, where + ": \"slots\" does not list the placeholders of the text in order");
  for (const auto& s : found)
    if (!slot_index.count(s))
      return CatalogueError(src, where + ": slot <" + s + "> is not declared in \"slots\"");
  for (std::size_t p = 0; p < out.paraphrases.size(); ++p) {
    std::vector<std::string> ps;
    err = ExtractSlots(out.paraphrases[p], &ps);
    if (!err.empty())
      return CatalogueError(src, where + ": paraphrases[" + std::to_string(p) + "]: " + err);
    if (AsMultiset(ps) != AsMultiset(out.slots))
      return CatalogueError(
          src, where + ": paraphrases[" + std::to_string(p) + "] uses other slots than the text");
  }
  return Status::Ok();
}

// What parsing one question needs to know of the catalogue so far.
struct QuestionContext {
  const std::string& src;
  const std::map<std::string, std::size_t>& slot_index;
  const std::unordered_map<std::string, std::size_t>& by_id;
  std::set<std::string>* topics;
};

// Parses questions[i] (`where`) into `out`.
Status ParseQuestion(const nlohmann::json& q, std::string where, const QuestionContext& ctx,
                     Question* out) {
  const std::string& src = ctx.src;
  if (!q.is_object()) return CatalogueError(src, where + ": must be an object");
  if (!q.contains("id") || !q["id"].is_string())
    return CatalogueError(src, where + ": needs a string \"id\"");
  out->id = q["id"].get<std::string>();
  where += " (" + out->id + ")";
  for (const auto& [key, _] : q.items()) {
    static const std::set<std::string> kKnown = {"id",    "category",    "text",
                                                 "slots", "paraphrases", "topic"};
    if (!kKnown.count(key)) return CatalogueError(src, where + ": unknown field \"" + key + "\"");
  }
  if (!IsIdValid(out->id))
    return CatalogueError(src, where + ": id must match ^[a-z_]+(\\.[a-z0-9_]+)?$");
  if (ctx.by_id.count(out->id)) return CatalogueError(src, where + ": duplicate id");
  SCREENER_RETURN_IF_ERROR(ParseCategoryAndText(q, where, src, out));
  SCREENER_RETURN_IF_ERROR(ParseSlotsAndParaphrases(q, where, src, out));
  if (out->category == Category::kUnspecified)
    return CheckUnspecifiedEntry(q, where, src, out, ctx.topics);
  return CheckQuestionSlots(q, where, src, *out, ctx.slot_index);
}

}  // namespace

std::string_view CategoryName(Category c) { return kCategoryNames[static_cast<std::size_t>(c)]; }

std::optional<Category> ParseCategory(std::string_view name) {
  for (std::size_t i = 0; i < kCategoryNames.size(); ++i)
    if (kCategoryNames[i] == name) return static_cast<Category>(i);
  return std::nullopt;
}

Result<QuestionCatalogue> QuestionCatalogue::Load(const std::string& path) {
  SCREENER_ASSIGN_OR_RETURN(std::string text, ReadFile(path));
  return FromJson(text, path);
}

Result<QuestionCatalogue> QuestionCatalogue::FromJson(std::string_view json_text,
                                                      std::string_view source) {
  const std::string src(source);
  nlohmann::json doc;
  SCREENER_RETURN_IF_ERROR(ParseCatalogueDocument(json_text, src, &doc));
  QuestionCatalogue cat;
  cat.version_ = doc["version"].get<int>();
  cat.content_hash_ = Sha256Hex(json_text);
  std::map<std::string, std::size_t> slot_index;
  SCREENER_RETURN_IF_ERROR(ParseSlotTypes(doc, src, &cat.slot_types_, &slot_index));

  if (!doc.contains("questions") || !doc["questions"].is_array() || doc["questions"].empty())
    return CatalogueError(src, "\"questions\" must be a non-empty array");
  int goodbyes = 0;
  std::set<std::string> topics;
  const QuestionContext ctx{src, slot_index, cat.by_id_, &topics};
  for (std::size_t i = 0; i < doc["questions"].size(); ++i) {
    Question out;
    SCREENER_RETURN_IF_ERROR(
        ParseQuestion(doc["questions"][i], "questions[" + std::to_string(i) + "]", ctx, &out));
    if (out.category == Category::kGoodbye) {
      ++goodbyes;
      cat.goodbye_index_ = cat.questions_.size();
    }
    cat.by_id_[out.id] = cat.questions_.size();
    cat.questions_.push_back(std::move(out));
  }
  if (goodbyes != 1)
    return CatalogueError(
        src, "there must be exactly one goodbye entry, found " + std::to_string(goodbyes));
  return cat;
}

std::optional<std::size_t> QuestionCatalogue::IndexOf(std::string_view id) const {
  auto it = by_id_.find(std::string(id));
  if (it == by_id_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::size_t> QuestionCatalogue::IndicesOf(Category category) const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < questions_.size(); ++i)
    if (questions_[i].category == category) out.push_back(i);
  return out;
}

std::optional<std::size_t> QuestionCatalogue::UnspecifiedFor(std::string_view topic) const {
  for (std::size_t i = 0; i < questions_.size(); ++i)
    if (questions_[i].category == Category::kUnspecified &&
        questions_[i].unspecified_topic == topic)
      return i;
  return std::nullopt;
}

std::string ShippedDir(const std::string& name, const std::string& fallback) {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return fallback;
  const std::filesystem::path installed = exe.parent_path().parent_path() / "share/screener" / name;
  return std::filesystem::is_directory(installed, ec) ? installed.string() : fallback;
}

std::string DefaultCataloguePath() {
  const char* env = std::getenv("SCREENER_SCHEMA_DIR");
  const std::string dir = env && *env ? env : ShippedDir("schema", SCREENER_SCHEMA_DIR_DEFAULT);
  return dir + "/questions.json";
}

}  // namespace screener
