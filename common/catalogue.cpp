#include "common/catalogue.h"

#include <array>
#include <cstdlib>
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
  auto fail = [&](const std::string& msg) { return Status::InvalidArgument(src + ": " + msg); };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    return fail(std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object()) return fail("top level must be an object");
  if (doc.value("format", "") != "screener-questions")
    return fail("\"format\" must be \"screener-questions\"");
  if (!doc.contains("version") || !doc["version"].is_number_integer())
    return fail("\"version\" must be an integer");

  QuestionCatalogue cat;
  cat.version_ = doc["version"].get<int>();
  cat.content_hash_ = Sha256Hex(json_text);

  // Slot types.
  std::map<std::string, std::size_t> slot_index;
  if (!doc.contains("slots") || !doc["slots"].is_array()) return fail("\"slots\" must be an array");
  for (std::size_t i = 0; i < doc["slots"].size(); ++i) {
    const auto& s = doc["slots"][i];
    const std::string where = "slots[" + std::to_string(i) + "]";
    if (!s.is_object() || !s.contains("name") || !s["name"].is_string())
      return fail(where + ": needs a string \"name\"");
    SlotType st;
    st.name = s["name"].get<std::string>();
    std::vector<std::string> tmp;
    if (!ExtractSlots("<" + st.name + ">", &tmp).empty() || tmp.size() != 1)
      return fail(where + " (" + st.name + "): name must match [a-z_]+");
    if (slot_index.count(st.name)) return fail(where + ": duplicate slot name '" + st.name + "'");
    st.description = s.value("description", "");
    if (!s.contains("values") || !s["values"].is_array() || s["values"].empty())
      return fail(where + " (" + st.name + "): needs a non-empty \"values\" array");
    for (const auto& v : s["values"]) {
      if (!v.is_string() || v.get<std::string>().empty())
        return fail(where + " (" + st.name + "): values must be non-empty strings");
      st.values.push_back(v.get<std::string>());
    }
    slot_index[st.name] = cat.slot_types_.size();
    cat.slot_types_.push_back(std::move(st));
  }

  // Questions.
  if (!doc.contains("questions") || !doc["questions"].is_array() || doc["questions"].empty())
    return fail("\"questions\" must be a non-empty array");
  int goodbyes = 0;
  std::set<std::string> topics;
  for (std::size_t i = 0; i < doc["questions"].size(); ++i) {
    const auto& q = doc["questions"][i];
    std::string where = "questions[" + std::to_string(i) + "]";
    if (!q.is_object()) return fail(where + ": must be an object");
    if (!q.contains("id") || !q["id"].is_string()) return fail(where + ": needs a string \"id\"");
    Question out;
    out.id = q["id"].get<std::string>();
    where += " (" + out.id + ")";
    for (const auto& [key, _] : q.items()) {
      static const std::set<std::string> kKnown = {"id",    "category",    "text",
                                                   "slots", "paraphrases", "topic"};
      if (!kKnown.count(key)) return fail(where + ": unknown field \"" + key + "\"");
    }
    if (!IsIdValid(out.id)) return fail(where + ": id must match ^[a-z_]+(\\.[a-z0-9_]+)?$");
    if (cat.by_id_.count(out.id)) return fail(where + ": duplicate id");
    if (!q.contains("category") || !q["category"].is_string())
      return fail(where + ": needs a string \"category\"");
    auto category = ParseCategory(q["category"].get<std::string>());
    if (!category)
      return fail(where + ": unknown category \"" + q["category"].get<std::string>() + "\"");
    out.category = *category;
    if (!q.contains("text") || !q["text"].is_string() || q["text"].get<std::string>().empty())
      return fail(where + ": needs a non-empty string \"text\"");
    out.text = q["text"].get<std::string>();
    if (!IsValidUtf8(out.text)) return fail(where + ": text is not valid UTF-8");
    if (!q.contains("slots") || !q["slots"].is_array())
      return fail(where + ": needs a \"slots\" array");
    for (const auto& s : q["slots"]) {
      if (!s.is_string()) return fail(where + ": slots must be strings");
      out.slots.push_back(s.get<std::string>());
    }
    if (!q.contains("paraphrases") || !q["paraphrases"].is_array() || q["paraphrases"].size() < 2)
      return fail(where + ": needs at least two paraphrases");
    for (const auto& p : q["paraphrases"]) {
      if (!p.is_string() || p.get<std::string>().empty())
        return fail(where + ": paraphrases must be non-empty strings");
      out.paraphrases.push_back(p.get<std::string>());
    }

    if (out.category == Category::kUnspecified) {
      if (!q.contains("topic") || !q["topic"].is_string() || q["topic"].get<std::string>().empty())
        return fail(where + ": unspecified entries need a \"topic\"");
      out.unspecified_topic = q["topic"].get<std::string>();
      if (out.text != "<unspecified " + out.unspecified_topic + " comment>")
        return fail(where + ": text must be \"<unspecified " + out.unspecified_topic +
                    " comment>\"");
      if (!out.slots.empty()) return fail(where + ": unspecified entries have no slots");
      if (!topics.insert(out.unspecified_topic).second)
        return fail(where + ": second unspecified entry for topic '" + out.unspecified_topic + "'");
    } else {
      if (q.contains("topic")) return fail(where + ": \"topic\" is only for unspecified entries");
      std::vector<std::string> found;
      std::string err = ExtractSlots(out.text, &found);
      if (!err.empty()) return fail(where + ": text: " + err);
      if (found != out.slots)
        return fail(where + ": \"slots\" does not list the placeholders of the text in order");
      for (const auto& s : found)
        if (!slot_index.count(s))
          return fail(where + ": slot <" + s + "> is not declared in \"slots\"");
      for (std::size_t p = 0; p < out.paraphrases.size(); ++p) {
        std::vector<std::string> ps;
        err = ExtractSlots(out.paraphrases[p], &ps);
        if (!err.empty()) return fail(where + ": paraphrases[" + std::to_string(p) + "]: " + err);
        if (AsMultiset(ps) != AsMultiset(out.slots))
          return fail(where + ": paraphrases[" + std::to_string(p) +
                      "] uses other slots than the text");
      }
    }
    if (out.category == Category::kGoodbye) {
      ++goodbyes;
      cat.goodbye_index_ = cat.questions_.size();
    }
    cat.by_id_[out.id] = cat.questions_.size();
    cat.questions_.push_back(std::move(out));
  }
  if (goodbyes != 1)
    return fail("there must be exactly one goodbye entry, found " + std::to_string(goodbyes));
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

std::string DefaultCataloguePath() {
  const char* env = std::getenv("SCREENER_SCHEMA_DIR");
  std::string dir = env && *env ? env : SCREENER_SCHEMA_DIR_DEFAULT;
  return dir + "/questions.json";
}

}  // namespace screener
