// The question catalogue: the interviewer questions the agent can ask.
//
// Loaded from `schema/questions.json` (format described by
// `schema/questions.schema.json` and docs/formats.md). Every entry has a stable
// id, one of the 16 categories of the method, a canonical text in which slot
// values are delexicalised (`<activity>`, `<hobby>`, ...), the list of slots the
// text uses, and at least two paraphrases. Entries of the `unspecified`
// category stand for follow-up comments; their text is the tag itself, e.g.
// `<unspecified picture comment>`, and their paraphrases are example comments.
//
// Thread-safety: immutable after Load(); safe to share between threads.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "common/status.h"

namespace screener {

// The method's 16 question categories, in the order the paper lists them.
enum class Category {
  kGreetings,
  kActivityCheck,
  kLivingSituation,
  kTravel,
  kEntertainment,
  kSocial,
  kPicture,
  kTech,
  kOccupation,
  kHobbies,
  kFamily,
  kPets,
  kConfirmation,
  kClarification,
  kGoodbye,
  kUnspecified,
};
inline constexpr std::size_t kCategoryCount = 16;

// Stable file name of a category: "greetings", "activity_check",
// "living_situation", "travel", "entertainment", "social", "picture", "tech",
// "occupation", "hobbies", "family", "pets", "confirmation", "clarification",
// "goodbye", "unspecified".
std::string_view CategoryName(Category c);
// Inverse of CategoryName; nullopt for an unknown name.
std::optional<Category> ParseCategory(std::string_view name);

// A slot type: a delexicalised placeholder such as <activity>, with the known
// surface values that import delexicalises back to the placeholder.
struct SlotType {
  std::string name;                 // "activity" (written <activity> in texts)
  std::string description;          // for docs
  std::vector<std::string> values;  // lower-case surface forms, e.g. "gardening"
};

struct Question {
  std::string id;  // stable, e.g. "occupation.start_working"
  Category category = Category::kUnspecified;
  std::string text;                      // canonical, delexicalised
  std::vector<std::string> slots;        // slot names used in `text`, in order
  std::vector<std::string> paraphrases;  // >= 2, same slots as `text`
  // For `unspecified` entries only: the topic word of the tag, e.g. "picture"
  // for `<unspecified picture comment>`; empty otherwise.
  std::string unspecified_topic;
};

class QuestionCatalogue {
 public:
  // Reads and validates a catalogue file. Errors (kNotFound, kInvalidArgument)
  // name the file and, for entry problems, the entry index and id.
  static Result<QuestionCatalogue> Load(const std::string& path);
  // Parses and validates catalogue JSON; `source` names it in error messages.
  static Result<QuestionCatalogue> FromJson(std::string_view json_text, std::string_view source);

  int version() const { return version_; }
  std::size_t size() const { return questions_.size(); }
  const Question& question(std::size_t index) const { return questions_[index]; }
  const std::vector<Question>& questions() const { return questions_; }
  const std::vector<SlotType>& slot_types() const { return slot_types_; }

  // Index of the entry with `id`, or nullopt.
  std::optional<std::size_t> IndexOf(std::string_view id) const;
  // Index of the single goodbye entry.
  std::size_t goodbye_index() const { return goodbye_index_; }
  // Indices of entries in `category`, in file order.
  std::vector<std::size_t> IndicesOf(Category category) const;
  // Index of the `unspecified` entry whose topic is `topic`, or nullopt.
  std::optional<std::size_t> UnspecifiedFor(std::string_view topic) const;
  // SHA-256 (hex) of the file bytes the catalogue was loaded from; recorded in
  // corpora and bundles so a mismatched catalogue can be refused.
  const std::string& content_hash() const { return content_hash_; }

 private:
  int version_ = 0;
  std::vector<Question> questions_;
  std::vector<SlotType> slot_types_;
  std::unordered_map<std::string, std::size_t> by_id_;
  std::size_t goodbye_index_ = 0;
  std::string content_hash_;
};

// A directory of files shipped with the product (`name` "schema" or "web"),
// for a binary that was installed (cmake --install): PREFIX/share/screener/
// NAME, found from the running executable (PREFIX/bin/BINARY), when that
// directory exists; otherwise `fallback` (the source or build tree's).
std::string ShippedDir(const std::string& name, const std::string& fallback);

// Path of the catalogue shipped with the product: $SCREENER_SCHEMA_DIR when
// set and non-empty, else the installed schema directory (ShippedDir), else
// schema/questions.json in the source tree.
std::string DefaultCataloguePath();

}  // namespace screener
